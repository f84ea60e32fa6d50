#pragma once
// Assembly of one conforming mesh from the mesher's parts (thesis chapter 6): the viscous layers,
// the kept background voxels and the stitching triangles.
//
//  - Nodes: parts share front nodes by position (the stitch uses the very coordinates of the voxel
//    and viscous fronts), so nodes are merged by exact coordinate equality (a hash of the bit
//    patterns, -0 folded onto +0); points no cell uses are dropped.
//  - Cells keep the region tag of their part (viscous, background, stitch).
//  - Boundary markers: the parts' marked boundary edges that are still on the boundary of the
//    assembled mesh are kept (markers merged by name), those that became interior are dropped.
//    Remaining open edges take the marker of the geometry segment they lie on (exact collinearity),
//    when a Geometry is given: walls from body loops, farfield / inflow / outflow / symmetry from
//    the outer loop.
//  - Form: `polygon` keeps every cell as is; `mixed` keeps triangles and quads and splits larger
//    polygons (voxels with hanging nodes) into triangles; `triangles` splits every cell.
#include <optional>
#include <span>
#include <string_view>

#include "hymesh/geometry.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

enum class MeshForm { polygon, mixed, triangles };
std::string_view mesh_form_name(MeshForm form);
std::optional<MeshForm> mesh_form_from_name(std::string_view name);

struct AssembleOptions {
  MeshForm form = MeshForm::polygon;
  const Geometry* geometry = nullptr;  // marks open edges lying on its segments (may be null)
};

// Throws InputError naming the edge and its coordinates when an open edge of the assembled mesh
// has no marker from a part and lies on no geometry segment, and for a part whose cell or
// boundary edge refers to a point out of range.
Mesh assemble_mesh(std::span<const Mesh* const> parts, const AssembleOptions& options = {});

}  // namespace hymesh
