#include "hymesh/adapt_run.hpp"

#include <cstdio>
#include <fmt/format.h>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "hymesh/adapt_report.hpp"
#include "hymesh/adapt_resume.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/cycle_output.hpp"
#include "hymesh/cycle_pictures.hpp"
#include "hymesh/cycle_solve.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/solve_run.hpp"

namespace hymesh {

namespace fs = std::filesystem;

AdaptOptions uniform_schedule(AdaptOptions options, std::size_t levels) {
  options.max_cycles = static_cast<int>(levels);
  options.complexities.resize(levels > 1 ? levels - 1 : 1, options.complexities.back());
  options.force_tolerance = 0.0;
  options.goal = MetricGoal::density;
  return options;
}

namespace {

// What the loop's callbacks share over one run: the cycle's meshing and solution for its files,
// and the per-cycle figures the run's report lists.
struct RunState {
  RunState(bool is_root, const AdaptCase& adapt_case, const AdaptRunOptions& options)
      : root(is_root), c(adapt_case), run(options), mesher(adapt_case, options.plan),
        settings(run_settings_json(adapt_case, options.plan)) {}
  bool root;  // rank 0 (the only rank on one process): the one that meshes, prints and writes
  const AdaptCase& c;
  const AdaptRunOptions& run;
  CycleMesher mesher;
  CycleMesh made;
  CycleSolution solution;
  std::map<int, nlohmann::json> listed;   // per cycle, the figures of its files for DIR/report.json
  std::map<int, nlohmann::json> surface;  // the metric surface spacing of each cycle
  nlohmann::json settings;                // run_settings_json
  std::vector<nlohmann::json> entries;    // DIR/report.json's entry of each complete cycle
};

// DIR/report.json: the settings, the complete cycles and whether the run ended (then with its
// stop reason); rewritten after every cycle, so that it always lists the cycles a resumed run
// can start after (adapt_resume.hpp).
void write_run_report(const RunState& s, const std::string* stop_reason) {
  if (!s.root) return;
  nlohmann::json report = s.settings;
  report["finished"] = stop_reason != nullptr;
  if (stop_reason) report["stop_reason"] = *stop_reason;
  report["complete_cycles"] = s.entries.size();
  report["cycles"] = s.entries;
  double total = 0.0;
  for (const nlohmann::json& e : s.entries) total += e["time_s"].get<double>();
  report["time_s"] = total;
  write_file_atomically(s.run.out / "report.json", [&](std::ostream& os) { os << report.dump(2) << "\n"; });
}

void emit(const AdaptRunOptions& run, const std::string& line) {
  if (world_rank() != 0) return;
  if (run.on_line) {
    run.on_line(line);
    return;
  }
  fmt::print("{}\n", line);
  std::fflush(stdout);
}

void stage(const AdaptRunOptions& run, int cycle, std::string_view name) {
  if (run.on_stage) run.on_stage(cycle, name);
}

AdaptCallbacks callbacks(RunState& s) {
  AdaptCallbacks cb;
  cb.make_mesh = [&s](int cycle, const MeshRequest& request) {
    stage(s.run, cycle, "meshing");
    Mesh mesh;
    if (s.root) {
      s.made = s.mesher.make(cycle, request);
      if (s.made.surface)
        s.surface[cycle] = surface_json(*s.made.surface, s.made.max_turn_deg, s.c.options.surface.gradation);
      mesh = std::move(s.made.mesh);  // the geometry stays for the cycle's files
    }
    broadcast_mesh(mesh);
    return mesh;
  };
  cb.solve = [&s](int cycle, const Mesh& mesh, std::vector<Conserved>& state) {
    stage(s.run, cycle, "solving");
    if (cycle == 0 && !s.run.initial_state.empty()) {
      if (s.run.initial_state.size() != static_cast<std::size_t>(mesh.num_cells()))
        throw std::logic_error(fmt::format("cycle 0: an initial state of {} cells for a mesh of {}",
                                           s.run.initial_state.size(), mesh.num_cells()));
      state = s.run.initial_state;
    }
    FlowConfig flow = s.c.flow;
    if (s.root && s.run.on_iteration)
      flow.solver.on_iteration = [&s, cycle](int it, double res, double drop, double cfl, const Forces& f) {
        s.run.on_iteration(cycle, iteration_text(it, res, drop, cfl, f));
      };
    s.solution = solve_cycle(flow, mesh, state, s.c.options.goal, cycle);
    if (s.solution.solve.diverged) {
      const fs::path dir = s.root ? write_failed_cycle(s.run.out, cycle, mesh, s.solution.solve) : fs::path();
      throw std::runtime_error(fmt::format("cycle {}: the solution diverged: {} (its mesh and "
                                           "iterations: {})", cycle, s.solution.solve.message, dir.string()));
    }
    if (!s.solution.note.empty()) emit(s.run, s.solution.note);
    return s.solution.outcome;
  };
  cb.write_cycle = [&s](const CycleRecord& r, const Mesh& mesh, std::span<const Conserved> state,
                        std::span<const Metric> metric) {
    if (s.root) {
      stage(s.run, r.cycle, "writing");
      nlohmann::json extra = nlohmann::json::object();
      if (auto it = s.surface.find(r.cycle); it != s.surface.end()) extra["surface_spacing"] = it->second;
      const CycleData d{r, mesh, state, metric, s.solution, s.made.geometry, s.c.flow};
      // Made whole under DIR/incomplete/ and renamed into place, so that DIR/cycle-K/ is always a
      // complete cycle (adapt_resume.hpp).
      const fs::path staging = s.run.out / "incomplete";
      const std::string name = fmt::format("cycle-{}", r.cycle);
      fs::remove_all(staging / name);
      s.listed[r.cycle] = write_cycle_files(staging, d, extra);
      if (s.run.pictures)
        write_cycle_pictures(staging / name, s.c.geometry, r.cycle, mesh, state, metric, s.solution.outcome.adjoint);
      fs::remove_all(s.run.out / name);
      fs::rename(staging / name, s.run.out / name);
      std::error_code not_empty;
      fs::remove(staging, not_empty);
    }
    if (s.run.on_cycle) s.run.on_cycle(r, state);
  };
  cb.progress = [&s](const CycleRecord& r) {
    nlohmann::json entry = cycle_json(r);
    if (auto it = s.listed.find(r.cycle); it != s.listed.end()) entry.update(it->second);
    s.entries.push_back(std::move(entry));
    write_run_report(s, nullptr);
    const auto it = s.surface.find(r.cycle);
    emit(s.run, progress_line(r, it == s.surface.end() ? nullptr : &it->second, s.solution.transfer_orders,
                              s.c.options.goal));
  };
  return cb;
}

// The resume point of DIR (adapt_resume.hpp), after rank 0 has removed what the stopped run
// left beyond its complete cycles; every rank reads the files itself.
std::optional<ResumePoint> resume_point(const RunState& s) {
  std::optional<ResumePoint> p = read_resume_point(s.run.out, s.settings);
  if (s.root) remove_incomplete_cycles(s.run.out, p ? static_cast<int>(p->entries.size()) : 0);
  if (!p) emit(s.run, fmt::format("hymesh adapt: {} holds no complete cycle; starting at cycle 0", s.run.out.string()));
  else emit(s.run, fmt::format("hymesh adapt: resuming {} after its complete cycles 0 to {}", s.run.out.string(),
                               p->entries.size() - 1));
  return p;
}

}  // namespace

AdaptResult run_adapt_case(AdaptCase c, const AdaptRunOptions& run) {
  check_cycle_plan(run.plan);
  if (!run.plan.uniform_levels.empty()) c.options = uniform_schedule(c.options, run.plan.uniform_levels.size());
  const bool root = world_rank() == 0;
  if (root) fs::create_directories(run.out);
  RunState s(root, c, run);
  std::optional<ResumePoint> resumed;
  if (run.resume) resumed = resume_point(s);
  else if (root) remove_incomplete_cycles(run.out, 0);
  if (resumed) s.entries = resumed->entries;
  const AdaptResult result = run_adaptation(c.options, callbacks(s), resumed ? &resumed->start : nullptr);
  write_run_report(s, &result.stop_reason);
  double total = 0.0;
  for (const CycleRecord& r : result.cycles) total += r.time_s;
  emit(run, fmt::format("hymesh adapt: {} cycles ({}), {:.1f} s; report in {}", result.cycles.size(),
                        result.stop_reason, total, (run.out / "report.json").string()));
  std::string unconverged;
  for (const CycleRecord& r : result.cycles)
    if (!r.converged) unconverged += fmt::format("{}{}", unconverged.empty() ? "" : ", ", r.cycle);
  if (!unconverged.empty())
    throw NotConvergedError(fmt::format("the solve of cycle(s) {} did not converge (report.json has each "
                                        "cycle's residual drop)", unconverged));
  return result;
}

AdaptCase read_adapt_files(const AdaptCaseSource& source) {
  AdaptCase c = read_adapt_case(source);
  c.geometry = one_loop_per_body(std::move(c.geometry));
  return c;
}

AdaptResult run_adapt_files(const AdaptCaseSource& source, const AdaptRunOptions& run) {
  return run_adapt_case(read_adapt_files(source), run);
}

}  // namespace hymesh
