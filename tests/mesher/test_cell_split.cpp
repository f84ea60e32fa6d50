#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/cell_split.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/validity.hpp"

using namespace hymesh;
using namespace hymesh::detail;

namespace {

// Star-shaped polygons (mostly non-convex, 3 to 12 nodes) side by side, each stored in a random
// direction; `clockwise` says which were stored clockwise.
Mesh random_polygons(std::mt19937& rng, int count, std::vector<bool>& clockwise) {
  std::uniform_real_distribution<double> r(0.4, 1.0);
  std::uniform_int_distribution<int> sides(3, 12), coin(0, 1);
  Mesh m;
  for (int k = 0; k < count; ++k) {
    const int n = sides(rng);
    const Vec2 centre{3.0 * k, 0.0};
    std::vector<Index> nodes;
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * std::numbers::pi * i / n;
      nodes.push_back(m.add_point(centre + r(rng) * Vec2{std::cos(t), std::sin(t)}));
    }
    clockwise.push_back(coin(rng) == 1);
    if (clockwise.back()) std::reverse(nodes.begin(), nodes.end());
    m.add_cell(nodes);
  }
  return m;
}

}  // namespace

// Exactly the clockwise cells are reversed (and counted), the others left as they were; every
// cell then has positive area.
TEST(CellSplit, OrientingReversesExactlyTheClockwiseCells) {
  std::mt19937 rng(11);
  std::vector<bool> clockwise;
  Mesh m = random_polygons(rng, 200, clockwise);
  const Mesh before = m;
  const Index reversed = orient_cells_counter_clockwise(m);
  Index want = 0;
  for (Index c = 0; c < m.num_cells(); ++c) {
    EXPECT_GT(cell_area(m, c), 0.0) << c;
    std::vector<Index> nodes(before.cell(c).begin(), before.cell(c).end());
    if (clockwise[c]) {
      ++want;
      std::reverse(nodes.begin(), nodes.end());
    }
    EXPECT_EQ(std::vector<Index>(m.cell(c).begin(), m.cell(c).end()), nodes) << c;
  }
  EXPECT_EQ(reversed, want);
  EXPECT_EQ(orient_cells_counter_clockwise(m), 0);  // a second pass finds nothing
}

// A sliver with a vertex 2^-50 off the line through two points 1e8 apart: the exact predicate at
// its lowest vertex decides the turn.
TEST(CellSplit, OrientationOfANearlyFlatTriangleIsExact) {
  Mesh m;
  const double e = std::ldexp(1.0, -50);
  m.add_point({0.1, 0.1});
  m.add_point({1e8 + 0.3, 1e8 + 0.3});
  m.add_point({0.5, 0.5 + e});  // just left of the line: a, b, c counter-clockwise
  m.add_cell({0, 2, 1});        // stored clockwise
  EXPECT_EQ(orient_cells_counter_clockwise(m), 1);
  EXPECT_EQ(std::vector<Index>(m.cell(0).begin(), m.cell(0).end()), (std::vector<Index>{1, 2, 0}));
  // A cell with all nodes on one line is left for the validity checker.
  Mesh flat;
  for (Vec2 p : {Vec2{0, 0}, Vec2{1, 1}, Vec2{2, 2}}) flat.add_point(p);
  flat.add_cell({0, 2, 1});
  EXPECT_EQ(orient_cells_counter_clockwise(flat), 0);
}

// Cells up to max_nodes are kept, larger ones become triangles covering the same area; regions
// and every field's values follow their cell, boundary, points and metadata are copied.
TEST(CellSplit, SplittingKeepsSmallCellsAndCopiesRegionsAndFields) {
  std::mt19937 rng(3);
  std::vector<bool> clockwise;
  MeshData d;
  d.mesh = random_polygons(rng, 40, clockwise);
  orient_cells_counter_clockwise(d.mesh);
  for (Index c = 0; c < d.mesh.num_cells(); ++c) d.mesh.cell_region[c] = static_cast<Region>(c % kNumRegions);
  d.mesh.markers = {"wall"};
  d.mesh.add_boundary_edge(0, 1, 0);
  CellField f{"id2", 2, {}};
  for (Index c = 0; c < d.mesh.num_cells(); ++c) f.values.insert(f.values.end(), {double(c), -double(c)});
  d.fields.push_back(f);
  d.metadata = {{"case", "stars"}};

  const MeshData out = split_cells_larger_than(d, 4);
  EXPECT_EQ(out.mesh.points, d.mesh.points);
  ASSERT_EQ(out.mesh.boundary.size(), 1u);
  EXPECT_EQ(out.metadata, d.metadata);
  ASSERT_EQ(out.fields.size(), 1u);
  ASSERT_EQ(out.fields[0].values.size(), 2u * static_cast<std::size_t>(out.mesh.num_cells()));
  std::vector<double> area(static_cast<std::size_t>(d.mesh.num_cells()), 0.0);
  std::vector<int> pieces(area.size(), 0);
  for (Index c = 0; c < out.mesh.num_cells(); ++c) {
    const auto parent = static_cast<Index>(out.fields[0].values[2 * c]);
    EXPECT_EQ(out.fields[0].values[2 * c + 1], -double(parent));
    EXPECT_EQ(out.mesh.cell_region[c], d.mesh.cell_region[parent]);
    EXPECT_GT(cell_area(out.mesh, c), 0.0);
    area[parent] += cell_area(out.mesh, c);
    ++pieces[parent];
    EXPECT_LE(out.mesh.cell_size(c), 4);
  }
  for (Index c = 0; c < d.mesh.num_cells(); ++c) {
    const int n = d.mesh.cell_size(c);
    EXPECT_EQ(pieces[c], n <= 4 ? 1 : n - 2) << c;
    EXPECT_NEAR(area[c], cell_area(d.mesh, c), 1e-13) << c;
  }
}
