// Stages 4 and 5 of the viscous layers (viscous_cells.cpp): how many layers of cells each strip
// allows, layer counts without orphan nodes, skew splitting and the final mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "hymesh/predicates.hpp"
#include "viscous/viscous_detail.hpp"
#include "viscous_cases.hpp"

using namespace hymesh;
using namespace hymesh::viscous_detail;

namespace {

double angle_deg(Vec2 u, Vec2 v, Vec2 w) {
  const Vec2 a = u - v, b = w - v;
  return std::atan2(std::fabs(cross(a, b)), dot(a, b)) * 180.0 / std::numbers::pi;
}

// Convex, counter-clockwise, every angle within the options' bounds.
template <std::size_t N>
bool acceptable(const std::array<Vec2, N>& p, const ViscousOptions& o) {
  for (std::size_t i = 0; i < N; ++i) {
    const Vec2 u = p[(i + N - 1) % N], v = p[i], w = p[(i + 1) % N];
    if (orient2d(u, v, w) <= 0) return false;
    const double a = angle_deg(u, v, w);
    if (a < o.min_cell_angle_deg || a > o.max_cell_angle_deg) return false;
  }
  return true;
}

// The star's stages up to the cell caps (as extrude_layers runs them).
Plan capped(const Geometry& g, const ViscousOptions& o) {
  Plan plan = plan_stacks(g, o);
  choose_heights(plan, o);
  reduce_by_test_vectors(plan, g, geometry_segment_tree(g), o);
  cap_strips_by_cells(plan, o);
  return plan;
}

}  // namespace

// A strip's cap is the first layer whose cell is not acceptable (fans: the first cell is the
// triangle at the corner): every cell below it passes, the one at it fails.
TEST(ViscousCells, StripCapsStopAtTheFirstBadCell) {
  const Geometry g = viscous_cases::star(5, 0.4, 6, 1e-3);
  ViscousOptions o;
  o.fans = false;  // sharp tips without fans: strips that fan out over the tip end early
  const Plan plan = capped(g, o);
  int truncated = 0;
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    const Index t = plan.next_stack(s);
    const int most = std::min(plan.wanted[s], plan.wanted[t]);
    const auto quad = [&](int k) {
      return std::array<Vec2, 4>{plan.node_at(s, k), plan.node_at(t, k), plan.node_at(t, k + 1), plan.node_at(s, k + 1)};
    };
    ASSERT_LE(plan.strip_cap[s], most);
    for (int k = 0; k < plan.strip_cap[s]; ++k) EXPECT_TRUE(acceptable(quad(k), o)) << s << " " << k;
    if (plan.strip_cap[s] < most) {
      ++truncated;
      EXPECT_FALSE(acceptable(quad(plan.strip_cap[s]), o)) << s;
    }
  }
  EXPECT_GT(truncated, 0);
  EXPECT_EQ(plan.stats.strips_truncated, truncated);
}

// Settled counts: a strip has no more layers than its two stacks want and its cells allow,
// neighbouring strips differ by at most the grading step, and a stack is as tall as its taller
// strip, so that every stack node belongs to a cell.
TEST(ViscousCells, SettledLayersLeaveNoOrphanNodes) {
  const Geometry g = viscous_cases::star(5, 0.4, 6, 1e-3);
  ViscousOptions o;
  o.fans = false;  // a fan may empty its strips below the grading (settle), not tested here
  Plan plan = capped(g, o);
  settle(plan);
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    const Index t = plan.next_stack(s), r = plan.prev_stack(s);
    EXPECT_LE(plan.strip_layers[s], std::min({plan.wanted[s], plan.wanted[t], plan.strip_cap[s]}));
    EXPECT_LE(std::abs(plan.strip_layers[s] - plan.strip_layers[t]), o.max_layer_step) << s;
    EXPECT_EQ(plan.stack_layers[s], std::max(plan.strip_layers[s], plan.strip_layers[r])) << s;
  }

  resolve_front_conflicts(plan, g, geometry_segment_tree(g), o);
  const ViscousResult r = build_result(plan, g, o);
  // Wall nodes come first and stay even where no strip has a layer (the sharp tips); every node
  // above the wall is a corner of some cell.
  std::vector<int> uses(static_cast<std::size_t>(r.layers.num_points()), 0);
  for (Index v : r.layers.cell_nodes) ++uses[v];
  ASSERT_GT(r.layers.num_points(), plan.num_wall_nodes);
  for (Index v = plan.num_wall_nodes; v < r.layers.num_points(); ++v) EXPECT_GT(uses[v], 0) << "orphan node " << v;
}

