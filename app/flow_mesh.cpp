#include "flow_mesh.hpp"

#include "hymesh/distributed.hpp"
#include "hymesh/mesh_case.hpp"

namespace hymesh::app {

Mesh flow_mesh(const FlowMeshSource& from, const FlowConfig& cfg, Progress& progress, std::string& source) {
  Mesh mesh;
  if (world_rank() == 0) {
    MeshCaseOptions mo;
    mo.pictures = from.pictures;
    mo.on_stage = [&](std::string_view s) { progress.update(s, true); };
    mo.on_line = [&](std::string_view l) { progress.line(l); };
    mesh = solve_mesh(from.case_path, cfg, from.mesh_file, from.out, mo, source, from.command);
  }
  broadcast_mesh(mesh);
  return mesh;
}

}  // namespace hymesh::app
