#pragma once
// The Euler problem on a finite-volume mesh and its residual.
//
// Semi-discrete form, for every cell c of area A_c:
//     A_c dU_c/dt + R_c(U) = 0,   R_c = sum over faces of (outward numerical flux) * length - S_c
// where S_c = cell_source[4c .. 4c+3] is the INTEGRAL over the cell of the source term S of
//     dU/dt + div F(U) = S
// (manufactured solutions pass their source integrals here; leave cell_source empty otherwise).
//
// Minimal use (manufactured solution with its exact state imposed on every boundary face):
//
//     FvGeometry geo = build_fv_geometry(mesh);
//     EulerProblem problem;
//     problem.geometry = &geo;
//     problem.reference = {1.0, 800.0, 800.0, 1.0e5};  // scales the limiter only
//     problem.disc.limiter = false;
//     BoundaryCondition exact;
//     exact.kind = BcKind::dirichlet;
//     exact.face_state.resize(geo.num_faces());
//     for (Index f = geo.faces.num_interior; f < geo.num_faces(); ++f)
//       exact.face_state[f] = to_conserved(exact_solution(geo.face_center[f]));
//     problem.boundary.assign(geo.markers.size(), exact);   // one per marker id
//     problem.cell_source = ...;                            // 4 per cell, integral of S
//     std::vector<Conserved> U(geo.num_cells(), ...);       // initial state
//     SolveResult r = solve_steady(problem, SolverOptions{}, U);   (steady_solver.hpp)
//     std::vector<Conserved> R = compute_residual(problem, U);     // one evaluation
#include <memory>
#include <span>
#include <vector>

#include "hymesh/boundary_conditions.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/gradient.hpp"
#include "hymesh/limiter.hpp"
#include "hymesh/numerical_flux.hpp"

namespace hymesh {

struct Discretization {
  FluxOptions flux;
  int order = 2;              // 1: piecewise constant; 2: MUSCL on primitive variables
  bool limiter = true;        // Venkatakrishnan (second order only)
  double limiter_threshold = 0.05;  // kappa of limiter.hpp: eps = kappa times the variable's scale
  GradientStencil stencil = GradientStencil::node;  // least-squares stencil (gradient.hpp)
  // Slip-wall faces as stencil points (their face state: the cell's pressure, normal velocity
  // removed). Off is more accurate at curved walls (see gradient.hpp) and lets NACA0012 on SU2's
  // mesh converge 10 orders; airfoil cases turn it off. (Off, the coarse 24 x 16 ramp of
  // tests/cli/solve_restart.sh diverged in its start-up transient until live-limiter stalls
  // halved the CFL ceiling; it now converges 8 orders in 58 iterations, in 290 with them in.)
  bool wall_faces_in_gradient = true;
};

struct EulerProblem {
  const FvGeometry* geometry = nullptr;
  std::vector<BoundaryCondition> boundary;  // indexed by marker id (geometry->markers)
  std::vector<double> cell_source;          // empty, or 4 per cell (integrals of S)
  Discretization disc;
  Primitive reference{1.0, 1.0, 0.0, 1.0 / kGamma};  // free stream: limiter scale, coefficients
};

// Throws InputError when a boundary face's marker has no condition, a dirichlet condition lacks
// face states, or cell_source has the wrong size.
void validate_problem(const EulerProblem& problem);

// Scratch arrays of one residual evaluation, reused between calls; also what the evaluation
// leaves behind for the time step (spectral radii), forces (wall pressures) and the limiter.
struct ResidualWorkspace {
  std::vector<Primitive> W;             // per cell
  std::vector<Primitive> face_W;        // per face (boundary faces used)
  std::vector<PrimitiveGradient> grad;  // per cell
  std::vector<LimiterValues> phi;       // per cell
  std::vector<Conserved> face_flux;     // per face, times the face length
  std::vector<double> face_speed;       // per face: max wave speed times length
  std::vector<double> spectral;         // per cell: sum of face_speed
  std::vector<double> wall_pressure;    // per face: pressure used at wall faces
  // The least-squares gradient operator of the problem (gradient_operator), built by the first
  // second-order evaluation when not given; workspaces of one problem share it.
  std::shared_ptr<const LsqGradient> lsq;
};

// The least-squares gradient operator of a problem's geometry, stencil and wall treatment
// (Discretization::wall_faces_in_gradient): what compute_residual builds into a workspace with
// none, to give several workspaces of one problem at once.
std::shared_ptr<const LsqGradient> gradient_operator(const EulerProblem& problem);

// R (size num_cells) from U. OpenMP over faces then cells; the face fluxes are computed into a
// face array and gathered per cell in a fixed order, so the result does not depend on the
// number of threads.
void compute_residual(const EulerProblem& problem, std::span<const Conserved> U, std::span<Conserved> R,
                      ResidualWorkspace& ws);
std::vector<Conserved> compute_residual(const EulerProblem& problem, std::span<const Conserved> U);

// RMS over the owned cells (all, on a whole mesh) of R_rho / A_c (the density rate of change):
// the convergence measure; and the sum of its squares, which ranks add up.
double residual_norm(const FvGeometry& g, std::span<const Conserved> R);
double residual_sum_squares(const FvGeometry& g, std::span<const Conserved> R);

}  // namespace hymesh
