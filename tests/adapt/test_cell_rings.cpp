#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "hymesh/cell_rings.hpp"
#include "hymesh/mesh_generators.hpp"

using namespace hymesh;

namespace {

Mesh mixed_mesh() {
  RectangleGrid g;
  g.nx = 5;
  g.ny = 4;
  Mesh m = rectangle_triangles(g, Diagonal::alternating);
  // Quads on nodes of their own beside the triangles: cells of more than one size.
  RectangleGrid q;
  q.nx = 3;
  q.ny = 2;
  q.lo = {0.0, 1.0};
  q.hi = {0.6, 1.4};
  const Mesh quads = rectangle_quads(q);
  const Index base = m.num_points();
  for (Vec2 p : quads.points) m.add_point(p);
  for (Index c = 0; c < quads.num_cells(); ++c) {
    std::vector<Index> nodes;
    for (Index v : quads.cell(c)) nodes.push_back(base + v);
    m.add_cell(nodes);
  }
  return m;
}

}  // namespace

// The ring of c is every other cell sharing a node with c, each once; `seen` is left all zero,
// and a ring is appended after what `ring` already holds.
TEST(CellRings, VertexRingIsEveryOtherCellSharingANode) {
  const Mesh m = mixed_mesh();
  const NodeCells n2c = build_node_cells(m);
  std::vector<char> seen(static_cast<std::size_t>(m.num_cells()), 0);
  for (Index c = 0; c < m.num_cells(); ++c) {
    std::set<Index> want;
    for (Index d = 0; d < m.num_cells(); ++d) {
      if (d == c) continue;
      for (Index v : m.cell(c))
        if (std::find(m.cell(d).begin(), m.cell(d).end(), v) != m.cell(d).end()) want.insert(d);
    }
    std::vector<Index> ring{-7};
    vertex_ring(m, n2c, c, seen, ring);
    ASSERT_EQ(ring.front(), -7);
    const std::vector<Index> got(ring.begin() + 1, ring.end());
    EXPECT_EQ(std::set<Index>(got.begin(), got.end()), want) << "cell " << c;
    EXPECT_EQ(got.size(), want.size()) << "cell " << c << ": a cell listed twice";
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](char s) { return s == 0; }));
  }
}

// On a structured quad grid an interior cell has the 8 cells around it.
TEST(CellRings, InteriorQuadHasEightNeighbours) {
  RectangleGrid g;
  g.nx = g.ny = 3;
  const Mesh m = rectangle_quads(g);
  std::vector<char> seen(9, 0);
  std::vector<Index> ring;
  vertex_ring(m, build_node_cells(m), 4, seen, ring);
  std::sort(ring.begin(), ring.end());
  EXPECT_EQ(ring, (std::vector<Index>{0, 1, 2, 3, 5, 6, 7, 8}));
}
