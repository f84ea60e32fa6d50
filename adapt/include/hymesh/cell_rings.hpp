#pragma once
// Neighbourhoods of cells for reconstruction stencils: the vertex ring of a cell (every other
// cell sharing a node with it), from the cells around each node (adjacency.hpp).
#include <vector>

#include "hymesh/adjacency.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

// Appends to `ring` the cells sharing a node with `c`, other than c, each once. `seen` has one
// entry per cell, all zero on entry, and is left all zero.
void vertex_ring(const Mesh& mesh, const NodeCells& n2c, Index c, std::vector<char>& seen,
                 std::vector<Index>& ring);

}  // namespace hymesh
