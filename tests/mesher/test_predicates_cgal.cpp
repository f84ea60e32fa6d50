// Random tests of the exact predicates (predicates.hpp) against CGAL's. The one test translation
// unit that compiles CGAL (tests/CMakeLists.txt): its headers are heavy on a small machine.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "hymesh/predicates.hpp"

using hymesh::Vec2;

namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

int cgal_orientation(Vec2 a, Vec2 b, Vec2 c) {
  switch (CGAL::orientation(Epick::Point_2(a.x, a.y), Epick::Point_2(b.x, b.y), Epick::Point_2(c.x, c.y))) {
    case CGAL::LEFT_TURN: return 1;
    case CGAL::RIGHT_TURN: return -1;
    default: return 0;
  }
}

struct Tally {
  int collinear = 0;    // triples CGAL finds collinear
  int naive_wrong = 0;  // triples where the plain floating-point determinant has the wrong sign
};

// Runs `count` triples from `make` through both predicates. The tally shows that a family meant
// to be hard is: degenerate, or beyond the plain determinant.
Tally compare_orientations(int count, const std::function<void(Vec2&, Vec2&, Vec2&)>& make) {
  Tally tally;
  for (int i = 0; i < count; ++i) {
    Vec2 a, b, c;
    make(a, b, c);
    const int want = cgal_orientation(a, b, c);
    const double naive = (a.x - c.x) * (b.y - c.y) - (a.y - c.y) * (b.x - c.x);
    tally.collinear += want == 0;
    tally.naive_wrong += ((naive > 0) - (naive < 0)) != want;
    EXPECT_EQ(hymesh::orient2d(a, b, c), want)
        << std::hexfloat << "(" << a.x << ", " << a.y << ") (" << b.x << ", " << b.y << ") (" << c.x << ", "
        << c.y << ")";
    // The predicate is a determinant: cyclic shifts keep the sign, a swap flips it.
    EXPECT_EQ(hymesh::orient2d(b, c, a), want);
    EXPECT_EQ(hymesh::orient2d(b, a, c), -want);
  }
  return tally;
}

// x moved by k units in the last place.
double ulps(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, std::numeric_limits<double>::infinity());
  for (; k < 0; ++k) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
  return x;
}

}  // namespace

TEST(PredicatesCgal, RandomPoints) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  compare_orientations(20000, [&](Vec2& a, Vec2& b, Vec2& c) {
    a = {u(rng), u(rng)};
    b = {u(rng), u(rng)};
    c = {u(rng), u(rng)};
  });
}

// c on the segment a-b as far as rounding allows, then a few units in the last place off: the
// floating-point determinant is noise here.
TEST(PredicatesCgal, NearlyCollinearPoints) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0), t(-0.5, 1.5);
  std::uniform_int_distribution<int> k(-3, 3);
  const Tally tally = compare_orientations(20000, [&](Vec2& a, Vec2& b, Vec2& c) {
    a = {u(rng), u(rng)};
    b = {u(rng), u(rng)};
    const double s = t(rng);
    c = a + s * (b - a);
    c = {ulps(c.x, k(rng)), ulps(c.y, k(rng))};
  });
  EXPECT_GT(tally.naive_wrong, 500);
}

// Points on the line y = m x + q (rounded), perturbed by 2^-50 relative or not at all.
TEST(PredicatesCgal, PointsOnALineWithTinyPerturbations) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0), m(-3.0, 3.0);
  std::uniform_int_distribution<int> sign(-1, 1);
  const Tally tally = compare_orientations(20000, [&](Vec2& a, Vec2& b, Vec2& c) {
    const double slope = m(rng), q = u(rng);
    const auto on_line = [&](double x) { return Vec2{x, slope * x + q}; };
    a = on_line(u(rng));
    b = on_line(u(rng));
    c = on_line(u(rng));
    c.y += sign(rng) * std::ldexp(std::fabs(c.y) + 1.0, -50);
  });
  EXPECT_GT(tally.naive_wrong, 500);
}

