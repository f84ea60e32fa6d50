#pragma once
// Meshing a case as `hymesh mesh` does it, for that command and for `hymesh solve` on a case
// with neither --mesh nor [flow.mesh]: the pipeline (pipeline.hpp), the mesh in the case's
// formats, its pictures and its report, written into one folder.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/pipeline.hpp"
#include "progress.hpp"

namespace hymesh::app {

struct MeshCaseOptions {
  std::string stage = "full";  // background, viscous or full
  bool steiner = true;
  bool front_sources = true;
  std::string form;            // overrides the case's [mesh] output when set
  bool pictures = true;
  std::string report_name = "report.json";
  // The memory the full mesh may take (PipelineOptions::memory_limit_bytes); unset: what the
  // machine has available.
  std::optional<double> memory_limit_gib;
};

struct MeshedCase {
  Case c;
  PipelineResult result;
  std::vector<std::filesystem::path> meshes;  // DIR/<base>.<ext>, one per format of the case
  std::filesystem::path report;
};

// Runs the pipeline on the case at `case_path` and writes DIR/<base>.<ext> (<base> is "mesh"
// for the full pipeline, else the stage), DIR/<base>.png with one picture per zoom window, and
// DIR/<report_name>. Each stage is shown on `progress` as it starts, the summary as lines.
MeshedCase mesh_case(const std::filesystem::path& case_path, const std::filesystem::path& dir,
                     const MeshCaseOptions& options, Progress& progress);

}  // namespace hymesh::app
