// Verdict metrics on hand-made cells with answers worked out by hand, invariances, polygons with
// hanging nodes, inverted cells, and the per-region summaries and report.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "hymesh/quality.hpp"
#include "hymesh/quality_report.hpp"

using namespace hymesh;

namespace {

constexpr double kTol = 1e-12;
const double kSqrt2 = std::sqrt(2.0);
const double kSqrt3 = std::sqrt(3.0);

Mesh single_cell(const std::vector<Vec2>& pts, Region region = Region::background) {
  Mesh m;
  std::vector<Index> ids;
  for (const Vec2& p : pts) ids.push_back(m.add_point(p));
  m.add_cell(ids, region);
  return m;
}

CellQuality quality_of(const std::vector<Vec2>& pts) { return cell_quality(single_cell(pts), 0); }

Vec2 rotate(Vec2 p, double t) {
  return {std::cos(t) * p.x - std::sin(t) * p.y, std::sin(t) * p.x + std::cos(t) * p.y};
}

void expect_same(const CellQuality& a, const CellQuality& b, double tol) {
  for (int k = 1; k < kNumQualityMetrics; ++k) {  // area (k = 0) scales; compared separately
    const double x = quality_metric(a, k), y = quality_metric(b, k);
    if (std::isnan(x)) {
      EXPECT_TRUE(std::isnan(y)) << quality_metric_names()[k];
    } else if (std::isinf(x)) {
      EXPECT_EQ(x, y) << quality_metric_names()[k];
    } else {
      EXPECT_NEAR(x, y, tol * std::max(1.0, std::abs(x))) << quality_metric_names()[k];
    }
  }
}

}  // namespace

TEST(Quality, EquilateralTriangleIsIdeal) {
  const auto q = quality_of({{0, 0}, {2, 0}, {1, kSqrt3}});
  EXPECT_NEAR(q.area, kSqrt3, kTol);
  EXPECT_NEAR(q.aspect_ratio, 1.0, kTol);
  EXPECT_NEAR(q.condition, 1.0, kTol);
  EXPECT_NEAR(q.scaled_jacobian, 1.0, kTol);
  EXPECT_NEAR(q.shape, 1.0, kTol);
  EXPECT_NEAR(q.min_angle_deg, 60.0, 1e-10);
  EXPECT_NEAR(q.max_angle_deg, 60.0, 1e-10);
  EXPECT_TRUE(std::isnan(q.skew));  // skew is not defined for triangles
}

TEST(Quality, RightIsoscelesTriangleByHand) {
  // Legs 1, hypotenuse sqrt(2), area 1/2, perimeter 2 + sqrt(2).
  const auto q = quality_of({{0, 0}, {1, 0}, {0, 1}});
  EXPECT_NEAR(q.area, 0.5, kTol);
  EXPECT_NEAR(q.min_angle_deg, 45.0, 1e-10);
  EXPECT_NEAR(q.max_angle_deg, 90.0, 1e-10);
  // hmax P / (4 sqrt3 A) = sqrt2 (2 + sqrt2) / (2 sqrt3) = (1 + sqrt2) / sqrt3
  EXPECT_NEAR(q.aspect_ratio, (1.0 + kSqrt2) / kSqrt3, kTol);
  // sum L^2 / (4 sqrt3 A) = 4 / (2 sqrt3)
  EXPECT_NEAR(q.condition, 2.0 / kSqrt3, kTol);
  EXPECT_NEAR(q.shape, kSqrt3 / 2.0, kTol);
  // Worst corner (45 degrees, between the legs 1 and sqrt2): 2/sqrt3 * sin 45.
  EXPECT_NEAR(q.scaled_jacobian, (2.0 / kSqrt3) * std::sin(std::numbers::pi / 4), kTol);
}

