// Pairs of mesh edges that meet other than at a shared node (find_crossing_edges,
// crossing_edges.cpp): crossings, T-junctions and overlaps, counted exactly on any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <omp.h>
#include <random>
#include <vector>

#include "hymesh/predicates.hpp"
#include "hymesh/validity.hpp"

using namespace hymesh;

TEST(CrossingEdges, CountedExactly) {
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

TEST(CrossingEdges, TouchingAndOverlap) {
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

TEST(CrossingEdges, OnATangledGradedGrid) {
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

TEST(CrossingEdges, AgreeWithAllPairsForAnyThreadCount) {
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
