// Stage 2 of the viscous layers (viscous_stack.cpp): geometric layer heights up to near unit
// aspect ratio, graded between neighbours, capped where neighbouring normals converge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "viscous/viscous_detail.hpp"
#include "viscous_cases.hpp"

using namespace hymesh;
using namespace hymesh::viscous_detail;

namespace {

// A circle of radius 1 whose upper half has 8 times the points of its lower half: the
// aspect-ratio heights jump where the spacing does.
Geometry uneven_circle(double h0, double growth) {
  std::vector<Vec2> pts;
  for (int i = 0; i < 128; ++i) {
    const double t = std::numbers::pi * i / 128;
    pts.push_back({std::cos(t), std::sin(t)});
  }
  for (int i = 0; i < 16; ++i) {
    const double t = std::numbers::pi * (1.0 + i / 16.0);
    pts.push_back({std::cos(t), std::sin(t)});
  }
  Geometry g;
  g.loops.push_back(viscous_cases::body_loop("circle", std::move(pts), h0, g.marker_id("wall"), growth));
  return viscous_cases::finish(std::move(g));
}

double layer(const Plan& plan, Index s, int k) { return plan.height(s, k) - plan.height(s, k - 1); }

}  // namespace

// Layer k is h0 (1 + r)^(k - 1): each one r times thicker than the one below (eq. 5.1).
TEST(ViscousStack, HeightsGrowGeometrically) {
  const Geometry g = uneven_circle(1e-4, 0.25);
  const Plan plan = plan_stacks(g, ViscousOptions{});
  for (Index s = 0; s < plan.num_stacks(); s += 7) {
    EXPECT_EQ(plan.height(s, 0), 0.0);
    EXPECT_NEAR(layer(plan, s, 1), 1e-4, 1e-19);
    for (int k = 2; k <= plan.max_layers; ++k)
      EXPECT_NEAR(layer(plan, s, k) / layer(plan, s, k - 1), 1.25, 1e-9) << s << " " << k;
    // Total height h0 ((1 + r)^k - 1) / r.
    EXPECT_NEAR(plan.height(s, 10), 1e-4 * (std::pow(1.25, 10) - 1.0) / 0.25, 1e-15);
  }
}

// Without grading, a stack stops at its first layer at least spacing / (1 + tolerance) thick.
TEST(ViscousStack, AspectRatioRuleStopsAtTheFirstNearUnitLayer) {
  const Geometry g = uneven_circle(1e-4, 0.2);
  ViscousOptions o;
  o.max_layer_step = -1;
  Plan plan = plan_stacks(g, o);
  choose_heights(plan, o);
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    const int n = plan.aspect_layers[s];
    const double target = plan.spacing[s] / (1.0 + o.aspect_tolerance);
    ASSERT_GE(n, 1);
    ASSERT_LT(n, plan.layer_cap[s]);
    EXPECT_GE(layer(plan, s, n), target) << s;
    if (n > 1) {
      EXPECT_LT(layer(plan, s, n - 1), target) << s;
    }
  }
  // The coarse half's stacks are taller than the fine half's.
  const auto by_spacing = [&](Index a, Index b) { return plan.spacing[a] < plan.spacing[b]; };
  std::vector<Index> order(static_cast<std::size_t>(plan.num_stacks()));
  for (Index s = 0; s < plan.num_stacks(); ++s) order[s] = s;
  const auto [finest, coarsest] = std::minmax_element(order.begin(), order.end(), by_spacing);
  EXPECT_GT(plan.aspect_layers[*coarsest], plan.aspect_layers[*finest] + 5);
}

// With grading, neighbours differ by at most max_layer_step layers, no stack is a notch below
// both neighbours, and grading only ever lowers what the rule raised past the step.
TEST(ViscousStack, GradingLimitsTheStepBetweenNeighbours) {
  const Geometry g = uneven_circle(1e-4, 0.2);
  ViscousOptions o;
  o.max_layer_step = 2;
  Plan plan = plan_stacks(g, o);
  choose_heights(plan, o);
  const Index ns = plan.num_stacks();
  int changed = 0;
  for (Index s = 0; s < ns; ++s) {
    const int n = plan.aspect_layers[s], next = plan.aspect_layers[plan.next_stack(s)],
              prev = plan.aspect_layers[plan.prev_stack(s)];
    EXPECT_LE(std::abs(n - next), 2) << s;
    EXPECT_FALSE(n < prev && n < next) << s;
    changed += n != plan.raw_aspect_layers[s];
  }
  EXPECT_GT(changed, 0);  // the jump in spacing needed grading
}

// Where neighbouring normals converge (a concave notch), both stacks stop at half the distance
// to where their rays cross.
TEST(ViscousStack, ConvergingNormalsCapTheStacks) {
  const Geometry g = viscous_cases::star(5, 0.4, 6, 1e-3);
  const ViscousOptions o;
  Plan plan = plan_stacks(g, o);
  choose_heights(plan, o);
  int capped = 0;
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    EXPECT_LE(plan.wanted[s], plan.aspect_layers[s]);
    if (plan.fan_strip[s]) continue;
    const Index t = plan.next_stack(s);
    const double det = cross(plan.dir[s], plan.dir[t]);
    if (det == 0.0) continue;
    const Vec2 w = plan.base[t] - plan.base[s];
    const double u = cross(w, plan.dir[t]) / det, v = cross(w, plan.dir[s]) / det;
    if (u <= 0.0 || v <= 0.0) continue;
    EXPECT_LE(plan.height(s, plan.wanted[s]), 0.5 * u * (1.0 + 1e-12)) << s;
    EXPECT_LE(plan.height(t, plan.wanted[t]), 0.5 * v * (1.0 + 1e-12)) << t;
    capped += plan.wanted[s] < plan.aspect_layers[s];
  }
  EXPECT_GT(capped, 0);
}
