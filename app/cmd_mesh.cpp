// hymesh mesh CASE --stage background -o DIR: runs the meshing pipeline on a case
// (cases/NAME or a case.toml) and writes DIR/<stage>.h5 (+ .xdmf, and the case's other formats),
// DIR/<stage>.png with one picture per zoom window of the case, and DIR/report.json (geometry
// notes, stage timings, split-tree statistics and constraint checks, mesh quality).
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "commands.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/plot.hpp"
#include "hymesh/quality_report.hpp"

namespace hymesh::app {

namespace {

struct MeshCommandOptions {
  std::string case_path;
  std::string stage = "background";
  std::string out_dir;
  std::string form;  // overrides the case's [mesh] output
};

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

void run_mesh(const MeshCommandOptions& opt) {
  Case c = read_case(opt.case_path);
  if (!opt.form.empty()) c.mesh.output = output_form_from_name(opt.form).value();
  const auto stage = stage_from_name(opt.stage);
  if (!stage) throw InputError("--stage", fmt::format("unknown stage '{}'", opt.stage));
  PipelineResult r = run_pipeline(c, *stage);

  const std::filesystem::path dir = opt.out_dir;
  std::filesystem::create_directories(dir);
  const std::string base = std::string(stage_name(*stage));
  MeshData data;
  data.mesh = r.mesh;
  data.metadata = {{"case", c.name}, {"stage", base},
                   {"output_form", std::string(output_form_name(c.mesh.output))}};
  std::vector<std::string> written;
  for (const std::string& ext : c.mesh.formats) {
    const std::filesystem::path p = dir / (base + "." + ext);
    write_mesh_file(p, data);
    written.push_back(p.string());
  }
  PlotOptions plot;
  // The geometry drawn over the mesh, so the pictures show how the voxels follow it.
  for (const Loop& l : r.geometry.loops) {
    std::vector<Vec2> line = l.points;
    if (!line.empty()) line.push_back(line.front());
    plot.overlay_polylines.push_back(std::move(line));
  }
  plot.title = fmt::format("{}: {} mesh, {} cells", c.name, base, r.mesh.num_cells());
  const std::filesystem::path png = dir / (base + ".png");
  write_mesh_png(png, r.mesh, plot);
  written.push_back(png.string());
  for (const ZoomWindow& z : c.zoom) {
    PlotOptions zp = plot;
    zp.title = fmt::format("{}: {} mesh, {}", c.name, base, z.name);
    zp.window = PlotWindow{z.box.lo.x, z.box.hi.x, z.box.lo.y, z.box.hi.y};
    const std::filesystem::path p = dir / fmt::format("{}_{}.png", base, z.name);
    write_mesh_png(p, r.mesh, zp);
    written.push_back(p.string());
  }

  nlohmann::json timings = nlohmann::json::array();
  double total = 0.0;
  for (const StageTiming& t : r.timings) {
    timings.push_back({{"stage", t.stage}, {"seconds", t.seconds}});
    total += t.seconds;
  }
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
      {"files", written}};
  const std::filesystem::path rp = dir / "report.json";
  write_file_atomically(rp, [&](std::ostream& os) { os << report.dump(2) << "\n"; });

  for (const std::string& n : r.geometry_report.notes) fmt::print("note: {}\n", n);
  fmt::print("{}: {} leaves (depth {}, {} sources), {} cells, {} points; constraints {}, metric "
             "{}; {:.3f} s\n",
             c.name, r.tree_stats.leaves, r.tree_stats.max_depth, r.sources.size(),
             r.mesh.num_cells(), r.mesh.num_points(),
             r.tree_violations.empty() ? "ok" : fmt::format("{} violations", r.tree_violations.size()),
             r.metric_violations.empty() ? "conforming"
                                         : fmt::format("{} violations", r.metric_violations.size()),
             total);
  fmt::print("wrote {} and {}\n", fmt::join(written, ", "), rp.string());
}

}  // namespace

void register_mesh(CLI::App& app) {
  auto opt = std::make_shared<MeshCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mesh", "Mesh a case (cases/NAME or a case.toml): background split-tree mesh, with report");
  cmd->add_option("case", opt->case_path, "case folder holding case.toml, or a .toml file")
      ->required();
  cmd->add_option("--stage", opt->stage, "last stage to run (background)")
      ->check(CLI::IsMember({"background"}));
  cmd->add_option("-o,--output", opt->out_dir, "output folder")->required();
  cmd->add_option("--form", opt->form, "cell form, overriding the case: polygon, mixed, triangles")
      ->check(CLI::IsMember({"polygon", "mixed", "triangles"}));
  cmd->callback([opt] { run_mesh(*opt); });
}

}  // namespace hymesh::app
