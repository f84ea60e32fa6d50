#pragma once
// Steady solution of an EulerProblem.
//
//   newton_krylov  pseudo-transient Newton-Krylov on PETSc (newton_krylov.hpp): the default,
//                  and the scheme every shipped case uses
//   explicit_rk    SSP Runge-Kutta (Shu and Osher 1988; 1, 2 or 3 stages) at a fixed CFL number
//                  with local time steps dt_c = CFL A_c / sum_f (|u.n| + c) len_f; kept as the
//                  simplest reference iteration for tests
//
// Stops when the residual norm (residual_norm) has dropped by residual_drop_orders from the
// first iteration, or after max_iterations (not converged: SolveResult says so). A state that
// cannot be kept physical ends the run: the state is left at the last good iterate and the
// result names the cell.
#include <functional>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "hymesh/forces.hpp"
#include "hymesh/petsc_krylov.hpp"
#include "hymesh/pseudo_transient.hpp"
#include "hymesh/residual.hpp"

namespace hymesh {

enum class TimeScheme { newton_krylov, explicit_rk };

struct SolverOptions {
  TimeScheme scheme = TimeScheme::newton_krylov;
  int max_iterations = 200;
  double residual_drop_orders = 10.0;
  // newton_krylov: the pseudo-time controller, the linear solver, and the largest fraction of
  // its value by which one update may lower a cell's density or pressure (newton_krylov.hpp).
  PseudoTransientOptions pseudo_time;
  KrylovOptions krylov;
  double max_update_fraction = 0.5;
  // newton_krylov, second order: solve the first-order problem first and start from its
  // solution (newton_krylov.hpp). For cold starts; callers that warm-start (a restart, a
  // transferred solution) turn it off, since it would undo the second-order state.
  bool first_order_start = true;
  // explicit_rk: the CFL number and the stages.
  double cfl = 1.0;
  int rk_stages = 3;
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
  double linear_residual = 0.0;  // relative residual the Krylov solve reached
  double update_fraction = 1.0;  // the smallest part of the update taken in a cell
  Index limited_cells = 0;       // cells whose update was cut to stay physical
  double model_mismatch = 0.0;   // how far the step strayed from the linear model (pseudo_transient.hpp)
  bool rejected = false;         // the step was not taken (the CFL number was cut)
  double time_s = 0.0;
  int order = 2;                 // the discretisation's order this iteration solved
  // The iteration's start: its residual, forces and CFL number, and the order it solves.
  static IterationRecord at(int iteration, double residual, const Forces& f, double cfl, int order) {
    IterationRecord r;
    r.iteration = iteration;
    r.residual = residual;
    r.cl = f.cl;
    r.cd = f.cd;
    r.cm = f.cm;
    r.cfl = cfl;
    r.order = order;
    return r;
  }
};

// How a solve was spread over MPI ranks (distributed.hpp); one rank: ranks = 1, the rest 0.
struct RankStatistics {
  int ranks = 1;
  Index edge_cut = 0;           // interior faces between cells of different ranks
  double imbalance = 1.0;       // the heaviest rank's work (faces) over the mean
  Index halo_cells_max = 0;     // the most halo cells of one rank
  double communication_s = 0.0; // the most time one rank spent communicating
};

struct SolveResult {
  RankStatistics ranks;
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
  int first_order_iterations = 0;  // of `iterations`, those of the first-order start
  std::vector<WallPoint> wall_cp;  // at the final state
  int linear_iterations() const;
  int rejected_steps() const;
};

// Marches `state` (one Conserved per cell; the initial guess on entry) to steady state.
// Throws InputError for an invalid problem (validate_problem), bad options or a state of the
// wrong size.
SolveResult solve_steady(const EulerProblem& problem, const SolverOptions& options,
                         std::vector<Conserved>& state);

// What a command throws for a solve that ended without converging or diverging: the program
// exits with its own status (3) so that scripts can tell it from bad input (1) and failure (2).
struct NotConvergedError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The history as CSV: a header line, then one line per record (residual.csv of the commands).
void write_iteration_history(std::ostream& os, std::span<const IterationRecord> history);

// First cell (lowest index) whose state is not physical, or kNoCell.
Index first_unphysical_cell(std::span<const Conserved> U);
// "cell 12 at (0.51, 0.02): negative pressure -3.1e-02" style description; the cell is named
// `shown_as` where given (its number in the whole mesh, on one rank's part).
std::string describe_bad_cell(const FvGeometry& g, std::span<const Conserved> U, Index c, Index shown_as = kNoCell);

}  // namespace hymesh
