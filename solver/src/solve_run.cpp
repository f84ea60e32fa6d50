#include "hymesh/solve_run.hpp"

#include <cctype>
#include <fmt/core.h>
#include <fmt/format.h>
#include <omp.h>
#include <ostream>

#include "hymesh/atomic_file.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/solution_output.hpp"
#include "hymesh/xy_plot.hpp"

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

MeshData solution_data(const Mesh& mesh, const std::vector<Conserved>& U, const FlowConfig& cfg,
                       const SolveResult& r) {
  MeshData d = solution_mesh_data(mesh, U);
  d.metadata = {{"solver", "hymesh solve"},
                {"mach", fmt::format("{}", cfg.mach)},
                {"alpha_deg", fmt::format("{}", cfg.alpha_deg)},
                {"iterations", fmt::format("{}", r.iterations)},
                {"cl", fmt::format("{:.10g}", r.forces.cl)},
                {"cd", fmt::format("{:.10g}", r.forces.cd)}};
  // The CGNS writer names each marker's BCType from its kind; the .h5 keeps them for a later convert.
  for (const FlowBoundary& b : cfg.boundaries)
    d.metadata.emplace_back(std::string(kMetaBoundaryKindPrefix) + b.marker, std::string(bc_kind_name(b.bc.kind)));
  return d;
}

nlohmann::json solve_report(const SolveRunOptions& a, const FlowConfig& cfg, const FvGeometry& g, const SolveResult& r) {
  nlohmann::json j;
  j["case"] = cfg.file.string();
  j["mesh"] = a.mesh_source;
  j["mach"] = cfg.mach;
  j["alpha_deg"] = cfg.alpha_deg;
  j["flux"] = std::string(flux_scheme_name(cfg.disc.flux.scheme));
  j["order"] = cfg.disc.order;
  j["scheme"] = cfg.solver.scheme == TimeScheme::newton_krylov ? "newton_krylov" : "explicit";
  j["cl"] = r.forces.cl;
  j["cd"] = r.forces.cd;
  j["cm"] = r.forces.cm;
  j["iterations"] = r.iterations;
  j["first_order_iterations"] = r.first_order_iterations;  // of "iterations": the first-order start's
  j["residual_initial"] = r.initial_residual;
  j["residual_final"] = r.final_residual;
  j["residual_drop_orders"] = r.drop_orders;
  j["converged"] = r.converged;
  j["diverged"] = r.diverged;
  j["message"] = r.message;
  j["linear_iterations"] = r.linear_iterations();
  j["rejected_steps"] = r.rejected_steps();
  j["cells"] = g.num_cells();
  j["faces"] = g.num_faces();
  j["threads"] = omp_get_max_threads();
  j["time_s"] = r.time_s;
  j["restart"] = a.restart;
  j["ranks"] = {{"ranks", r.ranks.ranks},
                {"edge_cut", r.ranks.edge_cut},
                {"imbalance", r.ranks.imbalance},
                {"halo_cells_max", r.ranks.halo_cells_max},
                {"communication_s", r.ranks.communication_s}};
  return j;
}

// In-process charts (xy_plot.hpp): a Python start-up per picture cost more than a whole solve's
// output on SU2's mesh.
void write_plots(const fs::path& out, const FvGeometry& g, const SolveResult& r) {
  XyPanel cp{"wall pressure coefficient", "x", "Cp (negative up)", false, true, {}};
  for (std::size_t m = 0; m < g.markers.size(); ++m) {
    XySeries s{g.markers[m], {}, {}, true};
    for (const WallPoint& w : r.wall_cp)
      if (w.marker == static_cast<int>(m)) {
        s.x.push_back(w.x.x);
        s.y.push_back(w.cp);
      }
    if (!s.x.empty()) cp.series.push_back(std::move(s));
  }
  write_xy_png(out / "wall_cp.png", {cp}, 840, 540);
  XyPanel res{"convergence", "iteration", "RMS density residual", true, false, {}};
  XyPanel forces{"forces", "iteration", "", false, false, {}};
  XySeries rs{"", {}, {}, false}, cl{"CL", {}, {}, false}, cd{"CD", {}, {}, false};
  for (const IterationRecord& h : r.history) {
    rs.x.push_back(h.iteration);
    rs.y.push_back(h.residual);
    cl.x.push_back(h.iteration);
    cl.y.push_back(h.cl);
    cd.x.push_back(h.iteration);
    cd.y.push_back(h.cd);
  }
  res.series.push_back(std::move(rs));
  forces.series.push_back(std::move(cl));
  forces.series.push_back(std::move(cd));
  write_xy_png(out / "residual.png", {res, forces}, 600, 480);
}

