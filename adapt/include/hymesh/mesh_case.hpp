#pragma once
// Meshing a case as `hymesh mesh` does it, for that command, for `hymesh solve` on a case with
// neither --mesh nor [flow.mesh], and for the Python module: the pipeline (pipeline.hpp), the mesh
// in the case's formats, its pictures and its report, written into one folder.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hymesh/case_file.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/pipeline.hpp"

namespace hymesh {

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
  // Called as each stage starts ("meshing NAME: STAGE"), for progress; may be empty.
  std::function<void(std::string_view text)> on_stage;
  // The summary's lines (geometry notes, counts, validity, files written); may be empty.
  std::function<void(std::string_view line)> on_line;
};

struct MeshedCase {
  Case c;
  PipelineResult result;
  std::vector<std::filesystem::path> meshes;  // DIR/<base>.<ext>, one per format of the case
  std::vector<std::pair<std::string, std::string>> metadata;  // what the mesh files carry with the mesh
  std::filesystem::path report;
  nlohmann::json report_json;  // what `report` holds
};

// Runs the pipeline on the case at `case_path` and writes DIR/<base>.<ext> (<base> is "mesh"
// for the full pipeline, else the stage), DIR/<base>.png with one picture per zoom window, and
// DIR/<report_name>. InputError for an unknown stage or form, or a case that does not mesh.
MeshedCase mesh_case(const std::filesystem::path& case_path, const std::filesystem::path& dir,
                     const MeshCaseOptions& options);
// The same for a case already in memory (read_case, or built by a program).
MeshedCase mesh_case(Case c, const std::filesystem::path& dir, const MeshCaseOptions& options);

// The mesh `hymesh solve` solves on: the file `mesh_path` when given, else the case's [flow.mesh],
// else the case at `case_path` meshed by mesh_case into `dir` (its report as mesh_report.json,
// options.on_line told first). `source` names the mesh for the solve's report. An InputError of
// the meshing is given again naming the flow file; `command` begins the line that says so.
Mesh solve_mesh(const std::filesystem::path& case_path, const FlowConfig& flow,
                const std::filesystem::path& mesh_path, const std::filesystem::path& dir,
                MeshCaseOptions options, std::string& source, std::string_view command = "hymesh solve");

}  // namespace hymesh
