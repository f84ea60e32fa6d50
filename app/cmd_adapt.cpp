// hymesh adapt: the closed loop of mesh, solve, metric, remesh (adapt/adapt_loop.hpp).
//
//   hymesh adapt cases/naca0012 -o out/adapt
//
// The case folder's case.toml gives the geometry and mesh settings, its [flow] table the flow
// (or --flow FILE), its [adapt] table the schedule. Each cycle K writes DIR/cycle-K/:
//   mesh.h5 (+ .xdmf)      the cycle's hybrid mesh (as `hymesh mesh` writes it)
//   solution.h5 (+ .xdmf), solution.vtu   the solution as `hymesh solve` writes it (fields rho,
//                          u, v, p, mach, conserved), a restart for `hymesh solve --restart`
//   metric.h5 (+ .xdmf)    the metric field the solution asks for: tensor components metric_m11,
//                          metric_m12, metric_m22 and spacings metric_h1 <= metric_h2 with the
//                          direction of h1, metric_angle_deg
//   wall_cp.csv, residual.csv   Cp at the slip-wall faces; residual and forces per iteration
//   mesh.png, mesh_<zoom>.png, mach_<zoom>.png, metric_<zoom>.png   pictures by region, of the
//                          Mach number and of the spacing h1 the solution asks for (log scale)
//   report.json            the cycle's record
// and DIR/report.json lists every cycle (cells, cl, cd, cm, time_s and each stage's time).
// A cycle whose solve diverges stops the loop with an error and leaves DIR/cycle-K-failed/
// (mesh.h5 and residual.csv up to the divergence) for a look.
//
// --uniform 1,2,3 replaces the adaptation by the reference sequence of uniformly refined meshes
// of the same kind (adapt/uniform_refinement.hpp): cycle K is the case with every spacing divided
// by the K-th level, started from the previous level's transferred solution; everything else
// (solves, outputs, report) is the same, so both sequences compare one to one.
// Adapted cycles split the bodies' segments where the previous solution's metric asks
// (adapt/surface_spacing.hpp; --surface-spacing geometry or [adapt] surface_spacing = "geometry"
// keeps the case's polygon); the viscous layers follow the finer surface. On a curved wall
// ([adapt] wall_curve = "spline") --wall-turn-deg D or [adapt] wall_turn_deg also splits them
// until the curve turns by at most D degrees per piece at complexity wall_turn_complexity, less
// at higher ones (AdaptOptions::wall_turn_deg): the Hessian does not see the polygon's corners.
// --first-height metric or [adapt] first_height = "metric" starts the bodies' viscous stacks at
// the metric's wall-normal spacing where it is coarser than the case's first height;
// --farfield-merge or [adapt] farfield_merge = true also merges the outer loop's far-field
// segments where the metric asks for coarser ones (both in surface_spacing.hpp; adapted cycles
// only: the uniform sequence keeps the case's layers and outer polygon).
// --surface-level M (adapted loops) meshes every cycle with the geometry's segments and the
// viscous layers of uniform level M (the uniform stopgap that showed the wall held the adapted
// sequence back, docs/adaptation.md); the metric's splitting applies on top of it.
//
// Convergence of adapted cycles: the solver stops after a residual drop relative to its first
// iteration, and a transferred state starts far below a free-stream start. Each adapted cycle
// therefore asks for the drop that reaches the same absolute residual as a cold start on the
// same mesh would (the case's tolerance below the free-stream residual), so that every cycle is
// converged to the same level; report.json records how many orders the transfer saved.
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <array>
#include <fstream>
#include <map>
#include <span>
#include <sstream>
#include <utility>
#include <vector>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>
#include <numbers>
#include <omp.h>
#include <unistd.h>

