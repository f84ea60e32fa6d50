// hymesh adapt: the closed loop of mesh, solve, metric, remesh (adapt/adapt_loop.hpp).
//
//   hymesh adapt cases/naca0012 -o out/adapt
//
// The case folder's case.toml gives the geometry and mesh settings, its [flow] table the flow
// (or --flow FILE), its [adapt] table the schedule. Each cycle K writes DIR/cycle-K/:
//   mesh.h5 (+ .xdmf)      the cycle's hybrid mesh with the solution and the metric that the
//                          solution asks for (fields rho, u, v, p, mach, conserved, metric_h1,
//                          metric_h2, metric_angle_deg)
//   mesh.png, mesh_<zoom>.png, mach_<zoom>.png   pictures by region and of the Mach number
//   report.json            the cycle's record
// and DIR/report.json lists every cycle (cells, cl, cd, cm, time_s and each stage's time).
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <numbers>
#include <omp.h>
#include <unistd.h>

#include "commands.hpp"
#include "hymesh/adapt_config.hpp"
#include "hymesh/adapt_loop.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/io.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/plot.hpp"
#include "hymesh/quality_report.hpp"
#include "hymesh/solution_output.hpp"
#include "hymesh/steady_solver.hpp"
#include "hymesh/validity.hpp"

