// hymesh polar: a case's solution at each angle of attack of a sweep (adapt/polar.hpp).
//
//   hymesh polar cases/naca0012 --alpha -2:8:1 --mach 0.5 -o out/polar_m05
//   hymesh polar cases/naca0012 --alpha -2:8:2 --adapt --cycles 2 -o out/polar_adapt -j 2
//   mpirun -np 2 hymesh polar cases/naca0012 --alpha 0:4:1 -o out/polar_mpi --threads 1
//
// Solves run on one mesh: --mesh, else the case's [flow.mesh], else the case meshed first as
// `hymesh mesh` meshes it, into DIR/mesh/. Each angle starts from its neighbour's solution;
// -j N runs N chains of neighbours in N processes (polar_sweep.hpp). Under mpirun each solve is
// spread over the ranks, rank 0 meshing, printing and writing.
#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <omp.h>
#include <optional>
#include <stdexcept>

#include "commands.hpp"
#include "flow_mesh.hpp"
#include "progress.hpp"
#include "hymesh/adapt_case.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/output_folder.hpp"
#include "hymesh/polar.hpp"
#include "hymesh/steady_solver.hpp"
#include "hymesh/time_left.hpp"

namespace hymesh::app {
namespace {

namespace fs = std::filesystem;

struct PolarArgs {
  std::string case_path, out, mesh, alpha;
  std::optional<double> mach, tolerance;
  std::optional<int> iterations, cycles;
  bool adapt = false;
  int jobs = 1;
  int threads = 0;
  bool plots = true;
  bool quiet = false;
  bool replot = false;
};

std::vector<CaseOverride> overrides(const PolarArgs& a) {
  std::vector<CaseOverride> o;
  using C = CaseOverride;
  if (a.mach) o.push_back(C::number("flow", "mach", *a.mach, "--mach"));
  if (a.iterations) o.push_back(C::integer("flow", "iterations", *a.iterations, "--iterations"));
  if (a.tolerance) o.push_back(C::number("flow", "tolerance", *a.tolerance, "--tolerance"));
  if (a.cycles) o.push_back(C::integer("adapt", "cycles", *a.cycles, "--cycles"));
  return o;
}

std::string point_line(const PolarPoint& p, std::size_t done, std::size_t total, const std::string& eta) {
  const std::string from = p.warm_from ? fmt::format("from alpha {:+.2f}", *p.warm_from) : "cold start";
  const std::string outcome = p.failed ? fmt::format("FAILED ({})", p.message)
                                       : (p.converged ? "converged" : fmt::format("NOT converged ({})", p.message));
  return fmt::format("alpha {:+.2f}: {}; CL {:.6f} CD {:.6f} CM {:.6f}; {} iterations, drop {:.2f} orders, {}; "
                     "{:.1f} s [{} of {}{}{}]",
                     p.alpha_deg, outcome, p.cl, p.cd, p.cm, p.iterations, p.drop_orders, from, p.time_s, done, total,
                     eta.empty() ? "" : ", ", eta);
}

// The closing lines and the exit: a failed angle is an error (2), an unconverged one exit 3.
void conclude(const std::vector<PolarPoint>& points, const fs::path& out, double time_s, Progress& progress) {
  std::string failed, unconverged;
  for (const PolarPoint& p : points) {
    std::string& list = p.failed ? failed : unconverged;
    if (p.failed || !p.converged) list += fmt::format("{}{:+.2f}", list.empty() ? "" : ", ", p.alpha_deg);
  }
  const auto count = [](const std::string& list) { return list.empty() ? 0 : std::count(list.begin(), list.end(), ',') + 1; };
  const long n_failed = count(failed), n_open = count(unconverged);
  progress.line(fmt::format("hymesh polar: {} angles, {} converged, {} not converged, {} failed; {:.1f} s; {}",
                            points.size(), static_cast<long>(points.size()) - n_failed - n_open, n_open, n_failed,
                            time_s, (out / "polar.csv").string()));
  if (!failed.empty())
    throw std::runtime_error(fmt::format("the angle(s) {} failed (polar.json has why); the others are in {}", failed,
                                         (out / "polar.csv").string()));
  if (!unconverged.empty())
    throw NotConvergedError(fmt::format("the angle(s) {} did not converge (polar.csv has each angle's residual "
                                        "drop)", unconverged));
}

// --replot: DIR/polar.json's angles drawn again (and its csv and json rewritten), nothing solved.
void replot(const PolarArgs& a, Progress& progress) {
  const PolarFile f = read_polar_file(fs::path(a.out) / "polar.json");
  write_polar_files(a.out, f.points, f.title, f.settings);
  conclude(f.points, a.out, f.settings.value("time_s", 0.0), progress);
}

void run_polar(const PolarArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool root = world_rank() == 0;
  // Everything that can be refused is checked before anything is made.
  if (root) check_output_folder(a.out);
  const std::vector<double> alphas = parse_alpha_range(a.alpha);
  if (a.jobs < 1) throw InputError("-j", fmt::format("{} processes: at least 1", a.jobs));
  if (a.jobs > 1 && world_size() > 1)
    throw InputError("-j", fmt::format("-j {} under mpirun: the ranks already share each solve; run -j 1 on {} "
                                       "ranks, or -j {} without mpirun", a.jobs, world_size(), a.jobs));
  if (a.adapt && !a.mesh.empty()) throw InputError("--mesh", "--adapt meshes the case itself; drop --mesh");
  if (!a.adapt && a.cycles) throw InputError("--cycles", "--cycles is for --adapt");
  if (a.jobs > 1 && a.threads > 1)
    throw InputError("--threads", fmt::format("-j {} runs {} processes of one thread each (OpenMP's threads do not "
                                              "survive their fork); --threads is for -j 1", a.jobs, a.jobs));
  if (a.threads > 0) omp_set_num_threads(a.threads);
  if (a.jobs > 1) omp_set_num_threads(1);
  const int threads = omp_get_max_threads();
  Progress progress(root ? progress_mode(a.quiet) : ProgressMode::quiet);
  if (a.replot) return replot(a, progress);

  PolarRun run;
  run.out = a.out;
  run.alphas = alphas;
  run.jobs = a.jobs;
  run.plots = a.plots;
  // The time left: the angles left at the mean time of those done, over the worker processes.
  auto t_sweep = std::chrono::steady_clock::now();
  run.on_point = [&](const PolarPoint& p, std::size_t done, std::size_t total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sweep).count();
    progress.line(point_line(p, done, total, time_left_text(items_time_left(done, total, elapsed, a.jobs))));
  };
  run.on_update = [&](const std::string& text) { progress.update(text); };
  std::vector<PolarPoint> points;
  nlohmann::json settings;
  std::string title;
  if (a.adapt) {
    AdaptCase c = read_adapt_case({a.case_path, {}, overrides(a), false});
    c.geometry = one_loop_per_body(std::move(c.geometry));
    title = fmt::format("{} M {} adapted", c.geometry.name, c.flow.mach);
    settings = {{"case", c.case_file.string()}, {"mach", c.flow.mach}, {"adapt", true}};
    progress.line(fmt::format("hymesh polar: {} angles from {} to {} deg, M {}, adaptation loops, {} {}", alphas.size(),
                              alphas.front(), alphas.back(), c.flow.mach, a.jobs, a.jobs == 1 ? "process" : "processes"));
    t_sweep = std::chrono::steady_clock::now();
    points = run_adapt_polar(c, CyclePlan{}, run);
  } else {
    const FlowConfig cfg = read_flow_config(a.case_path, overrides(a));
    std::string source;
    const Mesh mesh = flow_mesh({a.case_path, a.mesh, fs::path(a.out) / "mesh", a.plots, "hymesh polar"}, cfg,
                                progress, source);
    title = fmt::format("{} M {}", cfg.file.parent_path().filename().string(), cfg.mach);
    settings = {{"case", cfg.file.string()}, {"mach", cfg.mach}, {"adapt", false}, {"mesh", source},
                {"cells", mesh.num_cells()}};
    progress.line(fmt::format("hymesh polar: {} angles from {} to {} deg, M {}, {} cells, {} {}, {} {}", alphas.size(),
                              alphas.front(), alphas.back(), cfg.mach, mesh.num_cells(), a.jobs,
                              a.jobs == 1 ? "process" : "processes", world_size(), world_size() == 1 ? "rank" : "ranks"));
    t_sweep = std::chrono::steady_clock::now();
    points = run_solve_polar(cfg, mesh, source, run);
  }
  const double time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  settings["jobs"] = a.jobs;
  settings["ranks"] = world_size();
  settings["threads"] = threads;
  settings["time_s"] = time_s;
  if (root) write_polar_files(a.out, points, title, settings);
  conclude(points, a.out, time_s, progress);
}

}  // namespace

