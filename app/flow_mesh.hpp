#pragma once
// The mesh a flow command (solve, polar) solves on: the mesh file, else the flow's [flow.mesh],
// else the case meshed first as `hymesh mesh` meshes it (mesh_case.hpp, solve_mesh), its progress
// on the command's progress line. Under mpirun rank 0 reads or makes it and sends it to the
// others (collective).
#include <filesystem>
#include <string>

#include "progress.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh::app {

struct FlowMeshSource {
  std::filesystem::path case_path;
  std::string mesh_file;      // --mesh; empty: none given
  std::filesystem::path out;  // where a case meshed first writes its files
  bool pictures = true;
  std::string command;        // "hymesh solve", for the line saying the case is meshed first
};

// `source` names the mesh for report.json.
Mesh flow_mesh(const FlowMeshSource& from, const FlowConfig& cfg, Progress& progress, std::string& source);

}  // namespace hymesh::app
