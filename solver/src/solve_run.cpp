#include "hymesh/solve_run.hpp"

#include <cctype>
#include <chrono>
#include <fmt/core.h>
#include <fmt/format.h>
#include <omp.h>
#include <ostream>

#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/solution_output.hpp"
#include "hymesh/solve_folder.hpp"
#include "hymesh/time_left.hpp"

namespace hymesh {

namespace fs = std::filesystem;

namespace {

// The solver's message without its own statement of the outcome ("NOT converged: ...",
// "converged: ..."), which the closing line gives in front of it.
std::string without_prefix(const std::string& message, const std::string& outcome) {
  if (message.size() <= outcome.size()) return message;
  for (std::size_t i = 0; i < outcome.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(message[i])) != outcome[i]) return message;
  // "converged: residual dropped ..." and "diverged at iteration 9: ..." alike.
  std::size_t rest = outcome.size();
  if (message[rest] != ':' && message[rest] != ' ') return message;
  while (rest < message.size() && (message[rest] == ':' || message[rest] == ' ')) ++rest;
  return message.substr(rest);
}

// The settings that the case text must see before its checks (case_override.hpp).
std::vector<CaseOverride> settings_overrides(const SolveSettings& s) {
  std::vector<CaseOverride> overrides;
  if (s.preconditioner)
    overrides.push_back(CaseOverride::string("flow", "preconditioner", *s.preconditioner, "--preconditioner"));
  if (s.tolerance) overrides.push_back(CaseOverride::number("flow", "tolerance", *s.tolerance, "--tolerance"));
  return overrides;
}

// The settings applied to a checked configuration.
FlowConfig with_settings(FlowConfig cfg, const SolveSettings& s) {
  if (s.mach) cfg.mach = *s.mach;
  if (s.alpha_deg) cfg.alpha_deg = *s.alpha_deg;
  if (s.mach || s.alpha_deg)
    for (auto& b : cfg.boundaries) b.bc.state = freestream_state(cfg.mach, cfg.alpha_deg);
  if (s.iterations) cfg.solver.max_iterations = *s.iterations;
  return cfg;
}

}  // namespace

FlowConfig read_solve_config(const fs::path& case_path, const SolveSettings& s) {
  return with_settings(read_flow_config(case_path, settings_overrides(s)), s);
}

FlowConfig parse_solve_config(const std::string& text, const fs::path& name, const SolveSettings& s) {
  return with_settings(parse_flow_config(text, name, settings_overrides(s)), s);
}

std::string iteration_text(int iteration, double residual, double drop_orders, double cfl, const Forces& forces) {
  return fmt::format("iter {:6d}  residual {:.3e}  drop {:5.2f}  CFL {:9.3g}  CL {:.6f}  CD {:.6f}", iteration, residual,
                     drop_orders, cfl, forces.cl, forces.cd);
}

SolveRun run_solve(const FlowConfig& cfg, const Mesh& mesh, const SolveRunOptions& a) {
  const bool root = world_rank() == 0;
  const auto line = [&](const std::string& text) {
    if (a.on_line) a.on_line(text);
  };
  SolveRun run;
  run.geometry = build_fv_geometry(mesh);
  const FvGeometry& g = run.geometry;
  const EulerProblem problem = make_problem(cfg, g);

  std::vector<Conserved>& U = run.state;
  U.assign(g.num_cells(), to_conserved(problem.reference));
  if (!a.restart.empty()) {
    const MeshData rd = read_mesh_file(a.restart);
    if (rd.mesh.num_cells() != g.num_cells())
      throw InputError(a.restart, fmt::format("the solution has {} cells, the mesh {}", rd.mesh.num_cells(),
                                              g.num_cells()));
    U = state_from_mesh_data(rd, a.restart);
  }

  if (root) fs::create_directories(a.out);
  SolverOptions so = cfg.solver;
  so.first_order_start = a.restart.empty();
  bool first = true;
  SolveTimeLeft left(so.residual_drop_orders, so.max_iterations);
  const auto t0 = std::chrono::steady_clock::now();
  so.on_iteration = [&](int it, double res, double drop, double cfl, const Forces& f) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string eta = time_left_text(left.update(it, drop, elapsed));
    if (a.on_iteration)
      a.on_iteration(iteration_text(it, res, drop, cfl, f) + (eta.empty() ? "" : "  " + eta), first);
    first = false;
  };
  line(fmt::format("hymesh solve: {} cells, {} faces, M {} alpha {} deg, {} {}, {} threads{}", g.num_cells(),
                   g.num_faces(), cfg.mach, cfg.alpha_deg, world_size(), world_size() == 1 ? "rank" : "ranks",
                   omp_get_max_threads(), world_size() == 1 ? "" : " each"));
  run.result = solve_steady(problem, so, U);
  const SolveResult& r = run.result;
  SolveFolderInfo info;
  info.mesh_source = a.mesh_source;
  info.restart = a.restart;
  info.plots = a.plots;
  run.report = solve_report_json(cfg, g, r, info);
  if (root) write_solve_folder(a.out, cfg, mesh, g, U, r, info);
  const std::string outcome = r.diverged ? "diverged" : (r.converged ? "converged" : "not converged");
  line(fmt::format("{}: {}; CL {:.8f} CD {:.8f} CM {:.8f}; {} linear iterations; {:.2f} s", outcome,
                   without_prefix(r.message, outcome), r.forces.cl, r.forces.cd, r.forces.cm, r.linear_iterations(),
                   r.time_s));
  return run;
}

}  // namespace hymesh
