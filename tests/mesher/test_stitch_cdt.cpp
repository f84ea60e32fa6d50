// The stitch's constrained Delaunay triangulation and its front-preserving refinement
// (stitch_cdt.cpp, front_refiner.hpp), through their plain-array interface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "hymesh/predicates.hpp"
#include "stitch/stitch_cdt.hpp"

using namespace hymesh;
using namespace hymesh::detail;

namespace {

using Triangles = std::vector<std::array<Index, 3>>;

struct Gap {
  std::vector<Vec2> points;
  std::vector<std::vector<Index>> loops;
  double area = 0.0;
};

// The boundary of the box [lo, hi] with points every `step`; counter-clockwise (the gap inside)
// or clockwise (a hole: the gap outside).
void add_box(Gap& g, Vec2 lo, Vec2 hi, double step, bool counter_clockwise) {
  std::vector<Index> loop;
  const Vec2 c[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  for (int s = 0; s < 4; ++s) {
    const Vec2 a = c[s], b = c[(s + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::round(norm(b - a) / step)));
    for (int k = 0; k < n; ++k) {
      loop.push_back(static_cast<Index>(g.points.size()));
      g.points.push_back(a + (static_cast<double>(k) / n) * (b - a));
    }
  }
  if (!counter_clockwise) std::reverse(loop.begin(), loop.end());
  g.loops.push_back(loop);
  g.area += (counter_clockwise ? 1.0 : -1.0) * (hi.x - lo.x) * (hi.y - lo.y);
}

// A 4 x 4 box around a thin 1 x 0.1 hole given by its corners only: the plain triangulation has
// slivers at the hole's ends.
Gap box_with_slot() {
  Gap g;
  add_box(g, {0, 0}, {4, 4}, 0.5, true);
  add_box(g, {1.5, 1.95}, {2.5, 2.05}, 10.0, false);
  return g;
}

Vec2 at(const Gap& g, const CdtOutput& out, Index id) {
  const auto n = static_cast<Index>(g.points.size());
  return id < n ? g.points[id] : out.steiner[id - n];
}

double smallest_angle_deg(Vec2 a, Vec2 b, Vec2 c) {
  const auto angle = [](Vec2 p, Vec2 q, Vec2 r) {
    const Vec2 u = q - p, v = r - p;
    return std::atan2(std::fabs(cross(u, v)), dot(u, v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)}) * 180.0 / std::numbers::pi;
}

// The output tiles the gap: every triangle counter-clockwise, total area the gap's, every front
// edge a side of exactly one triangle that has the gap (itself) on the edge's left, and every
// Steiner point strictly inside the gap.
void expect_tiles_the_gap(const Gap& g, const CdtOutput& out) {
  std::map<std::pair<Index, Index>, int> directed;
  double area = 0.0;
  for (const auto& t : out.triangles) {
    const Vec2 a = at(g, out, t[0]), b = at(g, out, t[1]), c = at(g, out, t[2]);
    EXPECT_EQ(orient2d(a, b, c), 1);
    area += 0.5 * cross(b - a, c - a);
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  EXPECT_NEAR(area, g.area, 1e-12 * g.area);
  for (const auto& loop : g.loops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::pair<Index, Index> e{loop[i], loop[(i + 1) % loop.size()]};
      const std::pair<Index, Index> back{e.second, e.first};
      EXPECT_EQ(directed.count(e), 1u) << "front edge " << e.first << "-" << e.second;
      EXPECT_EQ(directed.count(back), 0u) << "front edge " << e.first << "-" << e.second;
    }
  // No edge twice in one direction: the triangles do not overlap.
  for (const auto& [e, count] : directed) EXPECT_EQ(count, 1) << e.first << "-" << e.second;
}

CdtRefinement refinement() {
  CdtRefinement r;
  r.max_steiner = 100000;
  return r;
}

}  // namespace

// Delaunay: no point lies inside any triangle's circumcircle (jittered points: no four
// cocircular), every triangle counter-clockwise, every point used, and Euler's count 2n - h - 2
// with h the hull's edges.
TEST(StitchCdt, DelaunayTrianglesHaveEmptyCircumcircles) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<Vec2> p;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) p.push_back({i + jitter(rng), j + jitter(rng)});
  const Triangles tri = delaunay_triangles(p);
  std::map<std::pair<Index, Index>, int> edges;
  std::vector<int> used(p.size(), 0);
  for (const auto& t : tri) {
    const Vec2 a = p[t[0]], b = p[t[1]], c = p[t[2]];
    ASSERT_EQ(orient2d(a, b, c), 1);
    for (int k = 0; k < 3; ++k) {
      ++used[t[k]];
      ++edges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
    }
    for (std::size_t q = 0; q < p.size(); ++q) {
      if (static_cast<Index>(q) == t[0] || static_cast<Index>(q) == t[1] || static_cast<Index>(q) == t[2]) continue;
      const Vec2 da = a - p[q], db = b - p[q], dc = c - p[q];
      const double det = dot(da, da) * cross(db, dc) - dot(db, db) * cross(da, dc) + dot(dc, dc) * cross(da, db);
      EXPECT_LE(det, 1e-9) << "point " << q << " inside the circumcircle";
    }
  }
  for (int u : used) EXPECT_GT(u, 0);
  int hull = 0;
  for (const auto& [e, count] : edges) hull += count == 1;
  EXPECT_EQ(static_cast<int>(tri.size()), 2 * static_cast<int>(p.size()) - hull - 2);
}

