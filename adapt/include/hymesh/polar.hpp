#pragma once
// A polar of a case: its steady solution (or its adaptation loop) at each angle of attack of a
// sweep, each angle started from its neighbour's solution in the order of polar_sweep.hpp.
//
// Solves: every angle on the one mesh given; a warm start asks for the drop that reaches the
// same absolute residual as a cold start would (the flow's tolerance below the free stream's
// residual at that angle, as an adaptation cycle does: cycle_solve.hpp), so every angle is
// converged to the same level. Adaptation loops: every angle's cycle 0 meshes the case (the same
// mesh for every angle) and starts from the neighbour's cycle-0 solution on it.
//
// Writes into DIR:
//   alpha_<+A.AA>/          each angle's folder: as `hymesh solve` writes it (solve_folder.hpp),
//                           or as `hymesh adapt` does (adapt_run.hpp, cycle_output.hpp)
//   polar.csv, polar.json   per angle: alpha_deg, cl, cd, cm, iterations, residual_drop_orders
//                           (below the free stream's residual), converged, failed, the angle it
//                           started from, time_s; the json also the run's settings and counts
//   polar_cl.png            CL against alpha
//   polar_drag.png          the drag polar, CL against CD
//   polar_cm.png            CM against alpha
// A failed angle (diverged, or its run threw) is listed as failed and the rest go on; an angle
// that stopped unconverged is listed as such.
//
// Under mpirun (distributed.hpp) every rank runs the same sweep in one process (jobs = 1) and
// each solve is spread over the ranks; rank 0 alone writes and reports.
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "hymesh/adapt_case.hpp"
#include "hymesh/cycle_mesh.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/polar_sweep.hpp"

namespace hymesh {

struct PolarRun {
  std::filesystem::path out;
  std::vector<double> alphas;  // ascending (parse_alpha_range)
  int jobs = 1;
  bool plots = true;           // each angle's PNGs (the polar's own are always drawn)
  // Lines that stay (each angle's outcome), in the sweep's process as each angle finishes,
  // with how many are done of how many; may be empty.
  std::function<void(const PolarPoint& point, std::size_t done, std::size_t total)> on_point;
  // The running angle's course (its iterations, its cycles' lines), with jobs = 1 only; may be empty.
  std::function<void(const std::string& text)> on_update;
};

// "alpha_+2.00", "alpha_-0.50": the angle's folder.
std::string polar_folder_name(double alpha_deg);

// The flow at another angle of attack: every boundary's free-stream state set for it.
FlowConfig flow_at_alpha(FlowConfig flow, double alpha_deg);

// The polar of solves on `mesh` (`mesh_source` names it in each report.json). InputError for an
// empty sweep or a bad jobs count, before any work.
std::vector<PolarPoint> run_solve_polar(const FlowConfig& flow, const Mesh& mesh, const std::string& mesh_source,
                                        const PolarRun& run);

// The polar of adaptation loops of the case.
std::vector<PolarPoint> run_adapt_polar(const AdaptCase& c, const CyclePlan& plan, const PolarRun& run);

// polar.csv, polar.json and the three PNGs (rank 0 calls it). `settings` goes into polar.json.
void write_polar_files(const std::filesystem::path& out, std::span<const PolarPoint> points,
                       const std::string& title, const nlohmann::json& settings);

// The points, title and settings of a polar.json; InputError naming the file when it cannot be
// read as one.
struct PolarFile {
  std::vector<PolarPoint> points;
  std::string title;
  nlohmann::json settings;
};
PolarFile read_polar_file(const std::filesystem::path& polar_json);

}  // namespace hymesh
