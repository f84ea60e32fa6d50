#include "hymesh/cell_rings.hpp"

namespace hymesh {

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
