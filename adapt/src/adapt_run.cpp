#include "hymesh/adapt_run.hpp"

#include <cstdio>
#include <fmt/format.h>
#include <map>
#include <stdexcept>
#include <utility>

#include "hymesh/adapt_report.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/cycle_output.hpp"
#include "hymesh/cycle_pictures.hpp"
#include "hymesh/cycle_solve.hpp"
#include "hymesh/distributed.hpp"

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
  bool root;  // rank 0 (the only rank on one process): the one that meshes, prints and writes
  const AdaptCase& c;
  const AdaptRunOptions& run;
  CycleMesher mesher;
  CycleMesh made;
  CycleSolution solution;
  std::map<int, nlohmann::json> listed;   // per cycle, for DIR/report.json
  std::map<int, nlohmann::json> surface;  // the metric surface spacing of each cycle
};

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
    s.solution = solve_cycle(s.c.flow, mesh, state, s.c.options.goal, cycle);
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
      s.listed[r.cycle] = write_cycle_files(s.run.out, d, extra);
      if (s.run.pictures)
        write_cycle_pictures(s.run.out / fmt::format("cycle-{}", r.cycle), s.c.geometry, r.cycle, mesh, state,
                             metric, s.solution.outcome.adjoint);
    }
    if (s.run.on_cycle) s.run.on_cycle(r, state);
  };
  cb.progress = [&s](const CycleRecord& r) {
    const auto it = s.surface.find(r.cycle);
    emit(s.run, progress_line(r, it == s.surface.end() ? nullptr : &it->second, s.solution.transfer_orders,
                              s.c.options.goal));
  };
  return cb;
}

}  // namespace

AdaptResult run_adapt_case(AdaptCase c, const AdaptRunOptions& run) {
  check_cycle_plan(run.plan);
  if (!run.plan.uniform_levels.empty()) c.options = uniform_schedule(c.options, run.plan.uniform_levels.size());
  const bool root = world_rank() == 0;
  if (root) fs::create_directories(run.out);
  RunState s{root, c, run, CycleMesher(c, run.plan), {}, {}, {}, {}};
  nlohmann::json report = run_settings_json(c, run.plan);
  const AdaptResult result = run_adaptation(c.options, callbacks(s));
  report["stop_reason"] = result.stop_reason;
  report["cycles"] = nlohmann::json::array();
  double total = 0.0;
  for (const CycleRecord& r : result.cycles) {
    nlohmann::json j = cycle_json(r);
    if (auto it = s.listed.find(r.cycle); it != s.listed.end()) j.update(it->second);
    report["cycles"].push_back(j);
    total += r.time_s;
  }
  report["time_s"] = total;
  const fs::path file = run.out / "report.json";
  if (root) write_file_atomically(file, [&](std::ostream& os) { os << report.dump(2) << "\n"; });
  emit(run, fmt::format("hymesh adapt: {} cycles ({}), {:.1f} s; report in {}", result.cycles.size(),
                        result.stop_reason, total, file.string()));
  std::string unconverged;
  for (const CycleRecord& r : result.cycles)
    if (!r.converged) unconverged += fmt::format("{}{}", unconverged.empty() ? "" : ", ", r.cycle);
  if (!unconverged.empty())
    throw NotConvergedError(fmt::format("the solve of cycle(s) {} did not converge (report.json has each "
                                        "cycle's residual drop)", unconverged));
  return result;
}

}  // namespace hymesh