void register_polar(CLI::App& app) {
  auto a = std::make_shared<PolarArgs>();
  CLI::App* cmd = app.add_subcommand("polar", "a case's solution (or adaptation loop) at each angle of a sweep, "
                                              "each started from its neighbour's");
  cmd->add_option("case", a->case_path, "case folder (its case.toml) or a .toml file with a [flow] table")->required();
  cmd->add_option("--alpha", a->alpha, "the angles, A0:A1:STEP in degrees (e.g. -2:8:1)")->required();
  cmd->add_option("-o,--output", a->out, "output folder (polar.csv, polar.json, PNGs, alpha_<A>/ per angle)")
      ->required();
  cmd->add_option("--mach", a->mach, "override the case's Mach number");
  cmd->add_flag("--adapt", a->adapt, "an adaptation loop per angle (the case's [adapt] table) instead of a solve");
  cmd->add_option("-j,--jobs", a->jobs, "processes, each running one chain of neighbouring angles (default 1)");
  cmd->add_option("--mesh", a->mesh, "mesh file for the solves (default: [flow.mesh], else the case meshed first)");
  cmd->add_option("--threads", a->threads, "OpenMP threads with -j 1 (default: OMP_NUM_THREADS); -j N runs "
                                          "one thread per process");
  cmd->add_option("--iterations", a->iterations, "override the iteration limit of each solve");
  cmd->add_option("--tolerance", a->tolerance, "override the residual drop asked for, in orders below the free stream");
  cmd->add_option("--cycles", a->cycles, "with --adapt: at most this many cycles per angle ([adapt] cycles)");
  cmd->add_flag("!--no-plots", a->plots, "skip each angle's PNGs (the polar's own are drawn)");
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing on stdout; errors still go to stderr");
  cmd->add_flag("--replot", a->replot, "solve nothing: draw DIR/polar.json's angles again (csv, json, PNGs)");
  cmd->callback([a] { run_polar(*a); });
}

}  // namespace hymesh::app
