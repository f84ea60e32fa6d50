#pragma once
// Cells turned counter-clockwise and polygons split into triangles: the mesh operations that the
// readers (cells of any orientation), the writers of formats without polygons and the assembly
// (mixed and triangle forms) share. triangulate_cells (io.hpp) is the public form.
#include "hymesh/mesh.hpp"

namespace hymesh::detail {

// Puts every cell in counter-clockwise order (reversing clockwise ones) and returns how many it
// reversed. The turn at a polygon's lexicographically lowest vertex is decided with orient2d, so
// the decision is exact for simple polygons; a zero-area cell is left as it is for the validity
// checker to report.
Index orient_cells_counter_clockwise(Mesh& mesh);

// Splits every cell with more than `max_nodes` nodes into triangles (see triangulate_cells); the
// formats without polygons keep their quads with max_nodes = 4.
MeshData split_cells_larger_than(const MeshData& data, int max_nodes);

}  // namespace hymesh::detail
