// hymesh adapt: the closed loop of mesh, solve, metric, remesh (adapt/adapt_run.hpp).
//
//   hymesh adapt cases/naca0012 -o out/adapt
//   hymesh adapt cases/naca0012 -o out/adapt --resume     after a stop: on from the last complete cycle
//
// The case folder's case.toml gives the geometry and mesh settings, its [flow] table the flow
// (or --flow FILE), its [adapt] table the schedule. An option that sets a table's key is read as
// that key, with its check (adapt_case.hpp). adapt_run.hpp and cycle_output.hpp say what the
// output folder holds.
#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <omp.h>
#include <optional>

#include "commands.hpp"
#include "progress.hpp"
#include "hymesh/output_folder.hpp"
#include "hymesh/adapt_case.hpp"
#include "hymesh/adapt_run.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/time_left.hpp"

namespace hymesh::app {
namespace {

struct AdaptArgs {
  std::string case_path, flow, out;
  int threads = 0;
  AdaptRunOptions run;
  std::optional<int> cycles, iterations;
  std::vector<double> complexities;
  std::optional<double> aspect_ratio_limit, wall_turn_deg;
  std::optional<std::string> output_form, surface_spacing, first_height, goal, remesher;
  bool farfield_merge = false;
  bool quiet = false;
};

std::vector<CaseOverride> overrides(const AdaptArgs& a) {
  std::vector<CaseOverride> o;
  using C = CaseOverride;
  if (a.cycles) o.push_back(C::integer("adapt", "cycles", *a.cycles, "--cycles"));
  if (!a.complexities.empty()) o.push_back(C::numbers("adapt", "complexities", a.complexities, "--complexity"));
  if (a.iterations) o.push_back(C::integer("flow", "iterations", *a.iterations, "--iterations"));
  if (a.aspect_ratio_limit)
    o.push_back(C::number("mesh", "aspect_ratio_limit", *a.aspect_ratio_limit, "--aspect-ratio-limit"));
  if (a.output_form) o.push_back(C::string("mesh", "output", *a.output_form, "--output-form"));
  if (a.surface_spacing) o.push_back(C::string("adapt", "surface_spacing", *a.surface_spacing, "--surface-spacing"));
  if (a.first_height) o.push_back(C::string("adapt", "first_height", *a.first_height, "--first-height"));
  if (a.farfield_merge) o.push_back(C::boolean("adapt", "farfield_merge", true, "--farfield-merge"));
  if (a.wall_turn_deg) o.push_back(C::number("adapt", "wall_turn_deg", *a.wall_turn_deg, "--wall-turn-deg"));
  if (a.goal) o.push_back(C::string("adapt", "goal", *a.goal, "--goal"));
  if (a.remesher) o.push_back(C::string("adapt", "remesher", *a.remesher, "--remesher"));
  return o;
}

void run_adapt(AdaptArgs a) {
  // Under mpirun, rank 0 alone meshes, prints and writes (adapt_run.hpp); every rank solves its
  // part of each cycle's mesh.
  const bool root = world_rank() == 0;
  if (root) check_output_folder(a.out);
  if (a.threads > 0) omp_set_num_threads(a.threads);
  Progress progress(root ? progress_mode(a.quiet) : ProgressMode::quiet);
  a.run.on_line = [&progress](const std::string& line) { progress.line(line); };
  const AdaptCaseSource source{a.case_path, a.flow, overrides(a), !a.run.plan.uniform_levels.empty()};
  a.run.out = a.out;
  AdaptCase c = read_adapt_files(source);
  // The time left: the cycles still planned at the mean time of those done (time_left.hpp); the
  // loop may stop sooner when the forces settle.
  const std::size_t cycles = static_cast<std::size_t>(planned_cycles(
      a.run.plan.uniform_levels.empty() ? c.options : uniform_schedule(c.options, a.run.plan.uniform_levels.size())));
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  a.run.on_cycle = [&done](const CycleRecord&, std::span<const Conserved>) { ++done; };
  a.run.on_stage = [&progress, &done, cycles, t0](int cycle, std::string_view stage) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string eta = time_left_text(items_time_left(std::min(done, cycles), cycles, elapsed));
    progress.update(fmt::format("cycle {}: {}{}", cycle, stage,
                                eta.empty() ? "" : fmt::format("  ({} of at most {} cycles done, {})", done, cycles, eta)),
                    true);
  };
  // Between the stage lines: the solver's iterations, rewritten in place on a terminal and every
  // few seconds into a log, so that a long solve shows how far it is.
  a.run.on_iteration = [&progress](int cycle, std::string_view text) {
    progress.update(fmt::format("cycle {}: solving, {}", cycle, text));
  };
  run_adapt_case(std::move(c), a.run);
}

}  // namespace

