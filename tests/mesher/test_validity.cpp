// The validity checker: a valid mixed mesh passes, and each defect is found on its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hymesh/io.hpp"
#include "hymesh/validity.hpp"


using namespace hymesh;

namespace {

// [0,4] x [0,2]: a 2 x 2 voxel whose right side carries a hanging node (a pentagon), a quad below
// right, two triangles above right. Outer boundary: "farfield" on top, "wall" elsewhere.
//
//   4 ----- 3 ----- 7
//   |       | \  t  |
//   |  pent 2 ----- 6        nodes: 0 (0,0) 1 (2,0) 2 (2,1) 3 (2,2) 4 (0,2)
//   |       | quad  |               5 (4,0) 6 (4,1) 7 (4,2)
//   0 ----- 1 ----- 5
Mesh mixed_mesh() {
  Mesh m;
  for (Vec2 p : {Vec2{0, 0}, {2, 0}, {2, 1}, {2, 2}, {0, 2}, {4, 0}, {4, 1}, {4, 2}}) m.add_point(p);
  m.add_cell({0, 1, 2, 3, 4}, Region::background);
  m.add_cell({1, 5, 6, 2}, Region::viscous);
  m.add_cell({2, 6, 7}, Region::stitch);
  m.add_cell({2, 7, 3}, Region::stitch);
  const int wall = m.marker_id("wall"), far = m.marker_id("farfield");
  m.add_boundary_edge(0, 1, wall);
  m.add_boundary_edge(1, 5, wall);
  m.add_boundary_edge(5, 6, wall);
  m.add_boundary_edge(6, 7, wall);
  m.add_boundary_edge(7, 3, far);
  m.add_boundary_edge(3, 4, far);
  m.add_boundary_edge(4, 0, wall);
  return m;
}

// n x n unit quads with the middle cell removed (n odd): an outer loop and an inner (hole) loop
// that runs clockwise, domain on the left.
Mesh grid_with_hole(int n) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.add_point({double(i), double(j)});
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i == n / 2 && j == n / 2) continue;
      m.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  mark_open_edges(m, "wall");
  return m;
}

Mesh without_cell(const Mesh& m, Index drop) {
  Mesh out;
  out.points = m.points;
  out.markers = m.markers;
  out.boundary = m.boundary;
  for (Index c = 0; c < m.num_cells(); ++c)
    if (c != drop) out.add_cell(m.cell(c), m.cell_region[c]);
  return out;
}

bool mentions(const ValidityReport& r, const std::string& text) {
  return std::any_of(r.problems.begin(), r.problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

}  // namespace

TEST(Validity, ValidMixedMeshPasses) {
  const Mesh m = mixed_mesh();
  const auto r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_TRUE(r.watertight);
  EXPECT_EQ(r.negative_cells, 0);
  EXPECT_EQ(r.problems_total, 0);
  EXPECT_DOUBLE_EQ(r.cell_area, 8.0);
  EXPECT_DOUBLE_EQ(r.boundary_area, 8.0);
  EXPECT_EQ(r.area_relative_error, 0.0);
  EXPECT_EQ(count_crossing_edges(m), 0);
}

TEST(Validity, MeshWithHoleAndClockwiseInnerLoopPasses) {
  const Mesh m = grid_with_hole(5);
  const auto r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_DOUBLE_EQ(r.boundary_area, 24.0);
  EXPECT_EQ(count_crossing_edges(m), 0);
}

TEST(Validity, ClockwiseCell) {
  Mesh m = mixed_mesh();
  // Reverse the quad 1-5-6-2 in place.
  std::reverse(m.cell_nodes.begin() + m.cell_offsets[1], m.cell_nodes.begin() + m.cell_offsets[2]);
  const auto r = check_mesh(m);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.clockwise_cells, 1);
  EXPECT_EQ(r.negative_cells, 1);
  EXPECT_EQ(r.degenerate_cells, 0);
  EXPECT_TRUE(mentions(r, "cell 1 is clockwise")) << r.summary();
}

TEST(Validity, MissingCellLeavesAHole) {
  const Mesh m = without_cell(mixed_mesh(), 2);  // triangle 2-6-7, area 1
  const auto r = check_mesh(m);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.watertight);
  EXPECT_GT(r.open_boundary_edges, 0);
  EXPECT_EQ(r.clockwise_cells, 0);
  EXPECT_EQ(r.negative_cells, 0);
  EXPECT_NEAR(r.area_relative_error, 1.0 / 8.0, 1e-15);
  EXPECT_TRUE(mentions(r, "has no neighbour")) << r.summary();
  EXPECT_TRUE(mentions(r, "belongs to no cell")) << r.summary();
}