// The final cells: counter-clockwise, convex, within the angle bounds, quads and triangles only,
// all tagged viscous; each stack's nodes climb its normal.
TEST(ViscousCells, TheMeshCellsAreAcceptable) {
  const Geometry g = viscous_cases::star(5, 0.4, 6, 1e-3);
  ViscousOptions o;
  o.skew_split = true;
  const ViscousResult r = extrude_layers(g, o);
  const Mesh& m = r.layers;
  ASSERT_GT(m.num_cells(), 0);
  EXPECT_EQ(r.stats.quads + r.stats.triangles, m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c) {
    EXPECT_EQ(m.cell_region[c], Region::viscous);
    const auto nodes = m.cell(c);
    if (nodes.size() == 4) {
      EXPECT_TRUE(acceptable(std::array<Vec2, 4>{m.points[nodes[0]], m.points[nodes[1]], m.points[nodes[2]],
                                                 m.points[nodes[3]]},
                             o))
          << "quad " << c;
    } else {
      ASSERT_EQ(nodes.size(), 3u);
      EXPECT_TRUE(acceptable(std::array<Vec2, 3>{m.points[nodes[0]], m.points[nodes[1]], m.points[nodes[2]]}, o))
          << "triangle " << c;
    }
  }
  for (Index s = 0; s + 1 < static_cast<Index>(r.stack_offsets.size()); ++s) {
    const Index b = r.stack_offsets[s], e = r.stack_offsets[s + 1];
    for (Index k = b + 2; k < e; ++k) {
      const Vec2 d0 = m.points[r.stack_nodes[b + 1]] - m.points[r.stack_nodes[b]];
      const Vec2 dk = m.points[r.stack_nodes[k]] - m.points[r.stack_nodes[k - 1]];
      EXPECT_GT(dot(d0, dk), 0.0);
      EXPECT_NEAR(cross(normalized(d0), normalized(dk)), 0.0, 1e-9);
    }
  }
}

// Skew splitting cuts a quad along the diagonal through its widest corner when that lowers the
// largest angle; a square, or any quad with splitting off, is kept.
TEST(ViscousCells, SkewSplitTakesTheDiagonalThroughTheWidestCorner) {
  ViscousOptions o;
  o.skew_split = true;
  const std::array<Vec2, 4> square{Vec2{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(skew_split_corner(square, o), -1);
  // A parallelogram leaning right: 153 degrees at corners 1 and 3.
  const std::array<Vec2, 4> lean{Vec2{0, 0}, {1, 0}, {3, 1}, {2, 1}};
  const int i = skew_split_corner(lean, o);
  ASSERT_TRUE(i == 1 || i == 3) << i;
  EXPECT_GT(angle_deg(lean[(i + 3) % 4], lean[i], lean[(i + 1) % 4]), 150.0);
  o.skew_split = false;
  EXPECT_EQ(skew_split_corner(lean, o), -1);
  // Clockwise: not a cell to split.
  o.skew_split = true;
  const std::array<Vec2, 4> reversed{lean[3], lean[2], lean[1], lean[0]};
  EXPECT_EQ(skew_split_corner(reversed, o), -1);
}