void register_adapt(CLI::App& app) {
  auto a = std::make_shared<AdaptArgs>();
  CLI::App* cmd = app.add_subcommand(
      "adapt", "closed adaptation loop: mesh, solve, metric from the density Hessian (or the drag "
      "adjoint's goal), remesh");
  cmd->add_option("case", a->case_path, "case folder (its case.toml)")->required();
  cmd->add_option("-o,--output", a->out, "output folder (cycle-K/ subfolders and report.json)")->required();
  cmd->add_option("--flow", a->flow, "a .toml file with the [flow] and [adapt] tables (default: the case.toml)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: OMP_NUM_THREADS)");
  cmd->add_option("--cycles", a->cycles, "at most this many cycles ([adapt] cycles)");
  cmd->add_option("--complexity", a->complexities,
                  "target complexities of the adapted cycles ([adapt] complexities)")
      ->delimiter(',');
  cmd->add_option("--iterations", a->iterations, "the solver's iteration limit ([flow] iterations)");
  cmd->add_option("--aspect-ratio-limit", a->aspect_ratio_limit,
                  "the split-tree's aspect-ratio limit, 1 (quad-tree) to 128 ([mesh] aspect_ratio_limit)");
  cmd->add_option("--output-form", a->output_form, "the mesh's form: polygon, mixed or triangles ([mesh] output)");
  cmd->add_option("--uniform", a->run.plan.uniform_levels,
                  "instead of adapting: uniformly refined meshes of the same kind, every spacing "
                  "divided by each level (e.g. 1,2,4)")
      ->delimiter(',');
  cmd->add_option("--surface-level", a->run.plan.surface_level,
                  "adapted loops: the geometry's segments and the viscous layers refined as at this "
                  "uniform level (a power of two) on every cycle");
  cmd->add_option("--surface-spacing", a->surface_spacing,
                  "adapted cycles: 'metric' splits the bodies' segments where the solution's metric "
                  "asks, 'geometry' keeps the case's polygon ([adapt] surface_spacing)");
  cmd->add_option("--first-height", a->first_height,
                  "adapted cycles: 'metric' starts the viscous layers at the metric's wall-normal "
                  "spacing where it is coarser than the case's first height, 'case' keeps the "
                  "case's ([adapt] first_height)");
  cmd->add_flag("--farfield-merge", a->farfield_merge,
                "adapted cycles: far-field segments of the outer loop also merge where the metric "
                "asks for coarser ones ([adapt] farfield_merge = true)");
  cmd->add_option("--wall-turn-deg", a->wall_turn_deg,
                  "adapted cycles on a curved wall: its pieces turn by at most this many degrees "
                  "at complexity [adapt] wall_turn_complexity C, times sqrt(C / N) at complexity N "
                  "([adapt] wall_turn_deg; 0: off)");
  cmd->add_option("--goal", a->goal,
                  "adapted cycles: the metric from the density Hessian ('density') or from the "
                  "flux Hessians weighted by the drag adjoint ('drag'; [adapt] goal)");
  cmd->add_option("--remesher", a->remesher,
                  "adapted cycles: the hybrid split-tree mesher ('splittree') or BAMG's anisotropic "
                  "triangles ('bamg', the freefem++ package's ffbamg; [adapt] remesher)");
  cmd->add_flag("!--no-pictures", a->run.pictures, "skip the PNG pictures");
  cmd->add_flag("--resume", a->run.resume,
                "continue the run in the output folder after its last complete cycle (the same case, "
                "flow file and options; from cycle 0 when none is complete)");
  cmd->add_flag("-q,--quiet", a->quiet,
                "print nothing on stdout (no stage or cycle lines, no closing line); errors still go to stderr");
  cmd->callback([a] { run_adapt(*a); });
}

}  // namespace hymesh::app
