#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hymesh/metric.hpp"

using namespace hymesh;

namespace {
Vec2 dir(double deg) { return {std::cos(deg * M_PI / 180), std::sin(deg * M_PI / 180)}; }
}  // namespace

TEST(Metric, SpacingTensorGivesUnitLengthsAlongAndAcross) {
  // Equations 3.1-3.4: spacing 0.1 along 30 degrees and 0.01 across.
  const Metric m = metric_from_spacing(0.1, 0.01, dir(30));
  EXPECT_NEAR(metric_length(m, 0.1 * dir(30)), 1.0, 1e-12);
  EXPECT_NEAR(metric_length(m, 0.01 * dir(120)), 1.0, 1e-12);
  EXPECT_NEAR(metric_length(m, 0.05 * dir(30)), 0.5, 1e-12);
  EXPECT_TRUE(is_spd(m));
  EXPECT_NEAR(determinant(m), 1.0 / (0.1 * 0.1 * 0.01 * 0.01), 1e-3);
}

TEST(Metric, EigenRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> h(1e-4, 10.0), ang(0, 180);
  for (int k = 0; k < 200; ++k) {
    const double h1 = h(rng), h2 = h(rng), a = ang(rng);
    const Metric m = metric_from_spacing(h1, h2, dir(a));
    const MetricEigen e = eigen(m);
    EXPECT_GE(e.l1, e.l2);
    EXPECT_NEAR(e.l1, 1 / (std::min(h1, h2) * std::min(h1, h2)), 1e-8 * e.l1);
    EXPECT_NEAR(e.l2, 1 / (std::max(h1, h2) * std::max(h1, h2)), 1e-6 * e.l1);
    const Metric back = from_eigen(e);
    EXPECT_NEAR(back.a, m.a, 1e-9 * e.l1);
    EXPECT_NEAR(back.b, m.b, 1e-9 * e.l1);
    EXPECT_NEAR(back.c, m.c, 1e-9 * e.l1);
  }
  const MetricEigen iso = eigen(isotropic_metric(0.5));
  EXPECT_DOUBLE_EQ(iso.l1, 4.0);
  EXPECT_DOUBLE_EQ(iso.l2, 4.0);
}

TEST(Metric, IntersectionTakesTheSmallerSpacingInEveryDirection) {
  const Metric a = metric_from_spacing(1.0, 0.1, dir(0));   // fine in y
  const Metric b = metric_from_spacing(1.0, 0.1, dir(90));  // fine in x
  const Metric m = intersect(a, b);
  EXPECT_NEAR(metric_length(m, {0.1, 0}), 1.0, 1e-9);
  EXPECT_NEAR(metric_length(m, {0, 0.1}), 1.0, 1e-9);
  // Every direction: at least as long as in either metric.
  for (double t = 0; t < 180; t += 7) {
    const Vec2 v = dir(t);
    EXPECT_GE(metric_length(m, v) + 1e-12, metric_length(a, v));
    EXPECT_GE(metric_length(m, v) + 1e-12, metric_length(b, v));
  }
  // Nested metrics: the finer one.
  const Metric fine = isotropic_metric(0.01), coarse = metric_from_spacing(0.5, 0.1, dir(40));
  const Metric n = intersect(coarse, fine);
  EXPECT_NEAR(n.a, fine.a, 1e-8 * fine.a);
  EXPECT_NEAR(n.b, 0.0, 1e-8 * fine.a);
  EXPECT_NEAR(n.c, fine.c, 1e-8 * fine.a);
  // Symmetric in its arguments.
  const Metric p = intersect(b, a);
  EXPECT_NEAR(p.a, m.a, 1e-9 * m.a);
  EXPECT_NEAR(p.c, m.c, 1e-9 * m.a);
}

TEST(Metric, LogEuclideanInterpolationIsGeometricInSpacing) {
  const Metric a = isotropic_metric(0.01), b = isotropic_metric(1.0);
  const Metric ms[2] = {a, b};
  const double w[2] = {0.5, 0.5};
  const Metric m = interpolate_log_euclidean(ms, w);
  EXPECT_NEAR(x_spacing(m), 0.1, 1e-12);  // geometric mean of the spacings
  const Metric same = exp_metric(log_metric(metric_from_spacing(0.3, 0.002, dir(17))));
  const Metric ref = metric_from_spacing(0.3, 0.002, dir(17));
  EXPECT_NEAR(same.a, ref.a, 1e-9 * ref.c + 1e-9 * ref.a);
  EXPECT_NEAR(same.b, ref.b, 1e-9 * ref.c + 1e-9 * ref.a);
}

TEST(Metric, ExtentBoxes) {
  // Horizontal segment: the exact box has no height; the circle box (Figure 3.4(b)) does.
  const Box e = make_extent({0, 0}, {2, 0}, {ExtentKind::exact, 0, 0});
  EXPECT_EQ(e.height(), 0.0);
  EXPECT_EQ(e.width(), 2.0);
  const Box c = make_extent({0, 0}, {2, 0}, {ExtentKind::circle, 0, 0});
  EXPECT_DOUBLE_EQ(c.width(), 2.0);
  EXPECT_DOUBLE_EQ(c.height(), 2.0);
  const Box g = make_extent({0, 0}, {2, 0}, {ExtentKind::circle, 50, 0.25});
  EXPECT_DOUBLE_EQ(g.width(), 2.0 + 2 * (1.0 + 0.25));
}

TEST(Metric, ImpliedMetricMakesEveryEdgeUnitLong) {
  Mesh mesh;
  // A skewed triangle and a parallelogram: affine images of the reference shapes.
  mesh.add_point({0, 0});
  mesh.add_point({0.3, 0.05});
  mesh.add_point({0.1, 0.02});
  mesh.add_cell({0, 1, 2});
  const Index a = mesh.add_point({1, 1}), b = mesh.add_point({1.4, 1.1}), c = mesh.add_point({1.45, 1.3}),
              d = mesh.add_point({1.05, 1.2});
  mesh.add_cell({a, b, c, d});
  for (Index cell = 0; cell < 2; ++cell) {
    const Metric m = implied_metric(mesh, cell);
    ASSERT_TRUE(is_spd(m));
    const auto nodes = mesh.cell(cell);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const Vec2 e = mesh.points[nodes[(k + 1) % nodes.size()]] - mesh.points[nodes[k]];
      EXPECT_NEAR(metric_length(m, e), 1.0, 1e-9) << "cell " << cell << " edge " << k;
    }
  }
  const auto sources = sources_from_mesh(mesh);
  ASSERT_EQ(sources.size(), 2u);
  EXPECT_DOUBLE_EQ(sources[1].extent.lo.x, 1.0);
  EXPECT_DOUBLE_EQ(sources[1].extent.hi.y, 1.3);
}

TEST(Metric, SourcesFromGeometrySegments) {
  Geometry g;
  Loop l;
  l.points = {{0, 0}, {1, 0}, {1, 0.5}};
  g.loops.push_back(l);
  SegmentMetricOptions o;
  o.normal_ratio = 0.5;
  const auto s = sources_from_geometry(g, o);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(metric_length(s[0].m, {1, 0}), 1.0, 1e-12);
  EXPECT_NEAR(metric_length(s[0].m, {0, 0.5}), 1.0, 1e-12);
  const MetricSource b = source_from_spacing_box({{{0, 0}, {1, 1}}, 0.2, 0.05, 90});
  EXPECT_NEAR(metric_length(b.m, {0, 0.2}), 1.0, 1e-12);
  EXPECT_NEAR(metric_length(b.m, {0.05, 0}), 1.0, 1e-12);
}
