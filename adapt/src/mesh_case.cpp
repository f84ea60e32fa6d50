#include "hymesh/mesh_case.hpp"

#include <fmt/format.h>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/memory.hpp"
#include "hymesh/plot.hpp"
#include "hymesh/quality_report.hpp"

namespace hymesh {

namespace fs = std::filesystem;

namespace {

nlohmann::json tree_json(const PipelineResult& r) {
  const SplitTreeStats& s = r.tree_stats;
  nlohmann::json by_aspect = nlohmann::json::object();
  for (std::size_t k = 0; k < s.leaves_by_aspect.size(); ++k)
    if (s.leaves_by_aspect[k] > 0) by_aspect[fmt::format("{}", 1 << k)] = s.leaves_by_aspect[k];
  std::map<std::string, Index> kinds;
  for (const TreeViolation& v : r.tree_violations) ++kinds[std::string(violation_name(v.kind))];
  nlohmann::json checks = nlohmann::json::object();
  for (const auto& [k, n] : kinds) checks[k] = n;
  return {{"leaves", s.leaves},
          {"nodes", s.nodes},
          {"max_depth", s.max_depth},
          {"max_level_x", s.max_level_x},
          {"max_level_y", s.max_level_y},
          {"min_leaf_size", s.min_leaf_size},
          {"leaves_by_aspect_ratio", by_aspect},
          {"metric_splits", s.metric_splits},
          {"constraint_splits", s.constraint_splits},
          {"constraint_rounds", s.constraint_rounds},
          {"metric_seconds", s.metric_seconds},
          {"constraint_seconds", s.constraint_seconds},
          {"node_pool_bytes", s.memory_bytes},
          {"sources", r.sources.size()},
          {"constraint_violations", r.tree_violations.size()},
          {"constraint_violations_by_kind", checks},
          {"metric_violations", r.metric_violations.size()},
          {"constraints_ok", r.tree_violations.empty()},
          {"metric_conforming", r.metric_violations.empty()}};
}

Index count_region(const Mesh& m, Region g) {
  Index n = 0;
  for (Region x : m.cell_region) n += x == g ? 1 : 0;
  return n;
}

nlohmann::json cells_by_region(const Mesh& m) {
  nlohmann::json j = nlohmann::json::object();
  for (Region g : {Region::viscous, Region::background, Region::stitch})
    j[std::string(region_name(g))] = count_region(m, g);
  return j;
}

nlohmann::json viscous_json(const ViscousResult& v) {
  const ViscousStats& s = v.stats;
  return {{"bodies", s.bodies},
          {"stacks", s.stacks},
          {"fan_corners", s.fan_corners},
          {"blended_nodes", s.blended_nodes},
          {"reduced_by_geometry", s.reduced_by_geometry},
          {"reduced_by_fronts", s.reduced_by_fronts},
          {"strips_truncated", s.strips_truncated},
          {"skew_splits", s.skew_splits},
          {"exposed_segments", s.exposed_segments},
          {"front_iterations", s.front_iterations},
          {"quads", s.quads},
          {"triangles", s.triangles},
          {"max_layers", s.max_layers}};
}

nlohmann::json stitch_json(const CarvedStitch& cs) {
  const StitchResult& s = cs.stitch;
  return {{"triangles", s.mesh.num_cells()},
          {"steiner_points", s.num_steiner},
          {"min_angle_deg", s.min_angle_deg},
          {"below_20_deg", s.below_target},
          {"front_angle_limited", s.front_angle_limited},
          {"encroach_limited", s.encroach_limited},
          {"hit_cap", s.hit_cap},
          {"widening_rounds", cs.rounds},
          {"released_voxels", cs.released},
          {"carve_blocks", cs.carved.num_blocks},
          {"voxel_fronts", cs.carved.fronts.size()}};
}

std::vector<fs::path> write_meshes(const MeshedCase& m, const fs::path& dir, const std::string& base) {
  MeshData data;
  data.mesh = m.result.mesh;
  data.metadata = m.metadata;
  std::vector<fs::path> written;
  for (const std::string& ext : m.c.mesh.formats) {
    const fs::path p = dir / (base + "." + ext);
    write_mesh_file(p, data);
    written.push_back(p);
  }
  return written;
}

std::vector<fs::path> write_pictures(const MeshedCase& m, const fs::path& dir, const std::string& base,
                                     bool full) {
  const Case& c = m.c;
  const PipelineResult& r = m.result;
  PlotOptions plot;
  // The geometry drawn over the mesh, so the pictures show how the voxels follow it.
  for (const Loop& l : r.geometry.loops) {
    std::vector<Vec2> line = l.points;
    if (!line.empty()) line.push_back(line.front());
    plot.overlay_polylines.push_back(std::move(line));
  }
  const std::string what = full ? "hybrid" : base;
  plot.title = fmt::format("{}: {} mesh, {} cells (viscous green, background red, stitch blue)",
                           c.name, what, r.mesh.num_cells());
  std::vector<fs::path> written;
  const fs::path png = dir / (base + ".png");
  write_mesh_png(png, r.mesh, plot);
  written.push_back(png);
  for (const ZoomWindow& z : c.zoom) {
    PlotOptions zp = plot;
    zp.title = fmt::format("{}: {} mesh, {}", c.name, what, z.name);
    zp.window = PlotWindow{z.box.lo.x, z.box.hi.x, z.box.lo.y, z.box.hi.y};
    const fs::path p = dir / fmt::format("{}_{}.png", base, z.name);
    write_mesh_png(p, r.mesh, zp);
    written.push_back(p);
  }
  return written;
}

nlohmann::json mesh_report(const MeshedCase& m, Stage stage, const std::string& base,
                           const std::vector<std::string>& written, double total) {
  const Case& c = m.c;
  const PipelineResult& r = m.result;
  nlohmann::json timings = nlohmann::json::array();
  for (const StageTiming& t : r.timings)
    timings.push_back({{"stage", t.stage}, {"seconds", t.seconds}, {"cpu_seconds", t.cpu_seconds}});
  nlohmann::json report = {
      {"case", c.name},
      {"case_file", c.file.string()},
      {"stage", base},
      {"output_form", output_form_name(c.mesh.output)},
      {"geometry",
       {{"loops", r.geometry_report.loops},
        {"segments", r.geometry_report.segments},
        {"notes", r.geometry_report.notes}}},
      {"timings", timings},
      {"total_seconds", total},
      {"tree", tree_json(r)},
      {"quality", quality_json(r.mesh)},
      {"cells_by_region", cells_by_region(r.mesh)},
      {"files", written}};
  if (stage != Stage::background) report["viscous"] = viscous_json(r.viscous);
  if (stage == Stage::full) {
    // The estimate made before the stitch (pipeline.hpp) against what the run then held.
    const std::size_t peak = peak_resident_bytes();
    report["memory"] = {{"estimated_cells", r.memory.cells},
                        {"estimated_bytes", r.memory.bytes},
                        {"limit_bytes", r.memory.limit_bytes},
                        {"peak_bytes", peak},
                        {"peak_bytes_per_cell", r.mesh.num_cells() > 0 ? static_cast<double>(peak) / r.mesh.num_cells() : 0.0}};
    report["stitch"] = stitch_json(r.carved);
    report["stitch"]["clearance_retries"] = r.clearance_retries;
    report["crossing_edges"] = r.crossing_edges;
    report["valid"] = r.validity->ok() && r.crossing_edges == 0;
  }
  return report;
}

void print_summary(const MeshedCase& m, const std::vector<std::string>& written, double total,
                   const std::function<void(std::string_view)>& on_line) {
  if (!on_line) return;
  const auto line = [&](const std::string& text) { on_line(text); };
  const Case& c = m.c;
  const PipelineResult& r = m.result;
  for (const std::string& n : r.geometry_report.notes) line(fmt::format("note: {}", n));
  line(fmt::format(
      "{}: {} leaves (depth {}, {} sources), {} cells, {} points; constraints {}, metric {}; {:.3f} s", c.name,
      r.tree_stats.leaves, r.tree_stats.max_depth, r.sources.size(), r.mesh.num_cells(), r.mesh.num_points(),
      r.tree_violations.empty() ? "ok" : fmt::format("{} violations", r.tree_violations.size()),
      r.metric_violations.empty() ? "conforming" : fmt::format("{} violations", r.metric_violations.size()),
      total));
  if (r.validity) {
    const ValidityReport& v = *r.validity;
    line(fmt::format(
        "full mesh: {} cells ({} viscous, {} background, {} stitch), {} points; {} negative, {} crossing edges, "
        "watertight {}, area error {:.2e}; stitch min angle {:.2f} deg ({} Steiner points)",
        r.mesh.num_cells(), count_region(r.mesh, Region::viscous), count_region(r.mesh, Region::background),
        count_region(r.mesh, Region::stitch), r.mesh.num_points(), v.negative_cells, r.crossing_edges,
        v.watertight, v.area_relative_error, r.carved.stitch.min_angle_deg, r.carved.stitch.num_steiner));
    if (!v.ok() || r.crossing_edges != 0) line(fmt::format("INVALID: {}", v.summary()));
  }
  line(fmt::format("wrote {}", fmt::join(written, ", ")));
}

}  // namespace

MeshedCase mesh_case(const fs::path& case_path, const fs::path& dir, const MeshCaseOptions& options) {
  return mesh_case(read_case(case_path), dir, options);
}

MeshedCase mesh_case(Case c, const fs::path& dir, const MeshCaseOptions& options) {
  keep_freed_memory_for_reuse();
  check_case_domain(c);
  MeshedCase m;
  m.c = std::move(c);
  if (!options.form.empty()) {
    const auto form = output_form_from_name(options.form);
    if (!form) throw InputError("form", fmt::format("unknown cell form '{}' (polygon, mixed, triangles)", options.form));
    m.c.mesh.output = *form;
  }
  const auto stage = stage_from_name(options.stage);
  if (!stage) throw InputError("--stage", fmt::format("unknown stage '{}'", options.stage));
  PipelineOptions po;
  po.stitch.steiner = options.steiner;
  po.front_sources = options.front_sources;
  if (options.memory_limit_gib) po.memory_limit_bytes = *options.memory_limit_gib * 1024.0 * 1024.0 * 1024.0;
  if (options.on_stage)
    po.on_stage = [&](std::string_view s) { options.on_stage(fmt::format("meshing {}: {}", m.c.name, s)); };
  m.result = run_pipeline(m.c, *stage, po);

  fs::create_directories(dir);
  const std::string base = *stage == Stage::full ? "mesh" : std::string(stage_name(*stage));
  m.metadata = {{"case", m.c.name}, {"stage", base}, {"output_form", std::string(output_form_name(m.c.mesh.output))}};
  m.meshes = write_meshes(m, dir, base);
  std::vector<std::string> written;
  for (const fs::path& p : m.meshes) written.push_back(p.string());
  if (options.pictures)
    for (const fs::path& p : write_pictures(m, dir, base, *stage == Stage::full)) written.push_back(p.string());
  double total = 0.0;
  for (const StageTiming& t : m.result.timings) total += t.seconds;
  m.report = dir / options.report_name;
  m.report_json = mesh_report(m, *stage, base, written, total);
  write_file_atomically(m.report, [&](std::ostream& os) { os << m.report_json.dump(2) << "\n"; });
  written.push_back(m.report.string());
  print_summary(m, written, total, options.on_line);
  return m;
}

Mesh solve_mesh(const fs::path& case_path, const FlowConfig& flow, const fs::path& mesh_path, const fs::path& dir,
                MeshCaseOptions options, std::string& source, std::string_view command) {
  if (!mesh_path.empty()) {
    source = mesh_path.string();
    return read_mesh_file(mesh_path).mesh;
  }
  if (flow.mesh) {
    source = "[flow.mesh] " + flow.mesh->generator;
    return generate_flow_mesh(*flow.mesh);
  }
  if (options.on_line)
    options.on_line(fmt::format("{}: no --mesh and no [flow.mesh]: meshing the case first, as `hymesh mesh` "
                                "does, into {}",
                                command, dir.string()));
  options.report_name = "mesh_report.json";  // report.json is the solve's
  try {
    MeshedCase m = mesh_case(case_path, dir, options);
    source = m.meshes.empty() ? m.report.string() : m.meshes.front().string();
    return std::move(m.result.mesh);
  } catch (const InputError& e) {
    throw InputError(flow.file.string(), fmt::format("no --mesh and no [flow.mesh], and the case does not mesh: {}",
                                                     e.what()));
  }
}

}  // namespace hymesh
