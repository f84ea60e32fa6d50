// The validity checker: a valid mixed mesh passes, and each defect is found on its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "hymesh/io.hpp"
#include "hymesh/validity.hpp"
#include "hymesh/predicates.hpp"

#include <omp.h>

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

TEST(Validity, CrossingEdgesCountedExactly) {
  // Triangle A and triangle B: one node of B inside A, two of B's edges cross A's hypotenuse.
  Mesh m;
  for (Vec2 p : {Vec2{0, 0}, {4, 0}, {0, 4}, {1.5, 1.5}, {5, 1}, {1, 5}}) m.add_point(p);
  m.add_cell({0, 1, 2});
  m.add_cell({3, 4, 5});
  EXPECT_EQ(count_crossing_edges(m), 2);
  const auto cr = find_crossing_edges(m);
  ASSERT_EQ(cr.pairs.size(), 2u);
  for (const auto& p : cr.pairs) {
    // Every listed pair is A's hypotenuse 1-2 and an edge of B at node 3.
    EXPECT_TRUE((p[0] == 1 && p[1] == 2) || (p[2] == 1 && p[3] == 2));
    EXPECT_TRUE(p[0] == 3 || p[1] == 3 || p[2] == 3 || p[3] == 3);
  }
}

TEST(Validity, CrossingEdgesTouchingAndOverlap) {
  // A node of one cell on an edge of another (T-junction), and a collinear overlap.
  Mesh m;
  for (Vec2 p : {Vec2{0, 0}, {2, 0}, {1, 1}, {1, 0}, {1, -1}}) m.add_point(p);
  m.add_cell({0, 1, 2});      // edge 0-1 along y = 0
  m.add_cell({0, 4, 3});      // edge 3-0 overlaps 0-1 (shares node 0), node 3 on 0-1
  EXPECT_GE(count_crossing_edges(m), 1);
  // The conforming version (node 3 splitting 0-1 in both cells) has no crossings.
  Mesh ok;
  for (Vec2 p : {Vec2{0, 0}, {2, 0}, {1, 1}, {1, 0}, {1, -1}}) ok.add_point(p);
  ok.add_cell({0, 3, 1, 2});
  ok.add_cell({0, 4, 3});
  ok.add_cell({3, 4, 1});
  EXPECT_EQ(count_crossing_edges(ok), 0);
}

TEST(Validity, CrossingEdgesOnTangledGradedGrid) {
  // A strongly graded grid (cell sizes over 6 decades) has no crossings; moving one interior node
  // across its neighbours tangles the cells around it.
  Mesh m;
  const int n = 60;
  std::vector<double> xs{0.0};
  for (int i = 0; i < n; ++i) xs.push_back(xs.back() + 1e-6 * std::pow(1.27, i));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.add_point({xs[i], xs[j]});
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  mark_open_edges(m, "farfield");
  EXPECT_TRUE(check_mesh(m).ok());
  EXPECT_EQ(count_crossing_edges(m), 0);
  Mesh tangled = m;
  tangled.points[id(30, 30)] = m.points[id(32, 31)];  // moved two cells over: a fold
  tangled.points[id(30, 30)].x += 1e-3 * (xs[33] - xs[32]);
  EXPECT_GT(count_crossing_edges(tangled), 0);
  EXPECT_FALSE(check_mesh(tangled).ok());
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

TEST(Validity, CrossingEdgesAgreeWithAllPairsForAnyThreadCount) {
  // A grid with half of its interior nodes jittered by up to a cell: many folds. The
  // hierarchy's self-join must count exactly the pairs an all-pairs test finds, and list the
  // same smallest pairs whatever the thread count.
  Mesh m;
  const int n = 30;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      Vec2 p{static_cast<double>(i), static_cast<double>(j)};
      if (i > 0 && j > 0 && i < n && j < n && (i * 7 + j * 3) % 2 == 0)
        p = p + Vec2{jitter(rng), jitter(rng)};
      m.add_point(p);
    }
  const auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  // All pairs of unique undirected edges, with the rule of find_crossing_edges.
  std::vector<std::array<Index, 2>> edges;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto v = m.cell(c);
    for (std::size_t i = 0; i < v.size(); ++i)
      edges.push_back({std::min(v[i], v[(i + 1) % v.size()]), std::max(v[i], v[(i + 1) % v.size()])});
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Index expected = 0;
  for (std::size_t e = 0; e < edges.size(); ++e)
    for (std::size_t f = e + 1; f < edges.size(); ++f) {
      const auto [a, b] = edges[e];
      const auto [c, d] = edges[f];
      const Vec2 pa = m.points[a], pb = m.points[b], pc = m.points[c], pd = m.points[d];
      Index s = -1, u = -1, w = -1;
      if (a == c) { s = a; u = b; w = d; }
      else if (a == d) { s = a; u = b; w = c; }
      else if (b == c) { s = b; u = a; w = d; }
      else if (b == d) { s = b; u = a; w = c; }
      const bool meet = s >= 0 ? orient2d(m.points[s], m.points[u], m.points[w]) == 0 &&
                                     dot(m.points[u] - m.points[s], m.points[w] - m.points[s]) > 0.0
                               : segments_intersect(pa, pb, pc, pd);
      expected += meet ? 1 : 0;
    }
  ASSERT_GT(expected, 40);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const CrossingReport one = find_crossing_edges(m);
  omp_set_num_threads(2);
  const CrossingReport two = find_crossing_edges(m);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.count, expected);
  EXPECT_EQ(two.count, expected);
  EXPECT_EQ(one.pairs.size(), 20u);
  EXPECT_EQ(one.pairs, two.pairs);
}
