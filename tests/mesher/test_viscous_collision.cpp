// Stage 3 of the viscous layers (viscous_collision.cpp): test vectors against the geometry, then
// exact checks of the outer fronts until none touches another.
#include <gtest/gtest.h>

#include <vector>

#include "hymesh/predicates.hpp"
#include "viscous/viscous_detail.hpp"
#include "viscous_cases.hpp"

using namespace hymesh;
using namespace hymesh::viscous_detail;

namespace {

// A rectangle [x0, x1] x [y0, y1] with points every `step`, counter-clockwise.
std::vector<Vec2> rectangle(double x0, double x1, double y0, double y1, double step) {
  std::vector<Vec2> p;
  const auto side = [&](Vec2 a, Vec2 b) {
    const int n = static_cast<int>(std::round(norm(b - a) / step));
    for (int k = 0; k < n; ++k) p.push_back(a + (static_cast<double>(k) / n) * (b - a));
  };
  side({x0, y0}, {x1, y0});
  side({x1, y0}, {x1, y1});
  side({x1, y1}, {x0, y1});
  side({x0, y1}, {x0, y0});
  return p;
}

// Two plates 0.05 apart: the aspect-ratio rule alone wants stacks about 0.2 high on the faces
// that look at each other, so their layers would cross in the channel.
constexpr double kGap = 0.05;
Geometry channel() {
  Geometry g;
  const int wall = g.marker_id("wall");
  g.loops.push_back(viscous_cases::body_loop("lower", rectangle(0.0, 1.0, -0.2, 0.0, 0.05), 1e-3, wall));
  g.loops.push_back(viscous_cases::body_loop("upper", rectangle(0.0, 1.0, kGap, kGap + 0.2, 0.05), 1e-3, wall));
  return viscous_cases::finish(std::move(g));
}

struct Polyline {
  std::vector<Vec2> points;  // closed
};

Polyline front_of(const Plan& plan, Index b) {
  Polyline f;
  for (const FrontNode& n : walk_front(plan, b)) f.points.push_back(plan.node_at(n.stack, n.level));
  return f;
}

// Pairs of edges, one of each polyline, that share a point.
int touching_pairs(const Polyline& a, const Polyline& b) {
  int count = 0;
  const std::size_t na = a.points.size(), nb = b.points.size();
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j)
      count += segments_intersect(a.points[i], a.points[(i + 1) % na], b.points[j], b.points[(j + 1) % nb]);
  return count;
}

Polyline loop_of(const Geometry& g, Index l) { return {g.loops[l].points}; }

// The stages of extrude_layers up to the aspect-ratio heights.
Plan planned(const Geometry& g, const ViscousOptions& o) {
  Plan plan = plan_stacks(g, o);
  choose_heights(plan, o);
  return plan;
}

}  // namespace

TEST(ViscousCollision, TheTreeHoldsEverySegmentOfEveryLoop) {
  const Geometry g = channel();
  Index segments = 0;
  for (const Loop& l : g.loops) segments += num_segments(l);
  EXPECT_EQ(geometry_segment_tree(g).size(), segments);
}

// In the narrow channel the wanted stacks cross the opposite plate; the test vectors shorten
// exactly those until a vector test_vector_factor times the stack's height is clear of every
// other segment.
TEST(ViscousCollision, TestVectorsShortenTheStacksThatReachTheOtherBody) {
  const Geometry g = channel();
  const ViscousOptions o;
  Plan plan = planned(g, o);
  const auto reaches_another_loop = [&](Index s, double length) {
    const Vec2 tip = plan.base[s] + length * plan.dir[s];
    const Index own = plan.bodies[plan.body[s]].loop;
    for (Index l = 0; l < static_cast<Index>(g.loops.size()); ++l)
      if (l != own && touching_pairs(Polyline{{plan.base[s], tip}}, loop_of(g, l)) > 0) return true;
    return false;
  };
  int crossing = 0;
  for (Index s = 0; s < plan.num_stacks(); ++s) crossing += reaches_another_loop(s, plan.height(s, plan.wanted[s]));
  ASSERT_GT(crossing, 0) << "the channel is not narrow enough to test anything";

  const SegmentTree tree = geometry_segment_tree(g);
  reduce_by_test_vectors(plan, g, tree, o);
  EXPECT_GE(plan.stats.reduced_by_geometry, crossing);
  for (Index s = 0; s < plan.num_stacks(); ++s)
    EXPECT_FALSE(reaches_another_loop(s, o.test_vector_factor * plan.height(s, plan.wanted[s]))) << s;
}

// After the front checks no front touches the other body's front or the other plate, and the
// stacks standing on the channel's walls (corners excepted: their fans point out of it) fit in
// it with room to spare.
TEST(ViscousCollision, FrontsInTheChannelEndApart) {
  const Geometry g = channel();
  const ViscousOptions o;
  Plan plan = planned(g, o);
  const SegmentTree tree = geometry_segment_tree(g);
  reduce_by_test_vectors(plan, g, tree, o);
  cap_strips_by_cells(plan, o);
  resolve_front_conflicts(plan, g, tree, o);
  ASSERT_EQ(plan.bodies.size(), 2u);
  const Polyline lower = front_of(plan, 0), upper = front_of(plan, 1);
  EXPECT_EQ(touching_pairs(lower, upper), 0);
  EXPECT_EQ(touching_pairs(lower, loop_of(g, plan.bodies[1].loop)), 0);
  EXPECT_EQ(touching_pairs(upper, loop_of(g, plan.bodies[0].loop)), 0);
  EXPECT_GT(plan.stats.front_iterations, 0);
  double in_channel = 0.0;
  for (Index s = 0; s < plan.num_stacks(); ++s)
    if ((plan.base[s].y == 0.0 || plan.base[s].y == kGap) && plan.base[s].x > 0.0 && plan.base[s].x < 1.0)
      in_channel = std::max(in_channel, plan.height(s, plan.stack_layers[s]));
  EXPECT_GT(in_channel, 0.0);  // the channel still has layers
  EXPECT_LT(in_channel, 0.5 * kGap);
}

// The same two plates far apart: nothing is reduced.
TEST(ViscousCollision, BodiesFarApartAreLeftAlone) {
  Geometry g;
  const int wall = g.marker_id("wall");
  g.loops.push_back(viscous_cases::body_loop("lower", rectangle(0.0, 1.0, -0.2, 0.0, 0.05), 1e-3, wall));
  g.loops.push_back(viscous_cases::body_loop("upper", rectangle(0.0, 1.0, 5.0, 5.2, 0.05), 1e-3, wall));
  g = viscous_cases::finish(std::move(g));
  const ViscousOptions o;
  Plan plan = planned(g, o);
  const std::vector<int> wanted = plan.wanted;
  const SegmentTree tree = geometry_segment_tree(g);
  reduce_by_test_vectors(plan, g, tree, o);
  EXPECT_EQ(plan.stats.reduced_by_geometry, 0);
  EXPECT_EQ(plan.wanted, wanted);
}
