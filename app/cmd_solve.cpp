// hymesh solve: steady Euler solution of a case.
//
//   hymesh solve cases/ramp30 -o out/ramp                 mesh from the case's [flow.mesh]
//   hymesh solve cases/naca0012/flow_m08.toml --mesh tests/data/mesh_NACA0012_inv.su2 -o out/su2
//   hymesh solve CASE -o out2 --restart out/solution.h5    continue from a solution
//   hymesh solve cases/step_m2 -o out/step                no [flow.mesh]: meshed first
//
// With neither --mesh nor a [flow.mesh] table the case is meshed first as `hymesh mesh` meshes it
// (mesh_case.hpp): its mesh files and pictures go into the output folder too, its meshing report
// as mesh_report.json.
//
// Writes into the output folder:
//   solution.h5 + solution.xdmf, solution.vtu   fields rho, u, v, p, mach, conserved (4 comps)
//   solution.cgns                               the same as CGNS (SIDS names, BCs by marker kind)
//   wall_cp.csv, wall_cp.png                    Cp at every slip-wall face midpoint, per marker
//   residual.csv, residual.png                  residual, CL, CD, CM, CFL per iteration
//   report.json                                 cl, cd, cm, iterations, residual_drop_orders,
//                                               converged, cells, time_s, ...
// A divergence writes the last good state and report.json, then exits non-zero.
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <stdexcept>

#include "commands.hpp"
#include "mesh_case.hpp"
#include "output_folder.hpp"
#include "progress.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/io.hpp"
#include "hymesh/solution_output.hpp"
#include "hymesh/steady_solver.hpp"
#include "hymesh/xy_plot.hpp"

