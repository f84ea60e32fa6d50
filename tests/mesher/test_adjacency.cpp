#include <gtest/gtest.h>

#include <vector>

#include "hymesh/adjacency.hpp"
#include "hymesh/mesh_generators.hpp"

using namespace hymesh;

namespace {

// Quads on the left half, triangles on the right: nodes with 3 to 6 cells around them.
Mesh mixed_mesh() {
  RectangleGrid g;
  g.nx = 4;
  g.ny = 3;
  const Mesh q = rectangle_quads(g);
  const Mesh t = rectangle_triangles(g, Diagonal::alternating);
  Mesh m;
  m.points = q.points;
  for (Index c = 0; c < q.num_cells(); ++c)
    if (c % g.nx < g.nx / 2) m.add_cell(q.cell(c));
  for (Index c = 0; c < t.num_cells(); ++c) {
    const auto n = t.cell(c);
    if (q.points[n[0]].x + q.points[n[1]].x + q.points[n[2]].x > 1.5) m.add_cell(n);
  }
  return m;
}

}  // namespace

// Every node lists exactly the cells that use it, in increasing cell order.
TEST(Adjacency, NodeCellsAreTheInverseOfTheCells) {
  const Mesh m = mixed_mesh();
  const NodeCells around = build_node_cells(m);
  ASSERT_EQ(around.offsets.size(), static_cast<std::size_t>(m.num_points()) + 1);
  ASSERT_EQ(around.cells.size(), m.cell_nodes.size());
  std::vector<std::vector<Index>> want(static_cast<std::size_t>(m.num_points()));
  for (Index c = 0; c < m.num_cells(); ++c)
    for (Index v : m.cell(c)) want[v].push_back(c);
  for (Index v = 0; v < m.num_points(); ++v) {
    const auto got = around.at(v);
    EXPECT_EQ(std::vector<Index>(got.begin(), got.end()), want[v]) << "node " << v;
  }
}

// The visitor sees each entry once, as it is filled: entry k holds cell c, whose node i is the
// node the entry is listed under.
TEST(Adjacency, TheVisitorSeesEveryEntryWithItsCellAndCorner) {
  const Mesh m = mixed_mesh();
  std::vector<int> seen(m.cell_nodes.size(), 0);
  std::vector<Index> corner_node(m.cell_nodes.size(), -1);
  const NodeCells around = build_node_cells(m, [&](Index k, Index c, std::span<const Index> nodes, Index i) {
    ++seen[k];
    EXPECT_EQ(nodes.size(), m.cell(c).size());
    corner_node[k] = nodes[i];
  });
  for (int s : seen) EXPECT_EQ(s, 1);
  for (Index v = 0; v < m.num_points(); ++v)
    for (Index k = around.offsets[v]; k < around.offsets[v + 1]; ++k) EXPECT_EQ(corner_node[k], v);
}