// Nearly collinear at every scale from 1e-150 to 1e150. Beyond about 1e+-154 the products of
// coordinates overflow or underflow and orient2d is no longer exact (it answers 0, or the sign
// of rounded-away terms); no mesh comes near that range.
TEST(PredicatesCgal, LargeAndSmallCoordinates) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-150.0, 150.0), t(0.0, 1.0);
  std::uniform_int_distribution<int> k(-2, 2);
  const Tally tally = compare_orientations(20000, [&](Vec2& a, Vec2& b, Vec2& c) {
    const double scale = std::pow(10.0, e(rng));
    a = {scale * u(rng), scale * u(rng)};
    b = {scale * u(rng), scale * u(rng)};
    c = a + t(rng) * (b - a);
    c = {ulps(c.x, k(rng)), ulps(c.y, k(rng))};
  });
  EXPECT_GT(tally.naive_wrong, 500);
}

// Points on a small integer grid and on a grid of spacing 2^-40 about (12345.678, -9876.54321),
// the last bits of the coordinates: many exactly collinear triples in both.
TEST(PredicatesCgal, PointsSnappedToAGrid) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> g(-4, 4);
  const Tally small = compare_orientations(20000, [&](Vec2& a, Vec2& b, Vec2& c) {
    a = {double(g(rng)), double(g(rng))};
    b = {double(g(rng)), double(g(rng))};
    c = {double(g(rng)), double(g(rng))};
  });
  EXPECT_GT(small.collinear, 1000);
  const double h = std::ldexp(1.0, -40), x0 = 12345.678, y0 = -9876.54321;
  const Tally fine = compare_orientations(20000, [&](Vec2& a, Vec2& b, Vec2& c) {
    a = {x0 + g(rng) * h, y0 + g(rng) * h};
    b = {x0 + g(rng) * h, y0 + g(rng) * h};
    c = {x0 + g(rng) * h, y0 + g(rng) * h};
  });
  EXPECT_GT(fine.collinear, 1000);
}

// Exactly collinear in double: dyadic slopes and steps, so that every coordinate is exact.
TEST(PredicatesCgal, ExactlyCollinearInDouble) {
  std::mt19937_64 rng(6);
  std::uniform_int_distribution<int> n(-1000, 1000), p(-30, 30);
  const Tally tally = compare_orientations(20000, [&](Vec2& a, Vec2& b, Vec2& c) {
    const Vec2 o{std::ldexp(n(rng), p(rng)), std::ldexp(n(rng), p(rng))};
    const Vec2 d{std::ldexp(n(rng), -10), std::ldexp(n(rng), -10)};
    a = o + double(n(rng)) * d;
    b = o + double(n(rng)) * d;
    c = o + double(n(rng)) * d;
  });
  EXPECT_EQ(tally.collinear, 20000);
}

// Segment tests against CGAL's exact intersection on grid points (touching, T-junctions,
// collinear overlaps): segments_intersect is "share a point", segments_cross_properly "meet in
// one point interior to both".
TEST(PredicatesCgal, SegmentIntersectionOnGridPoints) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> g(-3, 3);
  int proper = 0, touching = 0;
  for (int i = 0; i < 20000; ++i) {
    Vec2 p[4];
    for (Vec2& v : p) v = {double(g(rng)), double(g(rng))};
    if (p[0] == p[1] || p[2] == p[3]) continue;
    const Epeck::Segment_2 s(Epeck::Point_2(p[0].x, p[0].y), Epeck::Point_2(p[1].x, p[1].y));
    const Epeck::Segment_2 t(Epeck::Point_2(p[2].x, p[2].y), Epeck::Point_2(p[3].x, p[3].y));
    const bool meet = CGAL::do_intersect(s, t);
    bool one_interior_point = false;
    if (const auto x = CGAL::intersection(s, t)) {
      if (const Epeck::Point_2* q = boost::get<Epeck::Point_2>(&*x))
        one_interior_point = *q != s.source() && *q != s.target() && *q != t.source() && *q != t.target();
    }
    EXPECT_EQ(hymesh::segments_intersect(p[0], p[1], p[2], p[3]), meet) << i;
    EXPECT_EQ(hymesh::segments_cross_properly(p[0], p[1], p[2], p[3]), one_interior_point) << i;
    proper += one_interior_point;
    touching += meet && !one_interior_point;
  }
  EXPECT_GT(proper, 100);
  EXPECT_GT(touching, 100);
}
