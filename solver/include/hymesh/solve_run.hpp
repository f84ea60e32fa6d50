#pragma once
// A steady solve as `hymesh solve` runs it once it has its mesh, for that command and the Python
// module: the case's flow with the command's overrides, the problem on the mesh, the solve from
// the free stream (with a first-order start) or from a restart, and its files:
//   solution.h5 + solution.xdmf, solution.vtu   fields rho, u, v, p, mach, conserved (4 comps)
//   solution.cgns                               the same as CGNS (SIDS names, BCs by marker kind)
//   wall_cp.csv, wall_cp.png                    Cp at every slip-wall face midpoint, per marker
//   residual.csv, residual.png                  residual, CL, CD, CM, CFL per iteration
//   report.json                                 cl, cd, cm, iterations, residual_drop_orders,
//                                               converged, cells, time_s, ...
// Under mpirun every rank calls run_solve with the same mesh; rank 0 alone writes.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hymesh/flow_config.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh {

// The command's overrides of the case's [flow]: Mach and angle reset every boundary's state to
// the new free stream.
struct SolveSettings {
  std::optional<double> mach, alpha_deg;
  std::optional<int> iterations;
  std::optional<double> tolerance;
  std::optional<std::string> preconditioner;
};

FlowConfig read_solve_config(const std::filesystem::path& case_path, const SolveSettings& settings);
// The same from the text of a [flow] table; `name` stands for its file in messages.
FlowConfig parse_solve_config(const std::string& text, const std::filesystem::path& name,
                              const SolveSettings& settings);

struct SolveRunOptions {
  std::filesystem::path out;  // the output folder (made when missing)
  std::string restart;        // a solution file (.h5 with a 'conserved' field) to start from
  bool plots = true;          // wall_cp.png and residual.png
  std::string mesh_source;    // what report.json names as the mesh
  // The opening line (cells, faces, flow, ranks, threads) and the closing one (outcome, forces);
  // may be empty.
  std::function<void(std::string_view line)> on_line;
  // One text per iteration (residual, CFL, CL, CD); `first` for the first one; may be empty.
  std::function<void(std::string_view text, bool first)> on_iteration;
};

struct SolveRun {
  FvGeometry geometry;
  std::vector<Conserved> state;  // per cell
  SolveResult result;
  nlohmann::json report;         // what report.json holds
};

// One iteration's progress text: "iter N  residual R  drop D  CFL C  CL L  CD D".
std::string iteration_text(int iteration, double residual, double drop_orders, double cfl, const Forces& forces);

// Solves on `mesh` and writes the files into options.out. InputError for a restart whose cell
// count or state does not fit, or a marker without a boundary entry. Diverging or not converging
// is said by the result, not thrown.
SolveRun run_solve(const FlowConfig& config, const Mesh& mesh, const SolveRunOptions& options);

}  // namespace hymesh
