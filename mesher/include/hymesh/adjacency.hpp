#pragma once
// The cells around each node of a mesh (CSR): the one builder for everything that looks up a
// node's cells (carving's edge adjacency, assembly's open edges, the adaptation's vertex rings
// and transfer stencils).
#include <cstddef>
#include <span>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh {

struct NodeCells {
  // Per node v, entries offsets[v] .. offsets[v + 1] of `cells`: the cells having v, in cell
  // order (a cell that has v twice is listed twice).
  std::vector<Index> offsets, cells;
  std::span<const Index> at(Index v) const {
    return {cells.data() + offsets[v], static_cast<std::size_t>(offsets[v + 1] - offsets[v])};
  }
};

// Builds the cells around every node in two linear passes over cell_nodes; every node id must be
// in [0, num_points). visit(k, c, nodes, i) is called for each entry k as it is filled: node i
// of cell c, whose nodes are `nodes`, so that callers attach data per entry (a neighbour in the
// cell, say) in the same pass.
template <class Visit>
NodeCells build_node_cells(const Mesh& mesh, Visit&& visit) {
  const Index np = mesh.num_points();
  const Index nc = mesh.num_cells();
  NodeCells out;
  out.offsets.assign(static_cast<std::size_t>(np) + 1, 0);
  for (Index v : mesh.cell_nodes) ++out.offsets[v + 1];
  for (Index v = 0; v < np; ++v) out.offsets[v + 1] += out.offsets[v];
  out.cells.resize(mesh.cell_nodes.size());
  std::vector<Index> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (Index c = 0; c < nc; ++c) {
    const std::span<const Index> nodes = mesh.cell(c);
    const Index n = static_cast<Index>(nodes.size());
    for (Index i = 0; i < n; ++i) {
      const Index k = fill[nodes[i]]++;
      out.cells[k] = c;
      visit(k, c, nodes, i);
    }
  }
  return out;
}

inline NodeCells build_node_cells(const Mesh& mesh) {
  return build_node_cells(mesh, [](Index, Index, std::span<const Index>, Index) {});
}

}  // namespace hymesh
