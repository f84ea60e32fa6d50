#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hymesh/error.hpp"
#include "hymesh/loop_curve.hpp"

using namespace hymesh;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Vec2> circle(int n, double r = 1.0) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) p.push_back({r * std::cos(2 * kPi * i / n), r * std::sin(2 * kPi * i / n)});
  return p;
}

// Largest distance from the unit circle of the points a 4-way split puts between the vertices.
double split_error(const std::vector<Vec2>& poly, bool curve) {
  const std::vector<Index> pieces(poly.size(), 4);
  std::vector<Vec2> out;
  if (curve) {
    out = split_loop_on_curve(poly, pieces, 30.0);
  } else {
    for (std::size_t i = 0; i < poly.size(); ++i)
      for (int k = 0; k < 4; ++k) out.push_back(poly[i] + (k / 4.0) * (poly[(i + 1) % poly.size()] - poly[i]));
  }
  double worst = 0.0;
  for (const Vec2& q : out) worst = std::max(worst, std::abs(norm(q) - 1.0));
  return worst;
}

}  // namespace

TEST(LoopCurve, NewPointsLieOnASampledCircleToHighOrder) {
  // On the polygon the new points sit up to the sagitta, 1 - cos(pi / n), inside the circle;
  // on the curve far closer, and the error falls about 16x per doubling (fourth order; Bessel's
  // tangents are second-order accurate, so at least 8x).
  double prev = 0.0;
  for (int n : {16, 32, 64}) {
    const std::vector<Vec2> p = circle(n);
    const double on_curve = split_error(p, true), on_polygon = split_error(p, false);
    EXPECT_GT(on_polygon, 0.9 * (1.0 - std::cos(kPi / n))) << n;
    EXPECT_LT(on_curve, 0.02 * on_polygon) << n;
    if (prev > 0.0) {
      EXPECT_GT(prev / on_curve, 8.0) << n;
    }
    prev = on_curve;
  }
}

TEST(LoopCurve, KeepsTheVerticesAndTheirOrder) {
  const std::vector<Vec2> p = circle(12);
  const std::vector<Index> pieces{1, 2, 3, 1, 1, 4, 1, 1, 1, 2, 1, 1};
  const std::vector<Vec2> out = split_loop_on_curve(p, pieces, 30.0);
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_LT(k, out.size());
    EXPECT_EQ(out[k], p[i]) << i;
    // The new points of segment i advance along it.
    const Vec2 chord = p[(i + 1) % p.size()] - p[i];
    double last = 0.0;
    for (Index j = 1; j < pieces[i]; ++j) {
      const double t = dot(out[k + j] - p[i], chord) / dot(chord, chord);
      EXPECT_GT(t, last);
      EXPECT_LT(t, 1.0);
      last = t;
    }
    k += static_cast<std::size_t>(pieces[i]);
  }
  EXPECT_EQ(k, out.size());
}

TEST(LoopCurve, CornersStayCornersAndStraightSidesStayStraight) {
  // A square: every vertex turns 90 degrees, so every side is between two corners and its new
  // points lie on it exactly.
  const std::vector<Vec2> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<char> c = loop_corners(sq, 30.0);
  for (char v : c) EXPECT_EQ(v, 1);
  for (const Vec2& q : split_loop_on_curve(sq, std::vector<Index>(4, 5), 30.0)) {
    const double to_side = std::min({std::abs(q.x), std::abs(q.x - 1), std::abs(q.y), std::abs(q.y - 1)});
    EXPECT_LT(to_side, 1e-15);
  }
  // A lens of two circular arcs (radius 1, centres (0, -+0.6)) meeting at corners (+-0.8, 0):
  // each arc's new points lie on its own circle, the corners are not rounded.
  std::vector<Vec2> lens;
  const double half = std::asin(0.8);
  const int m = 24;
  for (int i = 0; i < m; ++i) {  // upper arc, right to left, centre (0, -0.6)
    const double a = kPi / 2 - half + 2 * half * i / m;
    lens.push_back({std::cos(a), std::sin(a) - 0.6});
  }
  for (int i = 0; i < m; ++i) {  // lower arc, left to right, centre (0, 0.6)
    const double a = -kPi / 2 - half + 2 * half * i / m;
    lens.push_back({std::cos(a), std::sin(a) + 0.6});
  }
  const std::vector<char> lc = loop_corners(lens, 30.0);
  int corners = 0;
  for (char v : lc) corners += v;
  EXPECT_EQ(corners, 2);
  const std::vector<Vec2> out = split_loop_on_curve(lens, std::vector<Index>(lens.size(), 3), 30.0);
  double worst = 0.0;
  for (const Vec2& q : out) {
    const double centre_y = q.y > 0.0 ? -0.6 : 0.6;
    worst = std::max(worst, std::abs(std::hypot(q.x, q.y - centre_y) - 1.0));
  }
  const double sagitta = 1.0 - std::cos(half / m);
  EXPECT_LT(worst, 0.05 * sagitta);
}

TEST(LoopCurve, BadInputIsRefused) {
  const std::vector<Vec2> two{{0, 0}, {1, 0}};
  EXPECT_THROW(split_loop_on_curve(two, std::vector<Index>{1, 1}, 30.0), InputError);
  const std::vector<Vec2> dup{{0, 0}, {1, 0}, {1, 0}, {0, 1}};
  EXPECT_THROW(split_loop_on_curve(dup, std::vector<Index>(4, 2), 30.0), InputError);
  const std::vector<Vec2> tri{{0, 0}, {1, 0}, {0, 1}};
  EXPECT_THROW(split_loop_on_curve(tri, std::vector<Index>{1, 0, 1}, 30.0), InputError);
  EXPECT_THROW(split_loop_on_curve(tri, std::vector<Index>{1, 1}, 30.0), InputError);
  EXPECT_THROW(loop_corners(tri, 0.0), InputError);
  EXPECT_THROW(loop_corners(tri, 180.0), InputError);
}