#include "commands.hpp"
#include "hymesh/adapt_config.hpp"
#include "hymesh/adjoint.hpp"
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
#include "hymesh/uniform_refinement.hpp"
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
  std::optional<int> iterations;
  std::optional<double> aspect_ratio_limit;
  std::string output_form;
  std::vector<int> uniform_levels;
  int surface_level = 1;
  std::string surface_spacing;  // "metric" or "geometry"; empty: the [adapt] table's
  std::string first_height;     // "metric" or "case"; empty: the [adapt] table's
  bool farfield_merge = false;  // on top of the [adapt] table's
  std::optional<double> wall_turn_deg;
  std::string goal;  // "density" or "drag"; empty: the [adapt] table's
  bool pictures = true;
};

// A cycle's mesh alone (mesh.h5 of DIR/cycle-K/ and of a failed cycle's folder).
void write_cycle_mesh(const fs::path& path, const Mesh& mesh, int cycle,
                      std::vector<std::pair<std::string, std::string>> extra = {}) {
  MeshData data;
  data.mesh = mesh;
  data.metadata = {{"program", "hymesh adapt"}, {"cycle", std::to_string(cycle)}};
  data.metadata.insert(data.metadata.end(), extra.begin(), extra.end());
  write_mesh_file(path, data);
}

void write_residual_csv(const fs::path& path, std::span<const IterationRecord> history) {
  write_file_atomically(path, [&](std::ostream& os) {
    os << "iteration,residual,cl,cd,cm,cfl,linear_iterations,time_s\n";
    for (const IterationRecord& h : history)
      os << fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.6g},{},{:.6g}\n", h.iteration,
                        h.residual, h.cl, h.cd, h.cm, h.cfl, h.linear_iterations, h.time_s);
  });
}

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
          {"adjoint", {{"time_s", r.adjoint_s}, {"drop_orders", r.adjoint_drop_orders},
                       {"converged", r.adjoint_converged}, {"gmres_iterations", r.adjoint_iterations}}},
          {"metric_complexity", r.complexity},
          {"time_s", r.time_s},
          {"stage_time_s",
           {{"mesh", r.mesh_s},
            {"transfer", r.transfer_s},
            {"solve", r.solve_s},
            {"adjoint", r.adjoint_s},
            {"metric", r.metric_s},
            {"write", r.write_s}}},
          {"next_metric",
           {{"complexity", r.metric_stats.complexity},
            {"clipped_min_size", r.metric_stats.clipped_min_size},
            {"clipped_max_size", r.metric_stats.clipped_max_size},
            {"clipped_aspect", r.metric_stats.clipped_aspect},
            {"clipped_floor", r.metric_stats.clipped_floor}}}};
}