namespace hymesh::app {
namespace {

namespace fs = std::filesystem;

struct AdaptArgs {
  std::string case_path;
  std::string flow;
  std::string out;
  std::optional<int> cycles;
  std::vector<double> complexities;
  int threads = 0;
  bool pictures = true;
};

nlohmann::json cycle_json(const CycleRecord& r) {
  return {{"cycle", r.cycle},
          {"cells", r.cells},
          {"complexity", r.complexity},
          {"cl", r.cl},
          {"cd", r.cd},
          {"cm", r.cm},
          {"iterations", r.iterations},
          {"converged", r.converged},
          {"residual_drop_orders", r.residual_drop_orders},
          {"time_s", r.time_s},
          {"stage_time_s",
           {{"mesh", r.mesh_s},
            {"transfer", r.transfer_s},
            {"solve", r.solve_s},
            {"metric", r.metric_s},
            {"write", r.write_s}}},
          {"next_metric",
           {{"complexity", r.metric_stats.complexity},
            {"clipped_min_size", r.metric_stats.clipped_min_size},
            {"clipped_max_size", r.metric_stats.clipped_max_size},
            {"clipped_aspect", r.metric_stats.clipped_aspect}}}};
}

void run_adapt(const AdaptArgs& a) {
  const fs::path case_file =
      fs::is_directory(a.case_path) ? fs::path(a.case_path) / "case.toml" : fs::path(a.case_path);
  const Case c = read_case(a.case_path);
  const fs::path flow_file = a.flow.empty() ? case_file : fs::path(a.flow);
  const FlowConfig flow = read_flow_config(flow_file);
  AdaptOptions options = read_adapt_config(flow_file == case_file ? case_file : flow_file);
  if (a.cycles) options.max_cycles = *a.cycles;
  if (!a.complexities.empty()) options.complexities = a.complexities;
  if (a.threads > 0) omp_set_num_threads(a.threads);

  const fs::path out(a.out);
  fs::create_directories(out);
  const bool tty = isatty(fileno(stdout)) != 0;

  AdaptCallbacks cb;
  cb.make_mesh = [&](int, std::span<const MetricSource> sources) {
    PipelineOptions po;
    po.extra_sources.assign(sources.begin(), sources.end());
    PipelineResult pr = run_pipeline(c, Stage::full, po);
    const ValidityReport v = check_mesh(pr.mesh);
    if (!v.ok())
      throw std::runtime_error(fmt::format("the mesher made an invalid mesh ({} problems, first: {})",
                                           v.problems.size(),
                                           v.problems.empty() ? "" : v.problems.front()));
    return std::move(pr.mesh);
  };
  SolveResult last_solve;
  cb.solve = [&](int, const Mesh& mesh, std::vector<Conserved>& state) {
    const FvGeometry g = build_fv_geometry(mesh);
    const EulerProblem problem = make_problem(flow, g);
    if (state.empty()) state.assign(g.num_cells(), to_conserved(problem.reference));
    last_solve = solve_steady(problem, flow.solver, state);
    if (last_solve.diverged)
      throw std::runtime_error(fmt::format("the solution diverged: {}", last_solve.message));
    SolveOutcome o;
    o.cl = last_solve.forces.cl;
    o.cd = last_solve.forces.cd;
    o.cm = last_solve.forces.cm;
    o.iterations = last_solve.iterations;
    o.converged = last_solve.converged;
    o.residual_drop_orders = last_solve.drop_orders;
    return o;
  };
  cb.write_cycle = [&](const CycleRecord& r, const Mesh& mesh, std::span<const Conserved> state,
                       std::span<const Metric> metric) {
    const fs::path dir = out / fmt::format("cycle-{}", r.cycle);
    fs::create_directories(dir);
    MeshData data = solution_mesh_data(mesh, state);
    if (!metric.empty()) {
      CellField h1{"metric_h1", 1, {}}, h2{"metric_h2", 1, {}}, angle{"metric_angle_deg", 1, {}};
      for (const Metric& m : metric) {
        const MetricEigen e = eigen(m);
        h1.values.push_back(1.0 / std::sqrt(e.l1));
        h2.values.push_back(1.0 / std::sqrt(e.l2));
        angle.values.push_back(std::atan2(e.e1.y, e.e1.x) * 180.0 / std::numbers::pi);
      }
      data.fields.push_back(std::move(h1));
      data.fields.push_back(std::move(h2));
      data.fields.push_back(std::move(angle));
    }
    data.metadata = {{"program", "hymesh adapt"}, {"cycle", std::to_string(r.cycle)}};
    write_mesh_file(dir / "mesh.h5", data);
    nlohmann::json j = cycle_json(r);
    j["quality"] = quality_json(mesh);
    write_file_atomically(dir / "report.json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
    if (!a.pictures) return;
    PlotOptions po;
    po.title = fmt::format("{} cycle {}: {} cells", c.name, r.cycle, mesh.num_cells());
    write_mesh_png(dir / "mesh.png", mesh, po);
    PlotOptions pm = po;
    pm.colour = PlotOptions::Colour::scalar;
    pm.scalar_name = "Mach";
    pm.edges = false;
    for (const CellField& f : data.fields)
      if (f.name == "mach") pm.scalar = f.values;
    for (const ZoomWindow& z : c.zoom) {
      const PlotWindow w{z.box.lo.x, z.box.hi.x, z.box.lo.y, z.box.hi.y};
      po.window = w;
      write_mesh_png(dir / fmt::format("mesh_{}.png", z.name), mesh, po);
      pm.window = w;
      write_mesh_png(dir / fmt::format("mach_{}.png", z.name), mesh, pm);
    }
  };
  nlohmann::json report;
  report["case"] = case_file.string();
  report["flow"] = flow_file.string();
  report["mach"] = flow.mach;
  report["alpha_deg"] = flow.alpha_deg;
  report["threads"] = omp_get_max_threads();
  cb.progress = [&](const CycleRecord& r) {
    fmt::print("cycle {}: {} cells, CL {:.6f} CD {:.6f} CM {:.6f}, {} iterations ({}), "
               "{:.1f} s (mesh {:.1f}, solve {:.1f})\n",
               r.cycle, r.cells, r.cl, r.cd, r.cm, r.iterations,
               r.converged ? "converged" : "not converged", r.time_s, r.mesh_s, r.solve_s);
    std::fflush(stdout);
  };
  (void)tty;
  const AdaptResult result = run_adaptation(options, cb);
  report["stop_reason"] = result.stop_reason;
  report["cycles"] = nlohmann::json::array();
  double total = 0.0;
  for (const CycleRecord& r : result.cycles) {
    report["cycles"].push_back(cycle_json(r));
    total += r.time_s;
  }
  report["time_s"] = total;
  write_file_atomically(out / "report.json", [&](std::ostream& os) { os << report.dump(2) << "\n"; });
  fmt::print("hymesh adapt: {} cycles ({}), {:.1f} s; report in {}\n", result.cycles.size(),
             result.stop_reason, total, (out / "report.json").string());
}

}  // namespace

void register_adapt(CLI::App& app) {
  auto a = std::make_shared<AdaptArgs>();
  CLI::App* cmd = app.add_subcommand(
      "adapt", "closed adaptation loop: mesh, solve, metric from the density Hessian, remesh");
  cmd->add_option("case", a->case_path, "case folder (its case.toml)")->required();
  cmd->add_option("-o,--output", a->out, "output folder (cycle-K/ subfolders and report.json)")
      ->required();
  cmd->add_option("--flow", a->flow, "a .toml file with the [flow] and [adapt] tables "
                                     "(default: the case.toml)");
  cmd->add_option("--cycles", a->cycles, "at most this many cycles (overrides [adapt] cycles)");
  cmd->add_option("--complexity", a->complexities,
                  "target complexities of the adapted cycles (overrides [adapt] complexities)")
      ->delimiter(',');
  cmd->add_option("--threads", a->threads, "OpenMP threads (default: OMP_NUM_THREADS)");
  cmd->add_flag("!--no-pictures", a->pictures, "skip the PNG pictures");
  cmd->callback([a] { run_adapt(*a); });
}

}  // namespace hymesh::app
