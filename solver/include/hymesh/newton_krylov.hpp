#pragma once
// Steady solution by pseudo-transient Newton-Krylov (Kelley and Keyes 1998; Knoll and Keyes
// 2004, J. Comput. Phys. 193). Every iteration solves
//
//     (A_c / dt_c + dR/dU) dU = -R(U),     A_c / dt_c = sum_f (|u.n| + c) len_f / CFL,
//
// where dR/dU is the Jacobian of the full second-order residual, limiter included, applied
// without forming it: J v = (R(U + e v) - R(U)) / e. GMRES (PETSc, petsc_krylov.hpp) solves
// the system right-preconditioned by ILU of the assembled first-order Jacobian plus the same
// diagonal. Unknowns are scaled by the free stream's conserved magnitudes and equations by them
// and the cell area, so that the difference step weighs the four variables alike in any units
// and GMRES minimises the norm of the rates of change dU/dt = -R/A, the norm the convergence
// test and the controller (pseudo_transient.hpp) use.
//
// The CFL number follows the residual (pseudo_transient.hpp) and grows without bound: the last
// iterations are Newton's method. In every cell the update is cut so that it lowers neither
// density nor pressure by more than max_update_fraction of its value, and a cut cell's own
// pseudo-time step is shortened until its updates fit (newton_krylov.cpp: limit_update); the
// state must then be physical in every cell (the update is halved until it is). A step that
// cannot be made physical, or that raises the residual past the controller's bound, is
// rejected and retried at a smaller CFL number.
//
// A second-order solve with SolverOptions::first_order_start (a cold start) first solves the
// first-order problem to the same tolerance and starts from its solution. From the free stream
// the second-order iteration spends most of its steps moving shocks that form in the wrong
// place: a captured shock moves by a fraction of a cell per step, because the limiter's switch
// across it is what the linear model cannot predict, and the pseudo-time steps of the shock's
// cells stay short while it moves. The first-order problem has no limiter, converges in
// Newton's method's few steps (its preconditioner is its exact Jacobian) and puts the shocks
// near their second-order places. solver/README.md has the counts with and without it.
#include <span>
#include <vector>

#include "hymesh/steady_solver.hpp"

namespace hymesh {

class RankDomain;

SolveResult solve_newton_krylov(const EulerProblem& problem, const SolverOptions& options,
                                std::vector<Conserved>& state);

// Magnitudes of the four conserved variables in the free stream `ref`: rho, rho q, rho q,
// rho q^2 with q = max(|u|, c).
std::array<double, 4> conserved_scales(const Primitive& ref);

// The far field's point vortex (where a far-field condition has it on) set to the lift cl.
void set_vortex_lift(EulerProblem& p, double cl);
bool has_vortex_correction(const EulerProblem& p);
// R(U) into R and ws with the far field's vortex at U's own lift (set in p); returns U's forces.
// On one rank's part of a mesh (given its RankDomain), the lift and forces are all ranks'.
Forces evaluate_at_own_lift(EulerProblem& p, const ForceReference& ref, std::span<const Conserved> U,
                            std::span<Conserved> R, ResidualWorkspace& ws, RankDomain* domain = nullptr);

}  // namespace hymesh
