#include "hymesh/polar.hpp"

#include <chrono>
#include <fstream>
#include <fmt/format.h>

#include "hymesh/adapt_run.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/cycle_solve.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/solve_folder.hpp"
#include "hymesh/solve_run.hpp"
#include "hymesh/xy_plot.hpp"

namespace hymesh {

namespace fs = std::filesystem;

std::string polar_folder_name(double alpha_deg) {
  const std::string a = fmt::format("{:+.2f}", alpha_deg);
  return "alpha_" + (a == "-0.00" ? std::string("+0.00") : a);
}

FlowConfig flow_at_alpha(FlowConfig flow, double alpha_deg) {
  flow.alpha_deg = alpha_deg;
  for (FlowBoundary& b : flow.boundaries) b.bc.state = freestream_state(flow.mach, alpha_deg);
  return flow;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

PolarSweepOptions sweep_options(const PolarRun& run) {
  PolarSweepOptions o;
  o.jobs = run.jobs;
  o.on_point = run.on_point;
  return o;
}

// One angle's solve from `start` (or the free stream) and its folder.
PolarPoint solve_angle(const FlowConfig& base, const Mesh& mesh, const std::string& mesh_source, const PolarRun& run,
                       double alpha, std::optional<double> from, const std::vector<Conserved>& start,
                       std::vector<Conserved>& solution) {
  const auto t0 = std::chrono::steady_clock::now();
  FlowConfig flow = flow_at_alpha(base, alpha);
  const std::string folder = polar_folder_name(alpha);
  if (run.jobs == 1 && run.on_update)
    flow.solver.on_iteration = [&](int it, double res, double drop, double cfl, const Forces& f) {
      run.on_update(fmt::format("alpha {:+.2f}: {}", alpha, iteration_text(it, res, drop, cfl, f)));
    };
  std::vector<Conserved> state = start;
  const CycleSolution s = solve_cycle(flow, mesh, state, MetricGoal::density, 0);
  PolarPoint p;
  p.alpha_deg = alpha;
  p.cl = s.solve.forces.cl;
  p.cd = s.solve.forces.cd;
  p.cm = s.solve.forces.cm;
  p.iterations = s.solve.iterations;
  p.drop_orders = s.solve.drop_orders + s.transfer_orders;
  p.converged = s.solve.converged;
  p.failed = s.solve.diverged;
  p.message = s.solve.message;
  p.folder = folder;
  if (world_rank() == 0) {
    SolveFolderInfo info;
    info.program = "hymesh polar";
    info.mesh_source = mesh_source;
    if (from) info.restart = fmt::format("{} (its solution)", polar_folder_name(*from));
    info.plots = run.plots;
    info.extra = {{"transfer_residual_orders", s.transfer_orders},
                  {"residual_drop_below_freestream_orders", p.drop_orders}};
    write_solve_folder(run.out / folder, flow, mesh, s.geometry, state, s.solve, info);
  }
  if (!p.failed) solution = std::move(state);
  p.time_s = seconds_since(t0);
  return p;
}

// One angle's adaptation loop, its cycle 0 from `start`; `solution` is its cycle-0 solution.
PolarPoint adapt_angle(const AdaptCase& c, const CyclePlan& plan, const PolarRun& run, double alpha,
                       const std::vector<Conserved>& start, std::vector<Conserved>& solution) {
  const auto t0 = std::chrono::steady_clock::now();
  AdaptCase ca = c;
  ca.flow = flow_at_alpha(c.flow, alpha);
  PolarPoint p;
  p.alpha_deg = alpha;
  p.folder = polar_folder_name(alpha);
  AdaptRunOptions o;
  o.out = run.out / p.folder;
  o.plan = plan;
  o.pictures = run.plots;
  o.initial_state = start;
  const bool show = run.jobs == 1 && run.on_update;
  o.on_line = [&](const std::string& line) {
    if (show) run.on_update(fmt::format("alpha {:+.2f}: {}", alpha, line));
  };
  o.on_stage = [&](int cycle, std::string_view stage) {
    if (show) run.on_update(fmt::format("alpha {:+.2f}: cycle {}: {}", alpha, cycle, stage));
  };
  bool all_converged = true;
  o.on_cycle = [&](const CycleRecord& r, std::span<const Conserved> state) {
    if (r.cycle == 0) solution.assign(state.begin(), state.end());
    p.cl = r.cl;
    p.cd = r.cd;
    p.cm = r.cm;
    p.iterations += r.iterations;
    p.drop_orders = r.residual_drop_orders;
    all_converged = all_converged && r.converged;
  };
  try {
    const AdaptResult result = run_adapt_case(std::move(ca), o);
    p.message = fmt::format("{} cycles ({})", result.cycles.size(), result.stop_reason);
  } catch (const NotConvergedError& e) {
    p.message = e.what();
  }
  p.converged = all_converged;
  p.time_s = seconds_since(t0);
  return p;
}

}  // namespace

std::vector<PolarPoint> run_solve_polar(const FlowConfig& flow, const Mesh& mesh, const std::string& mesh_source,
                                        const PolarRun& run) {
  polar_chains(run.alphas, run.jobs);  // its checks, before any work
  const PolarAngleRun angle = [&](double alpha, std::optional<double> from, const std::vector<Conserved>& start,
                                  std::vector<Conserved>& solution) {
    return solve_angle(flow, mesh, mesh_source, run, alpha, from, start, solution);
  };
  return run_polar_sweep(run.alphas, angle, sweep_options(run));
}

std::vector<PolarPoint> run_adapt_polar(const AdaptCase& c, const CyclePlan& plan, const PolarRun& run) {
  polar_chains(run.alphas, run.jobs);
  check_cycle_plan(plan);
  const PolarAngleRun angle = [&](double alpha, std::optional<double>, const std::vector<Conserved>& start,
                                  std::vector<Conserved>& solution) {
    return adapt_angle(c, plan, run, alpha, start, solution);
  };
  return run_polar_sweep(run.alphas, angle, sweep_options(run));
}

namespace {

// The converged angles as a curve with its points; the unconverged ones as points alone, off the
// curve: their forces are where the iteration stopped, not a solution.
std::vector<XySeries> polar_series(std::span<const PolarPoint> points, double PolarPoint::*x, double PolarPoint::*y) {
  XySeries all{"", {}, {}, false}, marks{"converged", {}, {}, true}, open{"not converged", {}, {}, true};
  for (const PolarPoint& p : points) {
    if (p.failed) continue;
    if (p.converged) {
      all.x.push_back(p.*x);
      all.y.push_back(p.*y);
    }
    XySeries& s = p.converged ? marks : open;
    s.x.push_back(p.*x);
    s.y.push_back(p.*y);
  }
  std::vector<XySeries> series{std::move(all), std::move(marks)};
  if (!open.x.empty()) series.push_back(std::move(open));
  return series;
}

void write_polar_plots(const fs::path& out, std::span<const PolarPoint> points, const std::string& title) {
  using P = PolarPoint;
  write_xy_png(out / "polar_cl.png",
               {XyPanel{title + ": lift", "alpha (deg)", "CL", false, false, polar_series(points, &P::alpha_deg, &P::cl)}});
  write_xy_png(out / "polar_drag.png",
               {XyPanel{title + ": drag polar", "CD", "CL", false, false, polar_series(points, &P::cd, &P::cl)}});
  write_xy_png(out / "polar_cm.png", {XyPanel{title + ": pitching moment", "alpha (deg)", "CM (quarter chord)", false,
                                              false, polar_series(points, &P::alpha_deg, &P::cm)}});
}

std::string status_name(const PolarPoint& p) {
  return p.failed ? "failed" : (p.converged ? "converged" : "not_converged");
}

}  // namespace

void write_polar_files(const fs::path& out, std::span<const PolarPoint> points, const std::string& title,
                       const nlohmann::json& settings) {
  fs::create_directories(out);
  write_file_atomically(out / "polar.csv", [&](std::ostream& os) {
    os << "alpha_deg,cl,cd,cm,iterations,residual_drop_orders,converged,status,warm_from_alpha_deg,time_s,folder\n";
    for (const PolarPoint& p : points)
      os << fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{},{:.4f},{},{},{},{:.3f},{}\n", p.alpha_deg, p.cl, p.cd, p.cm,
                        p.iterations, p.drop_orders, p.converged ? 1 : 0, status_name(p),
                        p.warm_from ? fmt::format("{:.10g}", *p.warm_from) : std::string(), p.time_s, p.folder);
  });
  nlohmann::json j = settings;
  j["title"] = title;
  j["angles"] = nlohmann::json::array();
  int converged = 0, failed = 0;
  for (const PolarPoint& p : points) {
    nlohmann::json a = polar_point_json(p);
    a["status"] = status_name(p);
    j["angles"].push_back(a);
    converged += p.converged ? 1 : 0;
    failed += p.failed ? 1 : 0;
  }
  j["count"] = points.size();
  j["converged"] = converged;
  j["failed"] = failed;
  write_file_atomically(out / "polar.json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  write_polar_plots(out, points, title);
}

PolarFile read_polar_file(const fs::path& polar_json) {
  std::ifstream in(polar_json);
  if (!in) throw InputError(polar_json.string(), "cannot open the polar's file");
  try {
    PolarFile f;
    f.settings = nlohmann::json::parse(in);
    for (const nlohmann::json& a : f.settings.at("angles")) f.points.push_back(polar_point_from_json(a));
    f.title = f.settings.at("title").get<std::string>();
    for (const char* k : {"angles", "title", "count", "converged", "failed"}) f.settings.erase(k);
    return f;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(polar_json.string(), fmt::format("not a polar.json of hymesh polar: {}", e.what()));
  }
}

}  // namespace hymesh
