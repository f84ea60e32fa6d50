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
// | .cgns         | CGNS (HDF5): zone, BCs by marker, solution  | yes  | yes   |
#include <filesystem>
#include <string_view>

#include "hymesh/mesh.hpp"

namespace hymesh {

// MeshData::metadata key under which the .su2 and .msh readers record how many clockwise cells
// they reversed into counter-clockwise order (absent when none was).
inline constexpr std::string_view kMetaReorientedCells = "reoriented_clockwise_cells";

// MeshData::metadata key prefix under which a marker's flow boundary kind is recorded
// ("boundary_kind.wall" = "slip_wall"); the CGNS writer takes the markers' BCType from it.
inline constexpr std::string_view kMetaBoundaryKindPrefix = "boundary_kind.";

enum class MeshFormat { hdf5, su2, gmsh, vtu, cgns };
// Format from the file name's extension; InputError for an unknown one.
MeshFormat format_from_path(const std::filesystem::path& path);

MeshData read_mesh_file(const std::filesystem::path& path);
void write_mesh_file(const std::filesystem::path& path, const MeshData& data);

MeshData read_su2(const std::filesystem::path& path);
void write_su2(const std::filesystem::path& path, const MeshData& data);

MeshData read_gmsh(const std::filesystem::path& path);
void write_gmsh(const std::filesystem::path& path, const MeshData& data);

void write_vtu(const std::filesystem::path& path, const MeshData& data);

// One unstructured zone: cells grouped by shape into sections (TRI_3 and QUAD_4 with a BAR_2
// section per marker; every section NGON_n, the markers by node, when there is any polygon, as
// ParaView needs), a BC per marker (BCType from the boundary kind metadata, else the marker's
// name), the cell fields as a cell-centred FlowSolution under their SIDS names (io_cgns.cpp).
void write_cgns(const std::filesystem::path& path, const MeshData& data);
// What write_cgns writes, and the same shapes from elsewhere: one base of dimensions 2 and 2, one
// unstructured zone, TRI_3 / QUAD_4 / NGON_n cells numbered 1..num_cells, BAR_2 boundary edges,
// BCs by BAR_2 element (EdgeCenter) or by node (Vertex), a cell-centred FlowSolution. Cells come
// in the file's order; SIDS arrays become hymesh's fields (Density, VelocityX, ... -> rho, u, ...,
// conserved when its four arrays are there), "<name>_0", "<name>_1", ... one field; the BCTypes
// of flow kinds go back into boundary_kind metadata. A marker without edges is not in the file.
MeshData read_cgns(const std::filesystem::path& path);

// Writes path (.h5) and, beside it, path with extension .xdmf that ParaView and VisIt open.
MeshData read_hdf5(const std::filesystem::path& path);
void write_hdf5(const std::filesystem::path& path, const MeshData& data);

// Splits every cell of more than three nodes into triangles (for formats without polygons), adding
// no points: the pieces take the cell's place in the cell order, its region and its field values.
// A strictly convex cell (orient2d > 0 at every vertex) fans from its first node. Any other cell
// (a straight-through vertex such as a hanging mid-edge node, where a fan could make zero-area
// triangles, or a reflex vertex) is ear-clipped: at each step, among the strictly convex corners
// whose triangle holds no other remaining vertex (not even on its sides), it cuts the one whose
// triangle has the largest minimum angle. InputError naming the cell for an outline that is not a
// simple counter-clockwise polygon: clockwise, two non-adjacent sides touching or crossing, or a
// side folding back onto the next. Boundary edges are unchanged.
MeshData triangulate_cells(const MeshData& data);

}  // namespace hymesh
