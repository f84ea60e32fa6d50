// Stage 1 of the viscous layers (viscous_normals.cpp): one stack per wall point along the
// bisector normal, fans at sharp convex corners, blended normals near concave ones.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "viscous/viscous_detail.hpp"
#include "viscous_cases.hpp"

using namespace hymesh;
using namespace hymesh::viscous_detail;

namespace {

// The unit normals of the two segments at point i of `loop`, pointing into the domain (left).
std::pair<Vec2, Vec2> domain_normals(const Loop& loop, Index i) {
  const Index n = num_segments(loop);
  const Vec2 prev = loop.points[(i + n - 1) % n], p = loop.points[i], next = loop.points[(i + 1) % n];
  return {normalized(perp(p - prev)), normalized(perp(next - p))};
}

}  // namespace

// On a circle every stack stands on its own point, its direction a unit vector pointing away
// from the centre (into the flow), along the radius to the bisector's accuracy.
TEST(ViscousNormals, CircleNormalsAreUnitAndOutward) {
  Geometry g;
  g.loops.push_back(viscous_cases::body_loop("circle", viscous_cases::circle({2.0, -1.0}, 0.5, 64), 1e-3,
                                             g.marker_id("wall")));
  g = viscous_cases::finish(std::move(g));
  const Plan plan = plan_stacks(g, ViscousOptions{});
  ASSERT_EQ(plan.num_stacks(), 64);
  EXPECT_EQ(plan.stats.fan_corners, 0);
  EXPECT_EQ(plan.num_wall_nodes, 64);
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    EXPECT_EQ(plan.wall_node[s], s);
    EXPECT_EQ(plan.base[s], g.loops[1].points[plan.loop_point[s]]);
    EXPECT_NEAR(norm(plan.dir[s]), 1.0, 1e-15);
    const Vec2 radial = normalized(plan.base[s] - Vec2{2.0, -1.0});
    EXPECT_NEAR(dot(plan.dir[s], radial), 1.0, 1e-12) << s;
    // The surface spacing is the mean of the two segments at the point: 2 r sin(pi / n).
    EXPECT_NEAR(plan.spacing[s], 2.0 * 0.5 * std::sin(std::numbers::pi / 64), 1e-14);
    EXPECT_FALSE(plan.fan_strip[s]);
    EXPECT_EQ(plan.strip_segment[s], plan.loop_point[s]);
  }
}

// At each sharp convex tip of a star a fan of stacks shares the wall node, its directions turning
// from one segment's normal to the other's in steps of at most fan_max_angle_deg; between fan
// neighbours the strips are fan strips. Without fans every point has one stack.
TEST(ViscousNormals, SharpConvexCornersGetFans) {
  const Geometry g = viscous_cases::star(5, 0.4, 6, 1e-3);
  ViscousOptions o;
  const Plan plan = plan_stacks(g, o);
  EXPECT_EQ(plan.stats.fan_corners, 5);
  const Loop& star = g.loops[1];
  int fans = 0;
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    EXPECT_NEAR(norm(plan.dir[s]), 1.0, 1e-15);
    const Index t = plan.next_stack(s);
    if (plan.wall_node[s] != plan.wall_node[t]) continue;
    ++fans;
    EXPECT_TRUE(plan.fan_strip[s]);
    EXPECT_EQ(plan.strip_segment[s], -1);
    EXPECT_TRUE(plan.in_fan[s] && plan.in_fan[t]);
    // Clockwise around the body the loop turns right at a convex tip: the fan turns clockwise.
    const double step = std::atan2(cross(plan.dir[s], plan.dir[t]), dot(plan.dir[s], plan.dir[t]));
    EXPECT_LT(step, 0.0);
    EXPECT_LE(-step, o.fan_max_angle_deg * std::numbers::pi / 180.0 + 1e-12);
  }
  EXPECT_GT(fans, 5);
  // The fan's first and last normals are the two segments' normals.
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    if (!plan.in_fan[s] || plan.in_fan[plan.prev_stack(s)]) continue;
    const auto [in, out] = domain_normals(star, plan.loop_point[s]);
    EXPECT_NEAR(dot(plan.dir[s], in), 1.0, 1e-12);
    Index last = s;
    while (plan.in_fan[plan.next_stack(last)] && plan.wall_node[plan.next_stack(last)] == plan.wall_node[s])
      last = plan.next_stack(last);
    EXPECT_NEAR(dot(plan.dir[last], out), 1.0, 1e-12);
  }
  o.fans = false;
  const Plan plain = plan_stacks(g, o);
  EXPECT_EQ(plain.num_stacks(), num_segments(star));
  EXPECT_EQ(plain.stats.fan_corners, 0);
}

// Near the concave notches normals are blended, and every direction still points into the
// domain side of both of its point's segments.
TEST(ViscousNormals, BlendedNormalsStayOnTheDomainSide) {
  const Geometry g = viscous_cases::star(5, 0.4, 6, 1e-3);
  const Plan plan = plan_stacks(g, ViscousOptions{});
  EXPECT_GT(plan.stats.blended_nodes, 0);
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    if (plan.in_fan[s]) continue;
    const auto [in, out] = domain_normals(g.loops[1], plan.loop_point[s]);
    EXPECT_GT(dot(plan.dir[s], in), 0.0) << s;
    EXPECT_GT(dot(plan.dir[s], out), 0.0) << s;
  }
}

// Only layered loops get stacks, and wall node ids run loop after loop in loop order.
TEST(ViscousNormals, WallNodesRunLoopByLoop) {
  Geometry g = viscous_cases::rods(1, 3, 0.3, 1.0, 16, 1e-3);
  g.loops[2].first_height = 0.0;  // the middle rod has no layers
  const Plan plan = plan_stacks(g, ViscousOptions{});
  ASSERT_EQ(plan.bodies.size(), 2u);
  EXPECT_EQ(plan.bodies[0].loop, 1);
  EXPECT_EQ(plan.bodies[1].loop, 3);
  EXPECT_EQ(plan.bodies[1].first_node, 16);
  EXPECT_EQ(plan.num_wall_nodes, 32);
  for (Index s = 0; s < plan.num_stacks(); ++s)
    EXPECT_EQ(plan.wall_node[s], plan.bodies[plan.body[s]].first_node + plan.loop_point[s]);
}