void run_adapt(const AdaptArgs& a) {
  const fs::path case_file =
      fs::is_directory(a.case_path) ? fs::path(a.case_path) / "case.toml" : fs::path(a.case_path);
  Case c = read_case(case_file);
  if (a.aspect_ratio_limit) {
    if (!(*a.aspect_ratio_limit >= 1.0))
      throw InputError("--aspect-ratio-limit", "must be at least 1");
    c.mesh.tree.aspect_ratio_limit = *a.aspect_ratio_limit;
  }
  if (!a.output_form.empty()) {
    const auto form = output_form_from_name(a.output_form);
    if (!form)
      throw InputError("--output-form", fmt::format("'{}': use polygon, mixed or triangles",
                                                    a.output_form));
    c.mesh.output = *form;
  }
  const fs::path flow_file = a.flow.empty() ? case_file : fs::path(a.flow);
  FlowConfig flow = read_flow_config(flow_file);
  if (a.iterations) flow.solver.max_iterations = *a.iterations;
  AdaptOptions options = read_adapt_config(flow_file == case_file ? case_file : flow_file);
  if (a.cycles) options.max_cycles = *a.cycles;
  if (!a.complexities.empty()) options.complexities = a.complexities;
  if (a.threads > 0) omp_set_num_threads(a.threads);
  if (!a.surface_spacing.empty()) {
    if (a.surface_spacing != "metric" && a.surface_spacing != "geometry")
      throw InputError("--surface-spacing",
                       fmt::format("'{}': use metric or geometry", a.surface_spacing));
    options.surface_from_metric = a.surface_spacing == "metric";
  }
  if (!a.first_height.empty()) {
    if (a.first_height != "metric" && a.first_height != "case")
      throw InputError("--first-height", fmt::format("'{}': use metric or case", a.first_height));
    options.surface.metric_first_height = a.first_height == "metric";
  }
  options.farfield_merge = options.farfield_merge || a.farfield_merge;
  // Both act where the adapted cycles rebuild the wall; uniform levels use neither.
  if (a.uniform_levels.empty() && options.farfield_merge && !options.surface_from_metric)
    throw InputError(a.farfield_merge ? "--farfield-merge" : "[adapt] farfield_merge",
                     "needs the metric surface spacing (surface_spacing = \"metric\"): the outer "
                     "loop is rebuilt where the wall is split");
  if (a.uniform_levels.empty() && options.surface.metric_first_height && !options.surface_from_metric)
    throw InputError(a.first_height.empty() ? "[adapt] first_height" : "--first-height",
                     "'metric' needs the metric surface spacing (surface_spacing = \"metric\"): the "
                     "first heights are set where the wall is split");
  if (!a.goal.empty()) {
    if (a.goal != "density" && a.goal != "drag")
      throw InputError("--goal", fmt::format("'{}': use density or drag", a.goal));
    options.goal = a.goal == "drag" ? MetricGoal::drag : MetricGoal::density;
  }
  if (a.wall_turn_deg) {
    if (!(*a.wall_turn_deg >= 0.0) || !std::isfinite(*a.wall_turn_deg))
      throw InputError("--wall-turn-deg", fmt::format("{} must be 0 or more", *a.wall_turn_deg));
    if (*a.wall_turn_deg > 0.0 && !(options.surface.curve_corner_deg > 0.0))
      throw InputError("--wall-turn-deg", "needs [adapt] wall_curve = \"spline\"");
    options.wall_turn_deg = *a.wall_turn_deg;
  }
  // The split-tree cannot build cells more anisotropic than its aspect-ratio limit: where the
  // metric asks for more it splits the long side too, so the cells come out at the fine spacing
  // in both directions and the complexity target would undercount them many times over (an
  // oblique shock with a 50:1 metric gave six times the target). The metric's anisotropy is
  // therefore capped at what the tree can make, refining the coarse direction (bound_metric).
  const double tree_aspect = std::exp2(max_level_difference(c.mesh.tree));
  const double asked_aspect = options.metric.max_aspect;
  options.metric.max_aspect = std::min(options.metric.max_aspect, tree_aspect);
  options.metric.max_aspect_unadapted = asked_aspect;  // the layers, read along the wall
  for (const FlowBoundary& b : flow.boundaries)
    if (b.bc.kind == BcKind::farfield) options.farfield_markers.push_back(b.marker);
    else if (b.bc.kind == BcKind::slip_wall) options.wall_markers.push_back(b.marker);

  if (options.goal == MetricGoal::drag && options.wall_markers.empty())
    throw InputError(flow_file.string(), "[adapt] goal = \"drag\" needs a slip_wall boundary, whose "
                                         "pressure the drag integrates; this flow has none");
  const bool uniform = !a.uniform_levels.empty();
  if (a.surface_level < 1 || (a.surface_level & (a.surface_level - 1)) != 0)
    throw InputError("--surface-level", fmt::format("level {} must be a power of two", a.surface_level));
  if (uniform && a.surface_level != 1)
    throw InputError("--surface-level", "is for adapted loops, not with --uniform");
  if (uniform) {
    for (int m : a.uniform_levels)
      if (m < 1 || (m & (m - 1)) != 0)
        throw InputError("--uniform", fmt::format("level {} must be a power of two (the split-tree "
                                                  "only halves)", m));
    // One cycle per level and no early stop; the schedule only sizes the metric field that each
    // cycle still writes (what the solution would ask for).
    options.max_cycles = static_cast<int>(a.uniform_levels.size());
    options.complexities.resize(a.uniform_levels.size() > 1 ? a.uniform_levels.size() - 1 : 1,
                                options.complexities.back());
    options.force_tolerance = 0.0;
  }

  const fs::path out(a.out);
  fs::create_directories(out);
  const bool tty = isatty(fileno(stdout)) != 0;

  std::map<int, nlohmann::json> cycle_extra;  // per-cycle figures only the callbacks know
  std::map<int, nlohmann::json> surface_extra;  // the metric surface spacing of each cycle
  AdaptCallbacks cb;
  // Uniform mode: the base (level 1) mesh whose cells' spacing every level divides.
  Mesh uniform_base;
  if (uniform) uniform_base = std::move(run_pipeline(c, Stage::full).mesh);
  // Uniform levels make no use of the metric: no adjoint solves for them.
  if (uniform) options.goal = MetricGoal::density;
  cb.make_mesh = [&](int cycle, const MeshRequest& request) {
    PipelineOptions po;
    Case cycle_case = c;
    if (uniform) {
      const int m = a.uniform_levels[static_cast<std::size_t>(cycle)];
      cycle_case = uniformly_refined_case(c, m, out / "geometry", options.surface.curve_corner_deg);
      po.extra_sources = scaled_mesh_sources(uniform_base, 1.0 / m);
    } else {
      // The viscous layers and the wall spacing follow the geometry, not the metric: a surface
      // level divides them (segments split, layer heights and growth) on every cycle.
      if (a.surface_level > 1)
        cycle_case = uniformly_refined_case(c, a.surface_level, out / "geometry", options.surface.curve_corner_deg);
      po.extra_sources.assign(request.sources.begin(), request.sources.end());
      // The wall where the metric asks: the bodies' and the outer loop's segments split by their
      // length in the previous solution's metric (surface_spacing.hpp), on top of any surface
      // level.
      if (options.surface_from_metric && request.previous_mesh) {
        SurfaceSpacingStats st;
        SurfaceSpacingOptions so = options.surface;
        so.max_turn_deg = wall_turn_limit(options, request.complexity);
        if (options.farfield_merge) so.merge_markers = options.farfield_markers;
        cycle_case = surface_refined_case(cycle_case, *request.previous_mesh, request.metric, so,
                                          out / "geometry" / fmt::format("cycle-{}", cycle), &st);
        surface_extra[cycle] = {{"segments", st.segments},
                                {"pieces", st.pieces},
                                {"split_segments", st.split_segments},
                                {"graded_segments", st.graded_segments},
                                {"unmeasured_segments", st.unmeasured_segments},
                                {"turn_segments", st.turn_segments},
                                {"max_turn_deg", so.max_turn_deg},
                                {"max_pieces_per_segment", st.max_pieces_per_segment},
                                {"gradation", options.surface.gradation},
                                {"metric_normal_spacing_min", st.min_normal_spacing},
                                {"metric_normal_spacing_median", st.median_normal_spacing},
                                {"first_height", st.first_height},
                                {"first_height_factor_min", st.min_first_height_factor},
                                {"first_height_factor_median", st.median_first_height_factor},
                                {"first_height_factor_max", st.max_first_height_factor},
                                {"outer_segments", st.outer_segments},
                                {"outer_pieces", st.outer_pieces},
                                {"outer_merged", st.outer_merged}};
      }
    }
    PipelineResult pr = run_pipeline(cycle_case, Stage::full, po);
    const ValidityReport v = check_mesh(pr.mesh);
    if (!v.ok())
      throw std::runtime_error(fmt::format("the mesher made an invalid mesh ({} problems, first: {})",
                                           v.problems.size(),
                                           v.problems.empty() ? "" : v.problems.front()));
    return std::move(pr.mesh);
  };
  SolveResult last_solve;
  std::vector<Conserved> last_adjoint;  // the drag goal's, for the cycle's files
  FvGeometry last_geometry;
  std::vector<std::string> last_markers;
  double transfer_orders = 0.0;  // how far below a free-stream start the transferred state began
  // A cycle whose solve diverges leaves what is needed to look at it: its mesh (which exists
  // nowhere else: an adapted cycle's geometry may hold in-memory layer factors) and the
  // iterations up to the divergence, in DIR/cycle-K-failed/, never in DIR/cycle-K/.
  const auto write_failed_cycle = [&](int cycle, const Mesh& mesh) {
    const fs::path dir = out / fmt::format("cycle-{}-failed", cycle);
    fs::create_directories(dir);
    write_cycle_mesh(dir / "mesh.h5", mesh, cycle, {{"failed", last_solve.message}});
    write_residual_csv(dir / "residual.csv", last_solve.history);
    return dir;
  };
  cb.solve = [&](int cycle, const Mesh& mesh, std::vector<Conserved>& state) {
    FvGeometry g = build_fv_geometry(mesh);
    const EulerProblem problem = make_problem(flow, g);
    SolverOptions so = flow.solver;
    transfer_orders = 0.0;
    if (state.empty()) {
      state.assign(g.num_cells(), to_conserved(problem.reference));
    } else {
      const std::vector<Conserved> cold(g.num_cells(), to_conserved(problem.reference));
      const double r_cold = residual_norm(g, compute_residual(problem, cold));
      const double r_start = residual_norm(g, compute_residual(problem, state));
      if (r_cold > 0.0 && r_start > 0.0) {
        transfer_orders = std::log10(r_cold / r_start);
        // At least one order of drop, so that a lucky start is still iterated.
        so.residual_drop_orders = std::max(1.0, so.residual_drop_orders - transfer_orders);
      }
    }
    last_solve = solve_steady(problem, so, state);
    last_geometry = std::move(g);
    if (last_solve.diverged) {
      const fs::path dir = write_failed_cycle(cycle, mesh);
      throw std::runtime_error(fmt::format("cycle {}: the solution diverged: {} (its mesh and "
                                           "iterations: {})", cycle, last_solve.message, dir.string()));
    }
    SolveOutcome o;
    o.cl = last_solve.forces.cl;
    o.cd = last_solve.forces.cd;
    o.cm = last_solve.forces.cm;
    o.iterations = last_solve.iterations;
    o.converged = last_solve.converged;
    o.residual_drop_orders = last_solve.drop_orders + transfer_orders;
    last_adjoint.clear();
    if (options.goal == MetricGoal::drag) {
      EulerProblem on_kept = problem;  // g has moved to last_geometry
      on_kept.geometry = &last_geometry;
      const auto dcd = force_coefficient_gradient(on_kept, state, drag_direction(on_kept.reference),
                                                  flow.reference);
      AdjointResult adj = solve_adjoint(on_kept, state, dcd);
      o.adjoint_s = adj.time_s;
      o.adjoint_drop_orders = adj.drop_orders;
      o.adjoint_converged = adj.converged;
      o.adjoint_iterations = adj.linear_iterations;
      for (const Conserved& psi : adj.psi)
        for (double v : psi)
          if (!std::isfinite(v))
            throw std::runtime_error(fmt::format("cycle {}: the drag adjoint's solve diverged ({} "
                                                 "GMRES iterations)", cycle, adj.linear_iterations));
      if (!adj.converged)
        fmt::print("cycle {}: the drag adjoint reached {:.1f} orders ({} GMRES iterations); its "
                   "metric uses it as it is\n", cycle, adj.drop_orders, adj.linear_iterations);
      last_adjoint = adj.psi;
      o.adjoint = std::move(adj.psi);
    }
    return o;
  };
  cb.write_cycle = [&](const CycleRecord& r, const Mesh& mesh, std::span<const Conserved> state,
                       std::span<const Metric> metric) {
    const fs::path dir = out / fmt::format("cycle-{}", r.cycle);
    fs::create_directories(dir);
    write_cycle_mesh(dir / "mesh.h5", mesh, r.cycle);
    MeshData data = solution_mesh_data(mesh, state);
    data.metadata = {{"solver", "hymesh adapt"},
                     {"cycle", std::to_string(r.cycle)},
                     {"mach", fmt::format("{}", flow.mach)},
                     {"alpha_deg", fmt::format("{}", flow.alpha_deg)},
                     {"iterations", fmt::format("{}", r.iterations)},
                     {"cl", fmt::format("{:.10g}", r.cl)},
                     {"cd", fmt::format("{:.10g}", r.cd)}};
    write_mesh_file(dir / "solution.h5", data);
    write_mesh_file(dir / "solution.vtu", data);
    if (!metric.empty()) {
      MeshData md;
      md.mesh = mesh;
      CellField m11{"metric_m11", 1, {}}, m12{"metric_m12", 1, {}}, m22{"metric_m22", 1, {}};
      CellField h1{"metric_h1", 1, {}}, h2{"metric_h2", 1, {}}, angle{"metric_angle_deg", 1, {}};
      for (const Metric& m : metric) {
        m11.values.push_back(m.a);
        m12.values.push_back(m.b);
        m22.values.push_back(m.c);
        const MetricEigen e = eigen(m);
        h1.values.push_back(1.0 / std::sqrt(e.l1));
        h2.values.push_back(1.0 / std::sqrt(e.l2));
        angle.values.push_back(std::atan2(e.e1.y, e.e1.x) * 180.0 / std::numbers::pi);
      }
      for (CellField* f : {&m11, &m12, &m22, &h1, &h2, &angle}) md.fields.push_back(std::move(*f));
      if (last_adjoint.size() == metric.size()) {
        // The drag adjoint that weighted this metric, one field per conservation equation.
        const char* names[4] = {"adjoint_rho", "adjoint_rhou", "adjoint_rhov", "adjoint_rhoE"};
        for (int k = 0; k < 4; ++k) {
          CellField f{names[k], 1, {}};
          for (const Conserved& psi : last_adjoint) f.values.push_back(psi[k]);
          md.fields.push_back(std::move(f));
        }
      }
      md.metadata = {{"program", "hymesh adapt"},
                     {"cycle", std::to_string(r.cycle)},
                     {"complexity", fmt::format("{}", r.metric_stats.complexity)}};
      write_mesh_file(dir / "metric.h5", md);
    }
    write_file_atomically(dir / "wall_cp.csv", [&](std::ostream& os) {
      os << "marker,face,x,y,cp\n";
      for (const WallPoint& w : last_solve.wall_cp)
        os << fmt::format("{},{},{:.10g},{:.10g},{:.10g}\n", last_geometry.markers[w.marker],
                          w.face, w.x.x, w.x.y, w.cp);
    });
    write_residual_csv(dir / "residual.csv", last_solve.history);
    nlohmann::json j = cycle_json(r);
    j["transfer_residual_orders"] = transfer_orders;
    j["solver_message"] = last_solve.message;
    j["linear_iterations"] = last_solve.linear_iterations();
    j["rejected_steps"] = last_solve.rejected_steps();
    {
      std::array<Index, kNumRegions> by_region{};
      for (Region reg : mesh.cell_region) ++by_region[static_cast<std::size_t>(reg)];
      nlohmann::json regions;
      for (int k = 0; k < kNumRegions; ++k)
        regions[std::string(region_name(static_cast<Region>(k)))] = by_region[k];
      j["cells_by_region"] = regions;
    }
    j["quality"] = quality_json(mesh);
    cycle_extra[r.cycle] = {{"transfer_residual_orders", transfer_orders},
                            {"linear_iterations", last_solve.linear_iterations()},
                            {"cells_by_region", j["cells_by_region"]}};
    if (auto it = surface_extra.find(r.cycle); it != surface_extra.end()) {
      j["surface_spacing"] = it->second;
      cycle_extra[r.cycle]["surface_spacing"] = it->second;
    }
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
      if (!metric.empty()) {
        PlotOptions ph = pm;
        ph.scalar_name = "log10 h1";
        ph.scalar.clear();
        for (const Metric& m : metric) ph.scalar.push_back(-0.5 * std::log10(eigen(m).l1));
        write_mesh_png(dir / fmt::format("metric_{}.png", z.name), mesh, ph);
      }
      if (last_adjoint.size() == static_cast<std::size_t>(mesh.num_cells())) {
        PlotOptions pa = pm;
        pa.scalar_name = "drag adjoint (continuity)";
        pa.scalar.clear();
        for (const Conserved& psi : last_adjoint) pa.scalar.push_back(psi[0]);
        write_mesh_png(dir / fmt::format("adjoint_{}.png", z.name), mesh, pa);
      }
    }
  };
  nlohmann::json report;
  report["case"] = case_file.string();
  report["aspect_ratio_limit"] = c.mesh.tree.aspect_ratio_limit;
  report["output_form"] = std::string(output_form_name(c.mesh.output));
  report["metric_max_aspect"] = options.metric.max_aspect;
  report["metric_max_aspect_asked"] = asked_aspect;
  report["mode"] = uniform ? "uniform" : "adapt";
  report["surface_spacing"] = !uniform && options.surface_from_metric ? "metric" : "geometry";
  // The settings that shape the adapted cycles, so that a report says what made its meshes.
  report["adapt"] = {{"goal", options.goal == MetricGoal::drag ? "drag" : "density"},
                     {"p", options.metric.p},
                     {"h_min", options.metric.h_min},
                     {"h_max", options.metric.h_max},
                     {"max_aspect", options.metric.max_aspect},
                     {"gradation", options.metric.gradation},
                     {"farfield_floor", options.farfield_floor},
                     {"wall_distance_floor", options.wall_distance_floor},
                     {"surface_gradation", options.surface.gradation},
                     {"wall_corner_deg", options.surface.curve_corner_deg},
                     {"wall_turn_deg", options.wall_turn_deg},
                     {"wall_turn_complexity", options.wall_turn_complexity},
                     {"split_layers", options.surface.split_layers},
                     {"split_layers_gradation", options.surface.layer_factor_gradation},
                     {"first_height", options.surface.metric_first_height ? "metric" : "case"},
                     {"first_height_gradation", options.surface.first_height_gradation},
                     {"farfield_merge", options.farfield_merge}};
  if (uniform) report["uniform_levels"] = a.uniform_levels;
  else report["complexities"] = options.complexities;
  report["flow"] = flow_file.string();
  report["mach"] = flow.mach;
  report["alpha_deg"] = flow.alpha_deg;
  report["threads"] = omp_get_max_threads();
  cb.progress = [&](const CycleRecord& r) {
    std::string wall;
    if (auto it = surface_extra.find(r.cycle); it != surface_extra.end()) {
      const auto count = [&](const char* key) { return it->second[key].get<Index>(); };
      wall = count("segments") > 0
                 ? fmt::format(" (wall {} segments from {}, outer {} from {})", count("pieces"),
                               count("segments"), count("outer_pieces"), count("outer_segments"))
                 : fmt::format(" (outer {} segments from {})", count("outer_pieces"), count("outer_segments"));
    }
    fmt::print("cycle {}: {} cells{}, CL {:.6f} CD {:.6f} CM {:.6f}, {} iterations ({}, {:.1f} "
               "orders{}), {:.1f} s (mesh {:.1f}, transfer {:.1f}, solve {:.1f}{}, metric {:.1f}, "
               "write {:.1f})\n",
               r.cycle, r.cells, wall, r.cl, r.cd, r.cm, r.iterations,
               r.converged ? "converged" : "not converged", r.residual_drop_orders,
               r.cycle > 0 ? fmt::format(", {:.1f} from the transfer", transfer_orders) : "",
               r.time_s, r.mesh_s, r.transfer_s, r.solve_s,
               options.goal == MetricGoal::drag
                   ? fmt::format(", adjoint {:.1f} ({:.1f} orders)", r.adjoint_s, r.adjoint_drop_orders)
                   : "",
               r.metric_s, r.write_s);
    std::fflush(stdout);
  };
  (void)tty;
  const AdaptResult result = run_adaptation(options, cb);
  report["stop_reason"] = result.stop_reason;
  report["cycles"] = nlohmann::json::array();
  double total = 0.0;
  for (const CycleRecord& r : result.cycles) {
    nlohmann::json j = cycle_json(r);
    if (auto it = cycle_extra.find(r.cycle); it != cycle_extra.end()) j.update(it->second);
    report["cycles"].push_back(j);
    total += r.time_s;
  }
  report["time_s"] = total;
  write_file_atomically(out / "report.json", [&](std::ostream& os) { os << report.dump(2) << "\n"; });
  fmt::print("hymesh adapt: {} cycles ({}), {:.1f} s; report in {}\n", result.cycles.size(),
             result.stop_reason, total, (out / "report.json").string());
  std::string unconverged;
  for (const CycleRecord& r : result.cycles)
    if (!r.converged) unconverged += fmt::format("{}{}", unconverged.empty() ? "" : ", ", r.cycle);
  if (!unconverged.empty())
    throw NotConvergedError(fmt::format("the solve of cycle(s) {} did not converge (report.json has each "
                                        "cycle's residual drop)", unconverged));
}

}  // namespace

