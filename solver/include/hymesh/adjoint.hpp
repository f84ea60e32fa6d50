#pragma once
// The discrete adjoint of a force coefficient, the weight of goal-oriented adaptation
// (adapt/goal_metric.hpp).
//
// For an output C(U) of the steady solution of R(U) = 0 the adjoint psi solves
//     (dR/dU)^T psi = -(dC/dU)^T,
// and then dC/da = psi . dR/da for any parameter a of the residual (a boundary state, the mesh):
// psi is how much a residual perturbation of each cell moves C. Here dR/dU is the FIRST-ORDER
// Jacobian the implicit scheme already assembles (jacobian.hpp), linearised at the given
// (second-order) state, and C's wall pressure is the wall cell's: the exact adjoint of the
// first-order scheme with Rusanov fluxes, an approximate one with Roe's (frozen dissipation).
// Goal-oriented metrics use psi's gradient, a smooth property of the continuous adjoint, which
// this approximation keeps; it does not give the second-order scheme's output error.
//
// Solution: GMRES on PETSc (petsc_krylov.hpp) on the transposed Jacobian, preconditioned by ILU of
// the transpose plus a pseudo-time diagonal A_c / dt_c at CFL number `cfl` (the diagonal keeps
// the factorisation's pivots away from singular, as in the solver's steps; the operator GMRES
// inverts has none, so the solution is the steady adjoint), until the residual has dropped
// `drop_orders` below |dC/dU|. The transposed convection operator of fine meshes needs a long
// Krylov space: restarted with a short one, GMRES stagnates (the 72k-cell NACA 0012 M 0.8
// cycle: GMRES(40) with ILU(0) gained 0.4 orders in 160 iterations, GMRES(150) converged 6.8
// orders in 1050), hence the restart length of 150.
#include <span>
#include <string>
#include <vector>

#include "hymesh/block_sparse.hpp"
#include "hymesh/petsc_krylov.hpp"
#include "hymesh/forces.hpp"
#include "hymesh/residual.hpp"

namespace hymesh {

// dC/dU per cell for the force coefficient along `direction` (a unit vector):
//   C = sum over slip-wall faces f of (p(U_c(f)) - p_inf) length_f (n_f . direction) / (q_inf chord)
// with p the pressure of the face's cell. Drag: direction = drag_direction(problem.reference).
std::vector<Conserved> force_coefficient_gradient(const EulerProblem& problem, std::span<const Conserved> U,
                                                  Vec2 direction, const ForceReference& ref);

// A^T of a matrix on the (symmetric) cell-graph pattern: the same pattern, block (i, j) of the
// result the transpose of A's block (j, i).
BlockCsr transpose_blocks(const BlockCsr& A);

struct AdjointOptions {
  double drop_orders = 6.0;   // of |(dR/dU)^T psi + dC/dU| below |dC/dU|
  double cfl = 1e3;           // of the preconditioner's pseudo-time diagonal
  // GMRES with ILU(1); relative_tolerance is set from drop_orders.
  KrylovOptions krylov{"gmres", 150, 3000, 1e-6, "ilu", 1, "rcm"};
};

struct AdjointResult {
  std::vector<Conserved> psi;  // one per cell
  bool converged = false;
  int linear_iterations = 0;   // GMRES iterations
  double drop_orders = 0.0;    // reached
  double time_s = 0.0;
  std::string message;         // how the Krylov solve ended (PETSc's reason)
};

// InputError for a state or gradient of the wrong size (validate_problem's errors too).
AdjointResult solve_adjoint(const EulerProblem& problem, std::span<const Conserved> U,
                            std::span<const Conserved> output_gradient, const AdjointOptions& options = {});

}  // namespace hymesh
