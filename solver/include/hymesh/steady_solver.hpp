#pragma once
// Steady solution of an EulerProblem by pseudo-time marching with local time steps
// dt_c = CFL A_c / sum_f (|u.n| + c) length_f.
//
//   explicit  SSP Runge-Kutta (Shu and Osher 1988; 1, 2 or 3 stages)
//   implicit  backward Euler, linearised with the first-order Jacobian (jacobian.hpp):
//             (A/dt + dR1/dU) dU = -R(U), solved by block-ILU(0)-preconditioned GMRES, with
//             the CFL number ramped geometrically from cfl to cfl_max; a step that would leave a
//             cell unphysical is retried with half the CFL number.
//
// Stops when the residual norm (residual_norm) has dropped by residual_drop_orders from the
// first iteration, or after max_iterations. A non-physical state (NaN, rho <= 0 or p <= 0) that
// cannot be avoided ends the run: the state is left at the last good iterate and the result
// names the cell.
#include <functional>
#include <string>
#include <vector>

#include "hymesh/block_sparse.hpp"
#include "hymesh/forces.hpp"
#include "hymesh/residual.hpp"

namespace hymesh {

enum class TimeScheme { explicit_rk, implicit_euler };

struct SolverOptions {
  TimeScheme scheme = TimeScheme::implicit_euler;
  int max_iterations = 1000;
  double residual_drop_orders = 10.0;
  double cfl = 1.0;        // explicit: the CFL number; implicit: the starting CFL number
  double cfl_max = 1e5;    // implicit only
  double cfl_growth = 1.5; // implicit only: factor per successful iteration
  // Implicit only: when the residual grows by more than this factor in one iteration, the CFL
  // number is divided by 4 (not below cfl).
  double cfl_backoff_ratio = 2.0;
  int rk_stages = 3;
  // The limiter is frozen (phi kept) once the residual has dropped this many orders
  // (<= 0: never frozen).
  double freeze_limiter_orders = 4.0;
  // ... or once the residual, having dropped at least one order, has not reached a new minimum
  // for this many iterations (limiter "ringing" stalls convergence; <= 0: never). Implicit, a
  // residual that is below its start but has not dropped one order and stopped falling (its
  // minimum over the last freeze_limiter_stall iterations within 10 % of the window before)
  // halves the live limiter's CFL ceiling instead (not below cfl; at cfl the next such stall
  // freezes): a CFL number the live limiter does not support rings from the start. With the
  // limiter frozen, a stall before the end game halves the ceiling too.
  int freeze_limiter_stall = 25;
  // The stall freeze also waits until CL, CD and CM have each varied by no more than this over
  // those freeze_limiter_stall iterations (a shock still moving; <= 0: no such wait).
  double freeze_force_tolerance = 5e-4;
  // A frozen limiter belongs to the state it was frozen at: when that state is still far from the
  // solution (a live limiter ringing about a slowly drifting shock), the frozen problem converges
  // to another solution (the 131k-cell M 0.8 O-grid: frozen at CL 0.3416 with the forces
  // settled to 1e-5, converged to 0.3493, and the live limiter restarted there drifts back).
  // So, with the limiter frozen, once the residual has dropped limiter_refresh_orders below its
  // value at the freeze (or the last refresh), or the run would otherwise stop converged, phi is
  // recomputed from the current state and frozen again, up to
  // limiter_refreshes times, until CL, CD and CM change by no more than refresh_force_tolerance
  // between two such points: a fixed point of state and limiter (0: never refreshed).
  // A refresh blends: phi = w phi(state) + (1 - w) phi(before), w = limiter_refresh_weight in
  // (0, 1]. Unblended (w = 1) the state and the limiter keep overshooting each other: a coarse
  // M 3 ramp frozen early does not settle in 10 refreshes (forces still changing 1.2e-4); with
  // w 0.5 it settles in 9 (tests/solver/test_steady_solver.cpp).
  // A refresh also comes, unblended, when a frozen solve before the end game creeps at its floor
  // CFL number (the best residual falling less than 0.2 orders in 100 iterations there): the
  // limiter was frozen in a transient the state has left (steady_solver.cpp).
  int limiter_refreshes = 0;
  double limiter_refresh_orders = 4.0;
  double refresh_force_tolerance = 1e-4;
  double limiter_refresh_weight = 0.5;
  GmresOptions gmres;
  // Implicit only: once the limiter is frozen (or off, or first order) and the residual has
  // dropped this many orders, the linear systems use the exact (second-order) Jacobian by
  // matrix-free products, (R(U + e v) - R(U)) / e, still preconditioned by the first-order ILU(0):
  // Newton-Krylov, with the CFL number then allowed up to cfl_max_newton (<= 0: never).
  double newton_krylov_orders = 0.0;
  double cfl_max_newton = 1e6;
  // Implicit only, the "end game": once the discretization is fixed (limiter frozen, off, or
  // first order) and the residual has dropped end_game_orders, the iteration is a defect
  // correction of a fixed residual whose rate the first-order Jacobian limits, not the CFL number
  // or the linear tolerance (on SU2's NACA 0012 mesh about 0.04 orders per iteration at CFL 300
  // to 10^4, with linear tolerances 1e-2 or 1e-1 alike). So the CFL number may ramp on to
  // cfl_max_end_game (<= cfl_max: no change; the ceiling is halved on stalls and probed back up
  // where the drop is slow, cfl_ceiling.hpp), GMRES stops at linear_tolerance_end_game (<= 0:
  // gmres.relative_tolerance), and the Jacobian with its ILU(0) is kept for up to jacobian_reuse
  // iterations while the CFL number is unchanged and the residual falls (0: rebuilt every
  // iteration). None of this changes the converged solution. What pays depends on the case (on a
  // coarse M 3 ramp the higher ceiling and the looser tolerance slow convergence), so all of it
  // is off by default; cases/naca0012's flow tables turn it on.
  double end_game_orders = 3.0;
  double cfl_max_end_game = 0.0;
  double linear_tolerance_end_game = 0.0;
  int jacobian_reuse = 0;
  ForceReference forces;   // for the far-field vortex correction and the history
  // Called after every iteration (progress lines, logging); may be empty.
  std::function<void(int iteration, double residual, double drop_orders, double cfl, const Forces&)> on_iteration;
};

struct IterationRecord {
  int iteration = 0;
  double residual = 0.0;  // residual_norm before the update of this iteration
  double cl = 0.0, cd = 0.0, cm = 0.0;
  double cfl = 0.0;
  int linear_iterations = 0;
  double linear_residual = 0.0;  // GMRES relative residual reached (last attempt)
  bool newton_krylov = false;
  double time_s = 0.0;
};

struct SolveResult {
  int iterations = 0;
  bool converged = false;
  bool diverged = false;
  std::string message;     // why the run stopped; names the cell when it diverged
  Index bad_cell = kNoCell;
  double initial_residual = 0.0;
  double final_residual = 0.0;
  double drop_orders = 0.0;
  double time_s = 0.0;
  Forces forces;
  std::vector<IterationRecord> history;
  std::vector<WallPoint> wall_cp;  // at the final state
  // Limiter refreshes done (SolverOptions::limiter_refreshes), and the largest change of CL, CD
  // or CM between the last two refresh points (-1: fewer than two); settled when it was within
  // refresh_force_tolerance.
  int limiter_refreshes = 0;
  int stall_refreshes = 0;  // of those, the ones for a frozen solve creeping at its floor CFL
  double refresh_force_change = -1.0;
  bool limiter_settled = false;
  std::vector<Forces> refresh_points;  // the forces at each refresh point, before its refresh
};

// Marches `state` (one Conserved per cell; the initial guess on entry) to steady state.
// Throws InputError for an invalid problem (validate_problem) or a state of the wrong size.
SolveResult solve_steady(const EulerProblem& problem, const SolverOptions& options,
                         std::vector<Conserved>& state);

// First cell (lowest index) whose state is not physical, or kNoCell.
Index first_unphysical_cell(std::span<const Conserved> U);
// "cell 12 at (0.51, 0.02): negative pressure -3.1e-02" style description.
std::string describe_bad_cell(const FvGeometry& g, std::span<const Conserved> U, Index c);

}  // namespace hymesh
