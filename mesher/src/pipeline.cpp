#include "hymesh/pipeline.hpp"

#include <chrono>

#include "hymesh/background_mesh.hpp"
#include "hymesh/io.hpp"

namespace hymesh {

std::string_view stage_name(Stage s) {
  switch (s) {
    case Stage::background: return "background";
  }
  return "unknown";
}

std::optional<Stage> stage_from_name(std::string_view name) {
  if (name == "background") return Stage::background;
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

PipelineResult run_pipeline(const Case& c, Stage last) {
  using Clock = std::chrono::steady_clock;
  PipelineResult r;
  auto timed = [&](const char* name, auto&& f) {
    const auto t0 = Clock::now();
    f();
    r.timings.push_back({name, std::chrono::duration<double>(Clock::now() - t0).count()});
  };
  timed("geometry", [&] {
    r.geometry = build_geometry(c);
    r.geometry_report = validate_geometry(r.geometry);
  });
  timed("sources", [&] { r.sources = case_sources(c, r.geometry); });
  timed("tree", [&] {
    r.tree.emplace(build_split_tree(background_root_box(r.geometry, c.mesh.root_margin), r.sources,
                                    c.mesh.tree, &r.tree_stats));
  });
  timed("tree_check", [&] {
    r.tree_violations = check_split_tree(*r.tree, c.mesh.tree);
    r.metric_violations = check_metric_conformity(*r.tree, r.sources, c.mesh.tree);
  });
  timed("background", [&] {
    BackgroundOptions o;
    o.form = c.mesh.output;
    o.boundary_marker = c.outer.boundary;
    r.mesh = background_mesh(*r.tree, o);
  });
  (void)last;  // background is the only stage so far; later stages will run after it
  return r;
}

}  // namespace hymesh
