#pragma once
// The angles of a polar and the order they are run in: each angle starts from its neighbour's
// solution (on the same mesh the neighbour's converged state is close to its own), and a sweep
// split over several processes runs one chain of neighbours per process.
//
// A chain is a contiguous block of the sorted angles. It starts cold (from the free stream) at
// its angle nearest zero, where the flow is gentlest, and marches outward: up to the block's
// largest angle, each from the one below, then down to its smallest, each from the one above.
// With -j N the angles are cut into N blocks of nearly equal count; N = 1 is one chain over the
// whole range with a single cold start. An angle that fails (diverges, or its run throws) gives
// no state: the next angle of its branch starts cold, and the rest go on.
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hymesh/gas.hpp"

namespace hymesh {

// "A0:A1:STEP" in degrees: A0, A0 + STEP, ... up to A1 (A1 itself when STEP divides the range to
// within 1e-9 of a step). InputError for another form, A0 > A1, STEP <= 0, a non-finite number,
// or more than 10000 angles.
std::vector<double> parse_alpha_range(const std::string& spec);

struct PolarStep {
  std::size_t angle = 0;              // index into the angles
  std::optional<std::size_t> from;    // the angle whose solution it starts from; none: cold
};
using PolarChain = std::vector<PolarStep>;

// The chains of `alphas` (ascending) over `jobs` processes: min(jobs, count) of them. InputError
// for no angles, angles not ascending, or jobs < 1.
std::vector<PolarChain> polar_chains(std::span<const double> alphas, int jobs);

// One angle's outcome, as polar.csv and polar.json list it.
struct PolarPoint {
  double alpha_deg = 0.0;
  double cl = 0.0, cd = 0.0, cm = 0.0;
  int iterations = 0;
  double drop_orders = 0.0;  // the residual's drop below the free stream's at this angle
  bool converged = false;
  bool failed = false;       // diverged, its run threw, or its process died: no solution
  std::string message;
  double time_s = 0.0;
  std::string folder;        // the angle's output folder, relative to the polar's
  std::optional<double> warm_from;  // the angle whose solution it started from
};

nlohmann::json polar_point_json(const PolarPoint& p);
PolarPoint polar_point_from_json(const nlohmann::json& j);

// Runs one angle: `start` is the neighbour's solution (empty: start from the free stream);
// `solution` holds this angle's on return (left empty for a failed run).
using PolarAngleRun = std::function<PolarPoint(double alpha_deg, std::optional<double> from_alpha,
                                               const std::vector<Conserved>& start,
                                               std::vector<Conserved>& solution)>;

struct PolarSweepOptions {
  int jobs = 1;
  // Called in this process as each angle finishes, with how many are done of how many.
  std::function<void(const PolarPoint& point, std::size_t done, std::size_t total)> on_point;
};

// Every angle's point, in the order of `alphas`. jobs = 1 runs the chain in this process (as
// under mpirun, where every rank runs the same sweep and each solve is spread over the ranks).
// jobs > 1 forks one process per chain, each sending its points back through a pipe; `run` must
// then print nothing, and this process must not have started MPI (PETSc starts it lazily at the
// first solve, so a sweep forked before any solve is safe). The workers run one OpenMP thread
// each: libgomp's thread pool does not survive a fork, and a worker of a process that had run a
// parallel region (the mesher's) waits forever in its first region on more than one thread. An exception thrown by `run` makes
// that angle a failed point; a process that dies fails the angles it had not reported.
std::vector<PolarPoint> run_polar_sweep(std::span<const double> alphas, const PolarAngleRun& run,
                                        const PolarSweepOptions& options);

}  // namespace hymesh
