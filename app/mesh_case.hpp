#pragma once
// Meshing a case as `hymesh mesh` does it, for that command and for `hymesh solve` on a case
// with neither --mesh nor [flow.mesh]: the pipeline (pipeline.hpp), the mesh in the case's
// formats, its pictures and its report, written into one folder.
#include <filesystem>
#include <string>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/flow_config.hpp"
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

// Where a flow command (solve, polar) takes its mesh from.
struct FlowMeshSource {
  std::filesystem::path case_path;
  std::string mesh_file;          // --mesh; empty: none given
  std::filesystem::path out;      // where a case meshed first writes its files
  bool pictures = true;
  std::string command;            // "hymesh solve", for the line saying the case is meshed first
};

// The mesh to solve on: the mesh file, else the flow's [flow.mesh], else the case meshed as
// `hymesh mesh` meshes it, its files written into `out` (its report as mesh_report.json).
// `source` names it for report.json. Under mpirun rank 0 reads or makes it and sends it to the
// others (collective).
Mesh flow_mesh(const FlowMeshSource& from, const FlowConfig& cfg, Progress& progress, std::string& source);

}  // namespace hymesh::app