void register_adapt(CLI::App& app) {
  auto a = std::make_shared<AdaptArgs>();
  CLI::App* cmd = app.add_subcommand(
      "adapt", "closed adaptation loop: mesh, solve, metric from the density Hessian (or the drag "
      "adjoint's goal), remesh");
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
  cmd->add_option("--iterations", a->iterations, "override the solver's iteration limit");
  cmd->add_option("--aspect-ratio-limit", a->aspect_ratio_limit,
                  "override the case's split-tree aspect-ratio limit (1: quad-tree)");
  cmd->add_option("--output-form", a->output_form,
                  "override the case's mesh output form: polygon, mixed or triangles");
  cmd->add_option("--uniform", a->uniform_levels,
                  "instead of adapting: uniformly refined meshes of the same kind, every spacing "
                  "divided by each level (e.g. 1,2,3,4)")
      ->delimiter(',');
  cmd->add_option("--surface-level", a->surface_level,
                  "adapted loops: the geometry's segments and the viscous layers refined as at this "
                  "uniform level (a power of two) on every cycle");
  cmd->add_option("--surface-spacing", a->surface_spacing,
                  "adapted cycles: 'metric' splits the bodies' segments where the solution's "
                  "metric asks (the default), 'geometry' keeps the case's polygon (overrides "
                  "[adapt] surface_spacing)");
  cmd->add_option("--first-height", a->first_height,
                  "adapted cycles: 'metric' starts the viscous layers at the metric's wall-normal "
                  "spacing where it is coarser than the case's first height, 'case' keeps the "
                  "case's (overrides [adapt] first_height)");
  cmd->add_flag("--farfield-merge", a->farfield_merge,
                  "adapted cycles: far-field segments of the outer loop also merge where the "
                  "metric asks for coarser ones (as [adapt] farfield_merge = true)");
  cmd->add_option("--wall-turn-deg", a->wall_turn_deg,
                  "adapted cycles on a curved wall: its pieces turn by at most this many degrees "
                  "at complexity [adapt] wall_turn_complexity C, times sqrt(C / N) at complexity N "
                  "(overrides [adapt] wall_turn_deg; 0: off)");
  cmd->add_option("--goal", a->goal,
                  "adapted cycles: the metric from the density Hessian ('density') or from the "
                  "flux Hessians weighted by the drag adjoint ('drag'; overrides [adapt] goal)");
  cmd->add_flag("!--no-pictures", a->pictures, "skip the PNG pictures");
  cmd->callback([a] { run_adapt(*a); });
}

}  // namespace hymesh::app