TEST(Quality, ScaledJacobianOfTriangleIsNormalizedSineOfSmallestAngle) {
  // For any triangle the worst corner is the smallest angle: SJ = 2/sqrt3 sin(min angle).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec2> p{{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}};
    if (cross(p[1] - p[0], p[2] - p[0]) < 0) std::swap(p[1], p[2]);
    const auto q = quality_of(p);
    ASSERT_GT(q.area, 0.0);
    EXPECT_NEAR(q.scaled_jacobian, 2.0 / kSqrt3 * std::sin(q.min_angle_deg * std::numbers::pi / 180),
                1e-9);
    EXPECT_LE(q.min_angle_deg, 60.0 + 1e-9);
    EXPECT_GE(q.max_angle_deg, 60.0 - 1e-9);
    EXPECT_GE(q.aspect_ratio, 1.0 - 1e-12);
    EXPECT_GE(q.condition, 1.0 - 1e-12);
    EXPECT_LE(q.scaled_jacobian, 2.0 / kSqrt3 + 1e-12);
    // Aspect ratio via the inradius r = A / s (s the semi-perimeter): hmax / (2 sqrt3 r).
    const double a = norm(p[1] - p[0]), b = norm(p[2] - p[1]), c = norm(p[0] - p[2]);
    const double s = 0.5 * (a + b + c);
    const double heron = std::sqrt(s * (s - a) * (s - b) * (s - c));
    EXPECT_NEAR(q.aspect_ratio, std::max({a, b, c}) / (2.0 * kSqrt3 * (heron / s)),
                1e-7 * q.aspect_ratio);
  }
}

