#include "hymesh/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/format.h>
#include <optional>

#include "hymesh/assemble.hpp"
#include "hymesh/background_mesh.hpp"
#include "hymesh/carve.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/memory.hpp"

namespace hymesh {

std::string_view stage_name(Stage s) {
  switch (s) {
    case Stage::background: return "background";
    case Stage::viscous: return "viscous";
    case Stage::full: return "full";
  }
  return "unknown";
}

std::optional<Stage> stage_from_name(std::string_view name) {
  if (name == "background") return Stage::background;
  if (name == "viscous") return Stage::viscous;
  if (name == "full") return Stage::full;
  return std::nullopt;
}

Box background_root_box(const Geometry& geometry, double margin) {
  const Box b = bounding_box(geometry);
  const double side = std::max(b.width(), b.height());
  const double m = margin * side;
  const Vec2 c = b.center();
  const double half = 0.5 * side + m;
  return {{c.x - half, c.y - half}, {c.x + half, c.y + half}};
}

std::vector<MetricSource> case_sources(const Case& c, const Geometry& geometry) {
  std::vector<MetricSource> sources = sources_from_geometry(geometry, c.mesh.segment_metric);
  for (const SpacingBox& s : c.spacing_boxes) sources.push_back(source_from_spacing_box(s));
  for (const MeshSpacingSource& m : c.spacing_meshes) {
    const MeshData d = read_mesh_file(m.file);
    const std::vector<MetricSource> more = sources_from_mesh(d.mesh, m.extent);
    sources.insert(sources.end(), more.begin(), more.end());
  }
  return sources;
}

std::vector<MetricSource> front_sources(const ViscousResult& v, double reach) {
  std::vector<MetricSource> out;
  const ExtentOptions extent{ExtentKind::circle, 0.0, 0.0};
  for (const std::vector<Index>& front : v.fronts) {
    const std::size_t n = front.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 a = v.layers.points[static_cast<std::size_t>(front[k])];
      const Vec2 b = v.layers.points[static_cast<std::size_t>(front[(k + 1) % n])];
      const Vec2 d = b - a;
      const double len = std::hypot(d.x, d.y);
      if (!(len > 0.0)) continue;
      Box box = make_extent(a, b, extent);
      const double grow = reach * len;
      box.lo = {box.lo.x - grow, box.lo.y - grow};
      box.hi = {box.hi.x + grow, box.hi.y + grow};
      out.push_back({isotropic_metric(len), box});
    }
  }
  return out;
}

std::vector<MetricSource> outer_sources(const Geometry& geometry, const Box& root, double reach) {
  std::vector<MetricSource> out;
  for (const Loop& l : geometry.loops) {
    if (!l.is_outer) continue;
    const Box b = bounding_box(l);
    // The free band between the outer loop and the root box, on its narrowest side.
    const double band = std::min({b.lo.x - root.lo.x, b.lo.y - root.lo.y, root.hi.x - b.hi.x,
                                  root.hi.y - b.hi.y});
    if (!(band > 0.0)) continue;
    const std::size_t n = l.points.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 a = l.points[k], c = l.points[(k + 1) % n];
      const double len = std::hypot(c.x - a.x, c.y - a.y);
      if (!(len > 0.0)) continue;
      Box e = make_extent(a, c, {ExtentKind::circle, 0.0, 0.0});
      const double grow = reach > 0.0 ? std::min(band, std::max(reach, 4.0 * len)) : band;
      e.lo = {e.lo.x - grow, e.lo.y - grow};
      e.hi = {e.hi.x + grow, e.hi.y + grow};
      out.push_back({isotropic_metric(std::min(len, band / 4.0)), e});
    }
  }
  return out;
}

