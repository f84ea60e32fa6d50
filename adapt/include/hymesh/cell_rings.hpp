#pragma once
// Neighbourhoods of cells for reconstruction stencils: the cells around each node (CSR) and the
// vertex ring of a cell (every other cell sharing a node with it).
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh {

struct NodeCells {
  std::vector<Index> offsets;  // size num_points + 1
  std::vector<Index> cells;
};
NodeCells node_to_cells(const Mesh& mesh);

// Appends to `ring` the cells sharing a node with `c`, other than c, each once. `seen` has one
// entry per cell, all zero on entry, and is left all zero.
void vertex_ring(const Mesh& mesh, const NodeCells& n2c, Index c, std::vector<char>& seen,
                 std::vector<Index>& ring);

}  // namespace hymesh