TEST(Quality, UnitSquareIsIdeal) {
  const auto q = quality_of({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_NEAR(q.area, 1.0, kTol);
  EXPECT_NEAR(q.aspect_ratio, 1.0, kTol);
  EXPECT_NEAR(q.condition, 1.0, kTol);
  EXPECT_NEAR(q.scaled_jacobian, 1.0, kTol);
  EXPECT_NEAR(q.shape, 1.0, kTol);
  EXPECT_NEAR(q.skew, 0.0, kTol);
  EXPECT_NEAR(q.min_angle_deg, 90.0, 1e-10);
  EXPECT_NEAR(q.max_angle_deg, 90.0, 1e-10);
}

TEST(Quality, ShearedQuadByHand) {
  // Parallelogram sheared by 45 degrees: sides 1 and sqrt2, area 1, corners 45 and 135.
  const auto q = quality_of({{0, 0}, {1, 0}, {2, 1}, {1, 1}});
  EXPECT_NEAR(q.area, 1.0, kTol);
  EXPECT_NEAR(q.min_angle_deg, 45.0, 1e-10);
  EXPECT_NEAR(q.max_angle_deg, 135.0, 1e-10);
  // Every corner Jacobian is 1; SJ = 1 / (1 * sqrt2).
  EXPECT_NEAR(q.scaled_jacobian, 1.0 / kSqrt2, kTol);
  // Condition (|a|^2 + |b|^2) / (2 alpha) = (1 + 2) / 2; shape its inverse.
  EXPECT_NEAR(q.condition, 1.5, kTol);
  EXPECT_NEAR(q.shape, 2.0 / 3.0, kTol);
  // Principal axes (2, 0) and (2, 2): |cos 45|.
  EXPECT_NEAR(q.skew, 1.0 / kSqrt2, kTol);
  // hmax P / (4 A) = sqrt2 (2 + 2 sqrt2) / 4.
  EXPECT_NEAR(q.aspect_ratio, kSqrt2 * (2.0 + 2.0 * kSqrt2) / 4.0, kTol);
}

TEST(Quality, StretchedRectangle) {
  // 4 x 1: right angles, no skew, SJ 1; aspect hmax P / 4A = 4 * 10 / 16, condition (16 + 1) / 8.
  const auto q = quality_of({{0, 0}, {4, 0}, {4, 1}, {0, 1}});
  EXPECT_NEAR(q.aspect_ratio, 2.5, kTol);
  EXPECT_NEAR(q.condition, 17.0 / 8.0, kTol);
  EXPECT_NEAR(q.scaled_jacobian, 1.0, kTol);
  EXPECT_NEAR(q.skew, 0.0, kTol);
  EXPECT_NEAR(q.shape, 8.0 / 17.0, kTol);
}

TEST(Quality, TrapezoidHasNoSkewButPoorCorners) {
  // Symmetric trapezoid: principal axes perpendicular (skew 0), base angles 45 degrees.
  const auto q = quality_of({{0, 0}, {4, 0}, {3, 1}, {1, 1}});
  EXPECT_NEAR(q.skew, 0.0, kTol);
  EXPECT_NEAR(q.min_angle_deg, 45.0, 1e-10);
  EXPECT_NEAR(q.max_angle_deg, 135.0, 1e-10);
  EXPECT_NEAR(q.scaled_jacobian, 1.0 / kSqrt2, kTol);
  EXPECT_NEAR(q.area, 3.0, kTol);
}

TEST(Quality, InvertedCellsHaveNegativeAreaAndJacobian) {
  const auto tri = quality_of({{0, 0}, {1, kSqrt3}, {2, 0}});  // clockwise equilateral
  EXPECT_NEAR(tri.area, -kSqrt3, kTol);
  EXPECT_NEAR(tri.scaled_jacobian, -1.0, kTol);
  EXPECT_TRUE(std::isinf(tri.condition));
  EXPECT_EQ(tri.shape, 0.0);
  const auto quad = quality_of({{0, 0}, {0, 1}, {1, 1}, {1, 0}});  // clockwise square
  EXPECT_NEAR(quad.area, -1.0, kTol);
  EXPECT_NEAR(quad.scaled_jacobian, -1.0, kTol);
  EXPECT_TRUE(std::isinf(quad.aspect_ratio));
  EXPECT_TRUE(std::isinf(quad.condition));
  EXPECT_EQ(quad.shape, 0.0);
  // A non-convex "arrowhead" quad: positive area, one reflex corner -> negative corner Jacobian.
  const auto arrow = quality_of({{0, 0}, {2, 1}, {0, 2}, {0.5, 1}});
  EXPECT_GT(arrow.area, 0.0);
  EXPECT_LT(arrow.scaled_jacobian, 0.0);
  EXPECT_GT(arrow.max_angle_deg, 180.0);
  EXPECT_TRUE(std::isinf(arrow.condition));
}

TEST(Quality, PentagonWithHangingNodeScoresLikeItsQuad) {
  // A voxel whose right neighbour is split: node (2, 1) hangs on its right side.
  const std::vector<Vec2> pent{{0, 0}, {2, 0}, {2, 1}, {2, 2}, {0, 2}};
  const auto q = quality_of(pent);
  EXPECT_EQ(corner_count(single_cell(pent), 0), 4);
  EXPECT_NEAR(q.area, 4.0, kTol);
  EXPECT_NEAR(q.min_angle_deg, 90.0, 1e-10);
  EXPECT_NEAR(q.max_angle_deg, 90.0, 1e-10);
  EXPECT_NEAR(q.aspect_ratio, 1.0, kTol);
  EXPECT_NEAR(q.skew, 0.0, kTol);
  EXPECT_NEAR(q.condition, 1.0, kTol);
  EXPECT_NEAR(q.scaled_jacobian, 1.0, kTol);
  // Stretched voxel with hanging nodes on two sides, rotated 30 degrees (midpoints then carry
  // rounding): the same metrics as the plain rotated rectangle.
  std::vector<Vec2> rect{{0, 0}, {4, 0}, {4, 1}, {0, 1}};
  std::vector<Vec2> hex{{0, 0}, {2, 0}, {4, 0}, {4, 1}, {2, 1}, {0, 1}};
  for (auto* v : {&rect, &hex})
    for (Vec2& p : *v) p = rotate(p, std::numbers::pi / 6) + Vec2{3.0, -7.0};
  const auto qr = quality_of(rect), qh = quality_of(hex);
  expect_same(qr, qh, 1e-9);
  EXPECT_NEAR(qh.area, 4.0, 1e-12);
  EXPECT_NEAR(qh.aspect_ratio, 2.5, 1e-9);
}

TEST(Quality, TruePolygons) {
  // Regular hexagon: normalised isoperimetric shape 1, scaled Jacobian 1, angles 120.
  std::vector<Vec2> hex;
  for (int k = 0; k < 6; ++k)
    hex.push_back({std::cos(k * std::numbers::pi / 3), std::sin(k * std::numbers::pi / 3)});
  const auto q = quality_of(hex);
  EXPECT_NEAR(q.area, 1.5 * kSqrt3, 1e-12);
  EXPECT_NEAR(q.shape, 1.0, 1e-12);
  EXPECT_NEAR(q.scaled_jacobian, 1.0, 1e-12);
  EXPECT_NEAR(q.min_angle_deg, 120.0, 1e-9);
  EXPECT_NEAR(q.max_angle_deg, 120.0, 1e-9);
  EXPECT_TRUE(std::isnan(q.aspect_ratio));
  EXPECT_TRUE(std::isnan(q.condition));
  EXPECT_TRUE(std::isnan(q.skew));
  // An L-shaped hexagon: reflex corner of 270 degrees, negative scaled Jacobian, shape below 1.
  const auto l = quality_of({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_NEAR(l.area, 3.0, kTol);
  EXPECT_NEAR(l.max_angle_deg, 270.0, 1e-9);
  EXPECT_NEAR(l.min_angle_deg, 90.0, 1e-9);
  EXPECT_LT(l.scaled_jacobian, 0.0);
  // 4 n tan(pi/n) A / P^2 with n = 6, A = 3, P = 8.
  EXPECT_NEAR(l.shape, 24.0 * std::tan(std::numbers::pi / 6) * 3.0 / 64.0, 1e-12);
}

TEST(Quality, InvariantUnderTranslationRotationAndScale) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    // A random quad, one node per quadrant in counter-clockwise order (sometimes non-convex).
    std::vector<Vec2> p{{u(rng), -u(rng)}, {u(rng), u(rng)}, {-u(rng), u(rng)}, {-u(rng), -u(rng)}};
    const auto q = quality_of(p);
    const double t = 2.0 * std::numbers::pi * u(rng), s = 1e-5 * u(rng);
    std::vector<Vec2> moved;
    for (Vec2 v : p) moved.push_back(s * rotate(v, t) + Vec2{10.0, -20.0});
    const auto qm = quality_of(moved);
    expect_same(q, qm, 1e-7);
    EXPECT_NEAR(qm.area, s * s * q.area, 1e-6 * s * s * q.area);
    // Starting the node list at another corner changes nothing.
    std::rotate(p.begin(), p.begin() + 2, p.end());
    expect_same(q, quality_of(p), 1e-12);
  }
}

TEST(Quality, ComputeQualityMatchesCellQualityAndFields) {
  MeshData d;
  Mesh& m = d.mesh;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) m.add_point({double(i) + 0.1 * j * j, double(j)});
  m.add_cell({0, 1, 4, 3}, Region::viscous);
  m.add_cell({1, 2, 5}, Region::stitch);
  m.add_cell({1, 5, 4}, Region::stitch);
  m.add_cell({3, 4, 7, 6}, Region::background);
  m.add_cell({4, 5, 8, 7}, Region::background);
  const auto all = compute_quality(m);
  ASSERT_EQ(all.size(), 5u);
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto one = cell_quality(m, c);
    EXPECT_EQ(one.area, all[c].area);
    EXPECT_EQ(one.scaled_jacobian, all[c].scaled_jacobian);
  }
  add_quality_fields(d);
  add_quality_fields(d);  // replaces, does not duplicate
  EXPECT_EQ(d.fields.size(), static_cast<std::size_t>(kNumQualityMetrics));
  const CellField* sj = d.find_field("quality_scaled_jacobian");
  ASSERT_NE(sj, nullptr);
  EXPECT_EQ(sj->components, 1);
  ASSERT_EQ(sj->values.size(), 5u);
  EXPECT_EQ(sj->values[3], all[3].scaled_jacobian);
  ASSERT_NE(d.find_field("quality_min_angle"), nullptr);
  ASSERT_NE(d.find_field("quality_skew"), nullptr);
  EXPECT_TRUE(std::isnan(d.find_field("quality_skew")->values[1]));  // a triangle
}