namespace {

double process_cpu_seconds() {
  timespec t{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The barriers of carving: the viscous fronts, the bodies without layers and the outer loop
// (the root box always extends beyond it: root_margin > 0 or a circle inside the square).
struct Barriers {
  std::vector<std::vector<Vec2>> barriers;
  GapFronts gap;
};

Barriers carving_barriers(const Geometry& g, const ViscousResult& v) {
  Barriers b;
  std::vector<bool> layered(g.loops.size(), false);
  for (Index l : v.front_loop) layered[static_cast<std::size_t>(l)] = true;
  for (const std::vector<Index>& front : v.fronts) {
    std::vector<Vec2> pts;
    pts.reserve(front.size());
    for (Index id : front) pts.push_back(v.layers.points[static_cast<std::size_t>(id)]);
    b.barriers.push_back(std::move(pts));
  }
  for (std::size_t l = 0; l < g.loops.size(); ++l)
    if (!layered[l]) {
      b.barriers.push_back(g.loops[l].points);
      b.gap.exposed_loops.push_back(g.loops[l].points);
    }
  if (!v.fronts.empty()) {
    b.gap.viscous = &v.layers;
    b.gap.viscous_fronts = v.fronts;
  }
  return b;
}

MeshForm assembled_form(OutputForm f) {
  switch (f) {
    case OutputForm::polygon: return MeshForm::polygon;
    case OutputForm::mixed: return MeshForm::mixed;
    case OutputForm::triangles: return MeshForm::triangles;
  }
  return MeshForm::polygon;
}

}  // namespace

MemoryEstimate estimate_mesh_memory(const Geometry& geometry, const ViscousResult& viscous, const Mesh& background) {
  double front_points = 0.0;
  for (const auto& front : viscous.fronts) front_points += static_cast<double>(front.size());
  std::vector<char> layered(geometry.loops.size(), 0);
  for (Index f : viscous.front_loop) layered[static_cast<std::size_t>(f)] = 1;
  for (std::size_t l = 0; l < geometry.loops.size(); ++l)
    if (!layered[l]) front_points += static_cast<double>(geometry.loops[l].points.size());
  MemoryEstimate e;
  e.cells = viscous.layers.num_cells() + background.num_cells() +
            static_cast<Index>(kStitchCellsPerFrontPoint * front_points);
  e.bytes = kBaseBytes + kPeakBytesPerCell * static_cast<double>(e.cells);
  return e;
}

namespace {

void check_memory_estimate(MemoryEstimate& e, const PipelineOptions& options, const std::string& where) {
  const std::optional<std::size_t> available = available_memory_bytes();
  e.limit_bytes = options.memory_limit_bytes ? *options.memory_limit_bytes
                                             : (available ? static_cast<double>(*available) : 0.0);
  if (e.limit_bytes <= 0.0 || e.bytes <= e.limit_bytes) return;
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  throw InputError(where, fmt::format("this mesh would need about {:.3g} GiB (about {} cells at {:.0f} bytes "
                                       "each and the program), more than the {:.3g} GiB {}; coarsen the geometry's "
                                       "segments or the case's spacing, or give a larger memory limit",
                                       e.bytes / kGiB, e.cells, kPeakBytesPerCell, e.limit_bytes / kGiB,
                                       options.memory_limit_bytes ? "of the memory limit"
                                                                  : "this machine has available"));
}

}  // namespace

PipelineResult run_pipeline(const Case& c, Stage last, const PipelineOptions& options) {
  using Clock = std::chrono::steady_clock;
  PipelineResult r;
  auto timed = [&](const char* name, auto&& f) {
    if (options.on_stage) options.on_stage(name);
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    f();
    r.timings.push_back({name, std::chrono::duration<double>(Clock::now() - t0).count(),
                         process_cpu_seconds() - c0});
  };
  timed("geometry", [&] {
    r.geometry = build_geometry(c);
    r.geometry_report = validate_geometry(r.geometry);
  });
  const bool layers = last != Stage::background;
  // The root box's margin: the case's, or the larger one a merged far field asks for.
  const double root_margin = std::max(c.mesh.root_margin, c.mesh.outer_margin);
  const ViscousOptions& viscous = options.viscous ? *options.viscous : c.viscous;
  if (layers) timed("viscous", [&] { r.viscous = extrude_layers(r.geometry, viscous); });
  timed("sources", [&] {
    r.sources = case_sources(c, r.geometry);
    if (layers && options.front_sources) {
      std::vector<MetricSource> more = front_sources(r.viscous, options.front_source_reach);
      r.sources.insert(r.sources.end(), more.begin(), more.end());
    }
    if (last == Stage::full) {
      // A grown root box (outer_margin) keeps the case's band as the short segments' reach.
      const Box b = bounding_box(r.geometry);
      const double reach = c.mesh.outer_margin > c.mesh.root_margin
                               ? c.mesh.root_margin * std::max(b.width(), b.height())
                               : 0.0;
      std::vector<MetricSource> more = outer_sources(r.geometry, background_root_box(r.geometry, root_margin), reach);
      r.sources.insert(r.sources.end(), more.begin(), more.end());
    }
    r.sources.insert(r.sources.end(), options.extra_sources.begin(), options.extra_sources.end());
  });
  if (last == Stage::viscous) {
    // The layers alone; the tree is not needed.
    r.mesh = r.viscous.layers;
    return r;
  }
  timed("tree", [&] {
    r.tree.emplace(build_split_tree(background_root_box(r.geometry, root_margin), r.sources,
                                    c.mesh.tree, &r.tree_stats));
  });
  timed("tree_check", [&] {
    r.tree_violations = check_split_tree(*r.tree, c.mesh.tree);
    r.metric_violations = check_metric_conformity(*r.tree, r.sources, c.mesh.tree);
  });
  timed("background", [&] {
    BackgroundOptions o;
    // Carving needs the voxels themselves; the case's form applies to the assembled mesh.
    o.form = last == Stage::full ? OutputForm::polygon : c.mesh.output;
    o.boundary_marker = c.outer.boundary;
    r.mesh = background_mesh(*r.tree, o);
  });
  if (last == Stage::background) return r;

  r.memory = estimate_mesh_memory(r.geometry, r.viscous, r.mesh);
  check_memory_estimate(r.memory, options, c.file.empty() ? std::string("mesh") : c.file.string());
  Barriers b = carving_barriers(r.geometry, r.viscous);
  timed("carve_stitch", [&] {
    r.carved = carve_and_stitch(r.mesh, b.barriers, b.gap, options.carve, options.stitch,
                                options.widen_rounds);
  });
  // A passage between two viscous fronts narrower than their spacing cannot be widened by
  // releasing voxels (there are none in it): the stitch keeps slivers there. Extrude again with
  // more clearance between fronts, so the layers stop further apart, and keep the better stitch.
  if (r.carved.stitch.min_angle_deg < options.retry_below_deg && options.clearance_retries > 0 &&
      !r.viscous.fronts.empty() && r.carved.stitch.encroach_limited > 0) {
    PipelineOptions more = options;
    more.clearance_retries = options.clearance_retries - 1;
    more.viscous = viscous;
    more.viscous->front_clearance = 3.0 * viscous.front_clearance + 1.0;
    PipelineResult again = run_pipeline(c, last, more);
    if (again.carved.stitch.min_angle_deg > r.carved.stitch.min_angle_deg) {
      double spent = 0.0, spent_cpu = 0.0;
      for (const StageTiming& t : r.timings) {
        spent += t.seconds;
        spent_cpu += t.cpu_seconds;
      }
      again.timings.insert(again.timings.begin(), {"clearance_retry", spent, spent_cpu});
      again.clearance_retries += 1;
      return again;
    }
  }
  timed("assemble", [&] {
    std::vector<const Mesh*> parts;
    if (r.viscous.layers.num_cells() > 0) parts.push_back(&r.viscous.layers);
    parts.push_back(&r.carved.carved.kept);
    parts.push_back(&r.carved.stitch.mesh);
    r.mesh = assemble_mesh(parts, {.form = assembled_form(c.mesh.output), .geometry = &r.geometry});
  });
  timed("check", [&] {
    r.validity = check_mesh(r.mesh);
    r.crossing_edges = count_crossing_edges(r.mesh);
  });
  return r;
}

}  // namespace hymesh
