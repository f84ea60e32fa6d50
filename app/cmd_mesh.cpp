// hymesh mesh CASE [--stage background|viscous|full] -o DIR: runs the meshing pipeline on a case
// (cases/NAME or a case.toml) and writes DIR/<base>.h5 (+ .xdmf, and the case's other formats),
// DIR/<base>.png with one picture per zoom window of the case, and DIR/report.json (geometry
// notes, stage timings, split-tree statistics and constraint checks, viscous and stitching
// figures, mesh quality and validity). <base> is "mesh" for the full pipeline, else the stage.
// The work is in adapt/mesh_case.hpp, which `hymesh solve` and the Python module share.
#include <memory>
#include <string>

#include "commands.hpp"
#include "hymesh/output_folder.hpp"
#include "hymesh/mesh_case.hpp"
#include "progress.hpp"

namespace hymesh::app {

namespace {

struct MeshCommandOptions {
  std::string case_path;
  std::string out_dir;
  MeshCaseOptions mesh;
  bool quiet = false;
};

void run_mesh(const MeshCommandOptions& opt) {
  check_output_folder(opt.out_dir);
  Progress progress(progress_mode(opt.quiet));
  MeshCaseOptions mo = opt.mesh;
  mo.on_stage = [&](std::string_view s) { progress.update(s, true); };
  mo.on_line = [&](std::string_view l) { progress.line(l); };
  mesh_case(opt.case_path, opt.out_dir, mo);
}

}  // namespace

void register_mesh(CLI::App& app) {
  auto opt = std::make_shared<MeshCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mesh", "Mesh a case (cases/NAME or a case.toml): split-tree background, viscous layers, carving, "
      "stitching and assembly, with report and pictures");
  cmd->add_option("case", opt->case_path, "case folder holding case.toml, or a .toml file")
      ->required();
  cmd->add_option("--stage", opt->mesh.stage, "last stage to run: background, viscous, full (default)")
      ->check(CLI::IsMember({"background", "viscous", "full"}));
  cmd->add_flag("!--no-steiner", opt->mesh.steiner,
                "stitch without Steiner points (the thesis's plain constrained Delaunay)");
  cmd->add_flag("!--no-front-sources", opt->mesh.front_sources,
                "do not add metric sources along the viscous fronts to the split-tree");
  cmd->add_option("-o,--output", opt->out_dir, "output folder")->required();
  cmd->add_option("--form", opt->mesh.form, "cell form, overriding the case: polygon, mixed, triangles")
      ->check(CLI::IsMember({"polygon", "mixed", "triangles"}));
  cmd->add_option("--memory-limit", opt->mesh.memory_limit_gib,
                  "GiB the full mesh may take: a mesh estimated larger (before the stitch) is refused "
                  "(default: the memory this machine has available)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", opt->quiet, "print nothing on stdout (no stage lines, no summary); errors still go to stderr");
  cmd->callback([opt] { run_mesh(*opt); });
}

}  // namespace hymesh::app
