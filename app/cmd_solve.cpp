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
// What it writes into the output folder: solve_run.hpp.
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
#include "flow_mesh.hpp"
#include "progress.hpp"
#include "hymesh/output_folder.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/io.hpp"
#include "hymesh/solve_run.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh::app {

namespace {

struct SolveArgs {
  std::string case_path;
  std::string mesh;
  std::string out;
  std::string restart;
  int threads = 0;
  SolveSettings settings;
  bool plots = true;
  bool quiet = false;
};

void run_solve_command(const SolveArgs& a) {
  // Under mpirun, rank 0 alone prints and writes; every rank solves its part.
  const bool root = world_rank() == 0;
  if (root) check_output_folder(a.out);
  Progress progress(root ? progress_mode(a.quiet) : ProgressMode::quiet);
  const FlowConfig cfg = read_solve_config(a.case_path, a.settings);
  if (a.threads > 0) omp_set_num_threads(a.threads);

  SolveRunOptions o;
  o.out = a.out;
  o.restart = a.restart;
  o.plots = a.plots;
  const Mesh mesh = flow_mesh({a.case_path, a.mesh, a.out, a.plots, "hymesh solve"}, cfg, progress, o.mesh_source);
  // The closing line is a line whether or not stdout is a terminal: a redirected run's log ends
  // with its outcome.
  o.on_line = [&](std::string_view l) { progress.line(l); };
  o.on_iteration = [&](std::string_view text, bool first) { progress.update(text, first); };
  const SolveResult r = run_solve(cfg, mesh, o).result;
  const std::filesystem::path solution = std::filesystem::path(a.out) / "solution.h5";
  if (r.diverged)
    throw std::runtime_error(
        fmt::format("the solution diverged ({}); the last good state is in {}", r.message, solution.string()));
  if (!r.converged)
    throw NotConvergedError(
        fmt::format("the solve did not converge ({}); its last state is in {}", r.message, solution.string()));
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
  cmd->add_option("--mach", a->settings.mach, "override the case's Mach number");
  cmd->add_option("--alpha", a->settings.alpha_deg, "override the case's angle of attack (degrees)");
  cmd->add_option("--iterations", a->settings.iterations, "override the iteration limit");
  cmd->add_option("--tolerance", a->settings.tolerance, "override the residual drop asked for, in orders of magnitude");
  cmd->add_option("--preconditioner", a->settings.preconditioner,
                  "override the case's preconditioner: auto (mg on one process, ilu on ranks), ilu, mg (agglomeration multigrid), asm, ...");
  cmd->add_flag("!--no-plots", a->plots, "skip the PNG plots (and, when the case is meshed first, its pictures)");
  cmd->add_flag("-q,--quiet", a->quiet,
                "print nothing on stdout (no progress, no closing line); errors still go to stderr");
  cmd->callback([a] { run_solve_command(*a); });
}

}  // namespace hymesh::app