// Without Steiner points: the front points only, V + 2H - 2 triangles for V front points and H
// holes, tiling the gap.
TEST(StitchCdt, PlainTriangulationTilesTheGap) {
  Gap g;
  add_box(g, {0, 0}, {4, 4}, 0.5, true);
  add_box(g, {1.5, 1.5}, {2.5, 2.5}, 0.25, false);
  CdtRefinement r = refinement();
  r.steiner = false;
  const CdtOutput out = triangulate_gap(g.points, g.loops, r);
  EXPECT_TRUE(out.steiner.empty());
  EXPECT_EQ(out.triangles.size(), g.points.size() + 2 * 1 - 2);
  expect_tiles_the_gap(g, out);
}

// With refinement every triangle reaches the target angle, no front edge is split, and the
// Steiner points stay inside the gap.
TEST(StitchCdt, RefinementReachesTheTargetWithoutSplittingFronts) {
  const Gap g = box_with_slot();
  CdtRefinement plain = refinement();
  plain.steiner = false;
  double worst_plain = 180.0;
  const CdtOutput before = triangulate_gap(g.points, g.loops, plain);
  for (const auto& t : before.triangles)
    worst_plain = std::min(worst_plain, smallest_angle_deg(g.points[t[0]], g.points[t[1]], g.points[t[2]]));
  ASSERT_LT(worst_plain, 10.0) << "the plain triangulation needs no refinement: the test shows nothing";

  const CdtOutput out = triangulate_gap(g.points, g.loops, refinement());
  EXPECT_FALSE(out.hit_cap);
  EXPECT_FALSE(out.steiner.empty());
  expect_tiles_the_gap(g, out);
  for (const auto& t : out.triangles)
    EXPECT_GE(smallest_angle_deg(at(g, out, t[0]), at(g, out, t[1]), at(g, out, t[2])), 20.0 - 1e-9);
  for (const Vec2 s : out.steiner) {
    EXPECT_TRUE(s.x > 0.0 && s.x < 4.0 && s.y > 0.0 && s.y < 4.0);
    EXPECT_FALSE(s.x >= 1.5 && s.x <= 2.5 && s.y >= 1.95 && s.y <= 2.05);
  }
}

// The cap on Steiner points stops the refinement and says so; the triangles still tile the gap.
TEST(StitchCdt, TheSteinerCapStopsRefinement) {
  const Gap g = box_with_slot();
  CdtRefinement r = refinement();
  r.max_steiner = 2;
  const CdtOutput out = triangulate_gap(g.points, g.loops, r);
  EXPECT_TRUE(out.hit_cap);
  EXPECT_LE(out.steiner.size(), 2u);
  expect_tiles_the_gap(g, out);
}

// Triangles the caller declares forced by the fronts are not refined: with every triangle
// forced and no size target, the refinement adds nothing.
TEST(StitchCdt, ForcedTrianglesAreLeftAlone) {
  const Gap g = box_with_slot();
  CdtRefinement r = refinement();
  r.size_ratio = 0.0;
  r.forced = [](const std::array<Index, 3>&, const std::array<Vec2, 3>&) { return true; };
  const CdtOutput out = triangulate_gap(g.points, g.loops, r);
  EXPECT_TRUE(out.steiner.empty());
  expect_tiles_the_gap(g, out);
  r.forced = nullptr;
  EXPECT_FALSE(triangulate_gap(g.points, g.loops, r).steiner.empty());
}