TEST(Validity, DuplicatePoints) {
  {
    Mesh m = mixed_mesh();
    m.add_point({2, 1});  // an exact copy of node 2, unused
    const auto r = check_mesh(m);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.duplicate_points, 1);
    EXPECT_EQ(r.near_duplicate_points, 0);
    EXPECT_EQ(r.open_boundary_edges, 0);
    EXPECT_TRUE(mentions(r, "points 2 and 8 coincide")) << r.summary();
  }
  {
    Mesh m = mixed_mesh();
    m.add_point({2.0 + 1e-14, 1.0});  // 1e-14 apart in a box of diagonal ~4.5
    const auto r = check_mesh(m);
    EXPECT_EQ(r.duplicate_points, 1);
    EXPECT_EQ(r.near_duplicate_points, 1);
    EXPECT_TRUE(mentions(r, "near-duplicates")) << r.summary();
  }
  {
    Mesh m = mixed_mesh();
    m.add_point({2.0 + 1e-9, 1.0});  // far above the tolerance: fine
    EXPECT_EQ(check_mesh(m).duplicate_points, 0);
  }
}

TEST(Validity, EdgeUsedByThreeCells) {
  Mesh m = mixed_mesh();
  const Index p = m.add_point({3, 0.5});  // inside the quad
  m.add_cell({2, 6, p}, Region::stitch);   // a third cell on the edge 2-6
  const auto r = check_mesh(m);
  EXPECT_FALSE(r.ok());
  EXPECT_GE(r.nonmanifold_edges, 1);
  EXPECT_TRUE(mentions(r, "is used by 3 cells")) << r.summary();
}

TEST(Validity, UnmarkedBoundaryEdge) {
  Mesh m = mixed_mesh();
  m.boundary.erase(m.boundary.begin() + 2);  // 5 -> 6
  const auto r = check_mesh(m);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.watertight);
  // The cell edge without a marker, and the two loop ends left open (nodes 5 and 6).
  EXPECT_EQ(r.open_boundary_edges, 3);
  EXPECT_TRUE(mentions(r, "edge 5->6 of cell 1 has no neighbour")) << r.summary();
  EXPECT_TRUE(mentions(r, "not closed")) << r.summary();
}

TEST(Validity, BoundaryEdgeAgainstTheDomain) {
  Mesh m = mixed_mesh();
  std::swap(m.boundary[0].a, m.boundary[0].b);  // 1 -> 0: domain on its right
  const auto r = check_mesh(m);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(mentions(r, "runs against cell 0")) << r.summary();
}

TEST(Validity, BowTieAndDegenerateCells) {
  {
    Mesh m = mixed_mesh();
    // Swap two nodes of the quad: 1-5-2-6 crosses itself.
    auto* q = m.cell_nodes.data() + m.cell_offsets[1];
    std::swap(q[2], q[3]);
    const auto r = check_mesh(m);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.degenerate_cells, 1);
    EXPECT_TRUE(mentions(r, "bow-tie")) << r.summary();
  }
  {
    Mesh m;
    for (Vec2 p : {Vec2{0, 0}, {1, 0}, {2, 0}}) m.add_point(p);
    m.add_cell({0, 1, 2});  // collinear
    const auto r = check_mesh(m);
    EXPECT_EQ(r.degenerate_cells, 1);
    EXPECT_FALSE(r.ok());
  }
  {
    Mesh m = mixed_mesh();
    m.add_cell({0, 1, 0}, Region::background);  // repeated node
    EXPECT_GE(check_mesh(m).degenerate_cells, 1);
  }
}

TEST(Validity, MalformedArraysAreReportedNotCrashed) {
  {
    Mesh m = mixed_mesh();
    m.cell_nodes[0] = 99;  // node out of range
    const auto r = check_mesh(m);
    EXPECT_GE(r.structure_errors, 1);
    EXPECT_FALSE(r.ok());
  }
  {
    Mesh m = mixed_mesh();
    m.boundary[0].marker = 7;
    EXPECT_GE(check_mesh(m).structure_errors, 1);
  }
  {
    Mesh m = mixed_mesh();
    m.points[3].x = std::nan("");
    EXPECT_FALSE(check_mesh(m).ok());
  }
  {
    const Mesh empty;
    const auto r = check_mesh(empty);
    EXPECT_FALSE(r.ok());
    EXPECT_FALSE(r.watertight);
  }
}

TEST(Validity, ProblemListIsCapped) {
  Mesh m = grid_with_hole(21);
  m.boundary.clear();  // every boundary edge unmarked
  const auto r = check_mesh(m);
  EXPECT_GT(r.problems_total, 40);
  EXPECT_LE(r.problems.size(), 20u);
  EXPECT_NE(r.summary().find("more problems"), std::string::npos);
}

TEST(Validity, SU2NacaMeshIsValid) {
  const MeshData d = read_su2(std::string(HYMESH_TEST_DATA) + "/mesh_NACA0012_inv.su2");
  const auto r = check_mesh(d.mesh);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(d.mesh.num_cells(), 10216);
  // The far field is a 50-gon of radius 20 about (0.5, 0); the airfoil (area about 0.082) is cut
  // out: the enclosed area lies between the two.
  const double polygon = 0.5 * 50 * 400 * std::sin(2 * M_PI / 50);
  EXPECT_LT(r.boundary_area, polygon);
  EXPECT_GT(r.boundary_area, polygon - 0.1);
  EXPECT_EQ(count_crossing_edges(d.mesh), 0);
}
