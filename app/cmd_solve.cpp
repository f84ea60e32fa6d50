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
// Writes into the output folder what solve_folder.hpp lists: the solution (.h5/.xdmf, .vtu,
// .cgns), wall Cp and residual (CSV + PNG), report.json.
// A divergence writes the last good state and report.json, then exits non-zero.
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <fmt/format.h>
#include <omp.h>
#include <stdexcept>

#include "commands.hpp"
#include "mesh_case.hpp"
#include "output_folder.hpp"
#include "progress.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/io.hpp"
#include "hymesh/solution_output.hpp"
#include "hymesh/solve_folder.hpp"
#include "hymesh/steady_solver.hpp"
#include "hymesh/time_left.hpp"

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

void run_solve(const SolveArgs& a) {
  // Under mpirun, rank 0 alone prints and writes; every rank solves its part.
  const bool root = world_rank() == 0;
  if (root) check_output_folder(a.out);
  Progress progress(root ? progress_mode(a.quiet) : ProgressMode::quiet);
  const FlowConfig cfg = flow_config(a);
  if (a.threads > 0) omp_set_num_threads(a.threads);

  std::string mesh_source;
  const Mesh mesh = flow_mesh({a.case_path, a.mesh, a.out, a.plots, "hymesh solve"}, cfg, progress, mesh_source);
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
  SolveTimeLeft left(so.residual_drop_orders, so.max_iterations);
  const auto t0 = std::chrono::steady_clock::now();
  so.on_iteration = [&](int it, double res, double drop, double cfl, const Forces& f) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string eta = time_left_text(left.update(it, drop, elapsed));
    progress.update(fmt::format("iter {:6d}  residual {:.3e}  drop {:5.2f}  CFL {:9.3g}  CL {:.6f}  CD {:.6f}{}{}", it,
                                res, drop, cfl, f.cl, f.cd, eta.empty() ? "" : "  ", eta),
                    first);
    first = false;
  };
  progress.line(fmt::format("hymesh solve: {} cells, {} faces, M {} alpha {} deg, {} {}, {} threads{}", g.num_cells(),
                            g.num_faces(), cfg.mach, cfg.alpha_deg, world_size(), world_size() == 1 ? "rank" : "ranks",
                            omp_get_max_threads(), world_size() == 1 ? "" : " each"));
  const SolveResult r = solve_steady(problem, so, U);
  if (root) {
    SolveFolderInfo info;
    info.mesh_source = mesh_source;
    info.restart = a.restart;
    info.plots = a.plots;
    write_solve_folder(out, cfg, mesh, g, U, r, info);
  }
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