void write_solve_outputs(const SolveRunOptions& a, const FlowConfig& cfg, const Mesh& mesh, const FvGeometry& g,
                         const std::vector<Conserved>& U, const SolveResult& r, const nlohmann::json& j) {
  const fs::path out(a.out);
  const MeshData solution = solution_data(mesh, U, cfg, r);
  // The CGNS file first: it is the one that can refuse a mesh (a marker name longer than CGNS's 32
  // characters), and a refusal then leaves no output at all.
  write_mesh_file(out / "solution.cgns", solution);
  write_mesh_file(out / "solution.h5", solution);
  write_mesh_file(out / "solution.vtu", solution);
  write_file_atomically(out / "wall_cp.csv", [&](std::ostream& os) {
    os << "marker,face,x,y,cp\n";
    for (const WallPoint& w : r.wall_cp)
      os << fmt::format("{},{},{:.10g},{:.10g},{:.10g}\n", g.markers[w.marker], w.face, w.x.x, w.x.y, w.cp);
  });
  write_file_atomically(out / "residual.csv", [&](std::ostream& os) { write_iteration_history(os, r.history); });
  write_file_atomically(out / "report.json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  if (a.plots) write_plots(out, g, r);
}


}  // namespace

FlowConfig read_solve_config(const fs::path& case_path, const SolveSettings& s) {
  std::vector<CaseOverride> overrides;
  if (s.preconditioner)
    overrides.push_back(CaseOverride::string("flow", "preconditioner", *s.preconditioner, "--preconditioner"));
  if (s.tolerance) overrides.push_back(CaseOverride::number("flow", "tolerance", *s.tolerance, "--tolerance"));
  FlowConfig cfg = read_flow_config(case_path, overrides);
  if (s.mach) cfg.mach = *s.mach;
  if (s.alpha_deg) cfg.alpha_deg = *s.alpha_deg;
  if (s.mach || s.alpha_deg)
    for (auto& b : cfg.boundaries) b.bc.state = freestream_state(cfg.mach, cfg.alpha_deg);
  if (s.iterations) cfg.solver.max_iterations = *s.iterations;
  return cfg;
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
  so.on_iteration = [&](int it, double res, double drop, double cfl, const Forces& f) {
    if (a.on_iteration)
      a.on_iteration(fmt::format("iter {:6d}  residual {:.3e}  drop {:5.2f}  CFL {:9.3g}  CL {:.6f}  CD {:.6f}", it,
                                 res, drop, cfl, f.cl, f.cd),
                     first);
    first = false;
  };
  line(fmt::format("hymesh solve: {} cells, {} faces, M {} alpha {} deg, {} {}, {} threads{}", g.num_cells(),
                   g.num_faces(), cfg.mach, cfg.alpha_deg, world_size(), world_size() == 1 ? "rank" : "ranks",
                   omp_get_max_threads(), world_size() == 1 ? "" : " each"));
  run.result = solve_steady(problem, so, U);
  const SolveResult& r = run.result;
  run.report = solve_report(a, cfg, g, r);
  if (root) write_solve_outputs(a, cfg, mesh, g, U, r, run.report);
  const std::string outcome = r.diverged ? "diverged" : (r.converged ? "converged" : "not converged");
  line(fmt::format("{}: {}; CL {:.8f} CD {:.8f} CM {:.8f}; {} linear iterations; {:.2f} s", outcome,
                   without_prefix(r.message, outcome), r.forces.cl, r.forces.cd, r.forces.cm, r.linear_iterations(),
                   r.time_s));
  return run;
}

}  // namespace hymesh