namespace hymesh::app {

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

namespace fs = std::filesystem;

struct SolveArgs {
  std::string case_path;
  std::string mesh;
  std::string out;
  std::string restart;
  int threads = 0;
  std::optional<double> mach, alpha;
  std::optional<int> iterations;
  std::optional<double> tolerance;
  std::optional<std::string> preconditioner;
  bool plots = true;
  bool quiet = false;
};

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

FlowConfig flow_config(const SolveArgs& a) {
  std::vector<CaseOverride> overrides;
  if (a.preconditioner)
    overrides.push_back(CaseOverride::string("flow", "preconditioner", *a.preconditioner, "--preconditioner"));
  if (a.tolerance) overrides.push_back(CaseOverride::number("flow", "tolerance", *a.tolerance, "--tolerance"));
  FlowConfig cfg = read_flow_config(a.case_path, overrides);
  if (a.mach) cfg.mach = *a.mach;
  if (a.alpha) cfg.alpha_deg = *a.alpha;
  if (a.mach || a.alpha)
    for (auto& b : cfg.boundaries) b.bc.state = freestream_state(cfg.mach, cfg.alpha_deg);
  if (a.iterations) cfg.solver.max_iterations = *a.iterations;
  return cfg;
}

// The mesh to solve on: --mesh, else the case's [flow.mesh], else the case meshed as `hymesh
// mesh` meshes it, its files written into the output folder. `source` names it for report.json.
Mesh read_or_make_mesh(const SolveArgs& a, const FlowConfig& cfg, Progress& progress, std::string& source) {
  if (!a.mesh.empty()) {
    source = a.mesh;
    return read_mesh_file(a.mesh).mesh;
  }
  if (cfg.mesh) {
    source = "[flow.mesh] " + cfg.mesh->generator;
    return generate_flow_mesh(*cfg.mesh);
  }
  progress.line(fmt::format("hymesh solve: no --mesh and no [flow.mesh]: meshing the case first, as `hymesh mesh` "
                            "does, into {}",
                            a.out));
  MeshCaseOptions mo;
  mo.pictures = a.plots;
  mo.report_name = "mesh_report.json";  // report.json is the solve's
  try {
    MeshedCase m = mesh_case(a.case_path, a.out, mo, progress);
    source = m.meshes.empty() ? m.report.string() : m.meshes.front().string();
    return std::move(m.result.mesh);
  } catch (const InputError& e) {
    throw InputError(cfg.file.string(), fmt::format("no --mesh and no [flow.mesh], and the case does not mesh: {}",
                                                    e.what()));
  }
}

// Under mpirun, rank 0 reads or makes the mesh and sends it to the others.
Mesh solve_mesh(const SolveArgs& a, const FlowConfig& cfg, Progress& progress, std::string& source) {
  Mesh mesh;
  if (world_rank() == 0) mesh = read_or_make_mesh(a, cfg, progress, source);
  broadcast_mesh(mesh);
  return mesh;
}

nlohmann::json solve_report(const SolveArgs& a, const FlowConfig& cfg, const FvGeometry& g, const SolveResult& r,
                            const std::string& mesh_source) {
  nlohmann::json j;
  j["case"] = cfg.file.string();
  j["mesh"] = mesh_source;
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

void write_solve_outputs(const SolveArgs& a, const FlowConfig& cfg, const Mesh& mesh, const FvGeometry& g,
                         const std::vector<Conserved>& U, const SolveResult& r, const std::string& mesh_source);

void run_solve(const SolveArgs& a) {
  // Under mpirun, rank 0 alone prints and writes; every rank solves its part.
  const bool root = world_rank() == 0;
  if (root) check_output_folder(a.out);
  Progress progress(root ? progress_mode(a.quiet) : ProgressMode::quiet);
  const FlowConfig cfg = flow_config(a);
  if (a.threads > 0) omp_set_num_threads(a.threads);

  std::string mesh_source;
  const Mesh mesh = solve_mesh(a, cfg, progress, mesh_source);
  const FvGeometry g = build_fv_geometry(mesh);
  const EulerProblem problem = make_problem(cfg, g);

  std::vector<Conserved> U(g.num_cells(), to_conserved(problem.reference));
  if (!a.restart.empty()) {
    const MeshData rd = read_mesh_file(a.restart);
    if (rd.mesh.num_cells() != g.num_cells())
      throw InputError(a.restart, fmt::format("the solution has {} cells, the mesh {}", rd.mesh.num_cells(),
                                              g.num_cells()));
    U = state_from_mesh_data(rd, a.restart);
  }

  if (root) fs::create_directories(a.out);
  const fs::path out(a.out);
  SolverOptions so = cfg.solver;
  so.first_order_start = a.restart.empty();
  bool first = true;
  so.on_iteration = [&](int it, double res, double drop, double cfl, const Forces& f) {
    progress.update(fmt::format("iter {:6d}  residual {:.3e}  drop {:5.2f}  CFL {:9.3g}  CL {:.6f}  CD {:.6f}", it,
                                res, drop, cfl, f.cl, f.cd),
                    first);
    first = false;
  };
  progress.line(fmt::format("hymesh solve: {} cells, {} faces, M {} alpha {} deg, {} {}, {} threads{}", g.num_cells(),
                            g.num_faces(), cfg.mach, cfg.alpha_deg, world_size(), world_size() == 1 ? "rank" : "ranks",
                            omp_get_max_threads(), world_size() == 1 ? "" : " each"));
  const SolveResult r = solve_steady(problem, so, U);
  if (root) write_solve_outputs(a, cfg, mesh, g, U, r, mesh_source);
  // The closing line whether or not stdout is a terminal: a redirected run's log ends with its
  // outcome.
  const std::string outcome = r.diverged ? "diverged" : (r.converged ? "converged" : "not converged");
  progress.line(fmt::format("{}: {}; CL {:.8f} CD {:.8f} CM {:.8f}; {} linear iterations; {:.2f} s", outcome,
                            without_prefix(r.message, outcome), r.forces.cl, r.forces.cd, r.forces.cm,
                            r.linear_iterations(), r.time_s));
  if (r.diverged)
    throw std::runtime_error(fmt::format("the solution diverged ({}); the last good state is in {}", r.message,
                                         (out / "solution.h5").string()));
  if (!r.converged)
    throw NotConvergedError(fmt::format("the solve did not converge ({}); its last state is in {}", r.message,
                                        (out / "solution.h5").string()));
}

void write_solve_outputs(const SolveArgs& a, const FlowConfig& cfg, const Mesh& mesh, const FvGeometry& g,
                         const std::vector<Conserved>& U, const SolveResult& r, const std::string& mesh_source) {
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
  const nlohmann::json j = solve_report(a, cfg, g, r, mesh_source);
  write_file_atomically(out / "report.json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  if (a.plots) write_plots(out, g, r);
}

}  // namespace

void register_solve(CLI::App& app) {
  auto a = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "steady Euler solution of a case ([flow] table of its case.toml)");
  cmd->add_option("case", a->case_path, "case folder (its case.toml) or a .toml file with a [flow] table")->required();
  cmd->add_option("--mesh", a->mesh,
                  "mesh file (.h5, .su2, .msh); default: the case's [flow.mesh], else the case meshed as by "
                  "`hymesh mesh`");
  cmd->add_option("-o,--output", a->out, "output folder")->required();
  cmd->add_option("--restart", a->restart, "start from this solution (.h5 with a 'conserved' field)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: OMP_NUM_THREADS)");
  cmd->add_option("--mach", a->mach, "override the case's Mach number");
  cmd->add_option("--alpha", a->alpha, "override the case's angle of attack (degrees)");
  cmd->add_option("--iterations", a->iterations, "override the iteration limit");
  cmd->add_option("--tolerance", a->tolerance, "override the residual drop asked for, in orders of magnitude");
  cmd->add_option("--preconditioner", a->preconditioner,
                  "override the case's preconditioner: ilu, mg (agglomeration multigrid), asm, ...");
  cmd->add_flag("!--no-plots", a->plots, "skip the PNG plots (and, when the case is meshed first, its pictures)");
  cmd->add_flag("-q,--quiet", a->quiet,
                "print nothing on stdout (no progress, no closing line); errors still go to stderr");
  cmd->callback([a] { run_solve(*a); });
}

}  // namespace hymesh::app
