#pragma once
// Mesh file formats. Every writer is atomic (AtomicPath): on failure nothing is left under the
// final name. Every reader throws InputError naming the file and line of the first problem
// (truncated file, wrong counts, unknown element codes, NaN coordinates, indices out of range,
// empty file) and never returns a partly read mesh.
//
// | extension     | format                                      | read | write |
// |---------------|---------------------------------------------|------|-------|
// | .h5 / .hdf5   | native HDF5 (mesh, cell fields, metadata)   | yes  | yes (+ .xdmf sidecar) |
// | .xdmf         | the sidecar; reading it reads its .h5       | yes  | via .h5 |
// | .su2          | SU2 native (polygons split into triangles)  | yes  | yes   |
// | .msh          | Gmsh MSH 4.1 ASCII with physical groups     | yes  | yes   |
// | .vtu          | VTK XML unstructured grid (VTK_POLYGON)     | no   | yes   |
#include <filesystem>

#include "hymesh/mesh.hpp"

namespace hymesh {

enum class MeshFormat { hdf5, su2, gmsh, vtu };
// Format from the file name's extension; InputError for an unknown one.
MeshFormat format_from_path(const std::filesystem::path& path);

MeshData read_mesh_file(const std::filesystem::path& path);
void write_mesh_file(const std::filesystem::path& path, const MeshData& data);

MeshData read_su2(const std::filesystem::path& path);
void write_su2(const std::filesystem::path& path, const MeshData& data);

MeshData read_gmsh(const std::filesystem::path& path);
void write_gmsh(const std::filesystem::path& path, const MeshData& data);

void write_vtu(const std::filesystem::path& path, const MeshData& data);

// Writes path (.h5) and, beside it, path with extension .xdmf that ParaView and VisIt open.
MeshData read_hdf5(const std::filesystem::path& path);
void write_hdf5(const std::filesystem::path& path, const MeshData& data);

// Splits every cell of more than three nodes into triangles (for formats without polygons);
// fields are copied to the pieces, regions kept. Convex cells fan from their first node; a
// non-convex polygon is ear-clipped. Boundary edges are unchanged.
MeshData triangulate_cells(const MeshData& data);

}  // namespace hymesh
