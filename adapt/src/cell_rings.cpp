#include "hymesh/cell_rings.hpp"

namespace hymesh {

NodeCells node_to_cells(const Mesh& mesh) {
  NodeCells r;
  r.offsets.assign(mesh.num_points() + 1, 0);
  for (Index v : mesh.cell_nodes) ++r.offsets[v + 1];
  for (Index v = 0; v < mesh.num_points(); ++v) r.offsets[v + 1] += r.offsets[v];
  r.cells.resize(mesh.cell_nodes.size());
  std::vector<Index> fill(r.offsets.begin(), r.offsets.end() - 1);
  for (Index c = 0; c < mesh.num_cells(); ++c)
    for (Index v : mesh.cell(c)) r.cells[fill[v]++] = c;
  return r;
}

void vertex_ring(const Mesh& mesh, const NodeCells& n2c, Index c, std::vector<char>& seen,
                 std::vector<Index>& ring) {
  const std::size_t start = ring.size();
  seen[c] = 1;
  for (Index v : mesh.cell(c))
    for (Index k = n2c.offsets[v]; k < n2c.offsets[v + 1]; ++k) {
      const Index j = n2c.cells[k];
      if (!seen[j]) {
        seen[j] = 1;
        ring.push_back(j);
      }
    }
  seen[c] = 0;
  for (std::size_t k = start; k < ring.size(); ++k) seen[ring[k]] = 0;
}

}  // namespace hymesh