TEST(Quality, SummaryPerRegion) {
  Mesh m;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) m.add_point({double(i), double(j)});
  // Viscous: unit square and a 1 x 1 parallelogram-free square; stitch: two triangles.
  m.add_cell({0, 1, 5, 4}, Region::viscous);
  m.add_cell({1, 2, 6, 5}, Region::viscous);
  m.add_cell({2, 3, 7}, Region::stitch);
  m.add_cell({2, 7, 6}, Region::stitch);
  mark_open_edges(m, "wall");
  const auto s = summarize_quality(m);
  const auto& v = s.region[static_cast<int>(Region::viscous)];
  const auto& st = s.region[static_cast<int>(Region::stitch)];
  EXPECT_EQ(v.cells, 2);
  EXPECT_EQ(v.quads, 2);
  EXPECT_EQ(v.points, 6);
  EXPECT_EQ(st.cells, 2);
  EXPECT_EQ(st.triangles, 2);
  EXPECT_EQ(st.points, 4);
  EXPECT_EQ(s.region[static_cast<int>(Region::background)].cells, 0);
  EXPECT_EQ(s.all.cells, 4);
  EXPECT_EQ(s.all.points, 8);
  EXPECT_EQ(v[4].count, 2);   // skew defined on both quads
  EXPECT_EQ(st[4].count, 0);  // not on triangles
  EXPECT_TRUE(std::isnan(st[4].mean));
  EXPECT_NEAR(st[0].min, 0.5, kTol);
  EXPECT_NEAR(st[0].max, 0.5, kTol);
  EXPECT_NEAR(st[1].min, 45.0, 1e-10);  // min angle of the right triangles
  EXPECT_NEAR(st[2].max, 90.0, 1e-10);
  EXPECT_NEAR(s.all[0].mean, 3.0 / 4.0, kTol);  // areas 1, 1, 0.5, 0.5
  EXPECT_EQ(s.all.negative_cells, 0);
  const auto j = quality_json(m);
  EXPECT_EQ(j["points"], 8);
  EXPECT_EQ(j["cells"]["total"], 4);
  EXPECT_EQ(j["cells"]["triangle"], 2);
  EXPECT_EQ(j["cells"]["quad"], 2);
  EXPECT_EQ(j["cells"]["polygon"], 0);
  EXPECT_TRUE(j["regions"].contains("viscous"));
  EXPECT_TRUE(j["regions"].contains("stitch"));
  EXPECT_FALSE(j["regions"].contains("background"));
  EXPECT_EQ(j["regions"]["stitch"]["cells"], 2);
  EXPECT_NEAR(j["regions"]["stitch"]["min_angle_deg"].get<double>(), 45.0, 1e-10);
  EXPECT_NEAR(j["regions"]["viscous"]["max_aspect_ratio"].get<double>(), 1.0, 1e-12);
  EXPECT_TRUE(j["regions"]["stitch"]["max_skew"].is_null());
  EXPECT_EQ(j["valid"]["negative_cells"], 0);
  EXPECT_EQ(j["valid"]["watertight"], true);
  EXPECT_EQ(j["valid"]["ok"], true);
  EXPECT_NEAR(j["valid"]["area_relative_error"].get<double>(), 0.0, 1e-15);
  const std::string table = quality_table(m);
  EXPECT_NE(table.find("region viscous"), std::string::npos);
  EXPECT_NE(table.find("region stitch"), std::string::npos);
  EXPECT_NE(table.find("all cells"), std::string::npos);
  EXPECT_NE(table.find("scaled Jacobian"), std::string::npos);
  EXPECT_NE(table.find("valid"), std::string::npos);
}

TEST(Quality, SummaryCountsInvertedCells) {
  Mesh m = single_cell({{0, 0}, {0, 1}, {1, 0}});
  const auto s = summarize_quality(m);
  EXPECT_EQ(s.all.negative_cells, 1);
  const auto j = quality_json(m);
  EXPECT_TRUE(j["all"]["max_condition"].is_null());  // infinite -> null
  EXPECT_LT(j["all"]["min_scaled_jacobian"].get<double>(), 0.0);
  EXPECT_EQ(j["valid"]["ok"], false);
}
