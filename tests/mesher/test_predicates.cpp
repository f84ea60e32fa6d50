#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/predicates.hpp"

using hymesh::orient2d;
using hymesh::Vec2;

TEST(Predicates, OrientationOfSimpleTriangles) {
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orient2d({0, 0}, {1, 1}, {2, 2}), 0);
}

// Points on a line y = x through coordinates that are not exactly representable sums: the
// floating-point determinant gives noise of either sign, the exact predicate says collinear or
// the true side consistently.
TEST(Predicates, NearlyCollinearPointsAreDecidedExactly) {
  const Vec2 a{0.5, 0.5};
  const Vec2 c{24.0, 24.0};
  int wrong_fast = 0;
  for (int i = 0; i < 256; ++i) {
    for (int j = 0; j < 256; ++j) {
      const Vec2 b{0.5 + i * std::ldexp(1.0, -53), 0.5 + j * std::ldexp(1.0, -53)};
      const double fast = (a.x - c.x) * (b.y - c.y) - (a.y - c.y) * (b.x - c.x);
      // b.y > b.x puts b to the left of the line a->c (y = x), so a, b, c turn clockwise.
      const int truth = (b.y > b.x) ? -1 : (b.y < b.x ? 1 : 0);
      EXPECT_EQ(orient2d(a, b, c), truth) << i << " " << j;
      const int fast_sign = (fast > 0) - (fast < 0);
      if (fast_sign != truth) ++wrong_fast;
    }
  }
  // The naive formula must get a good share of these wrong, or the test shows nothing.
  EXPECT_GT(wrong_fast, 1000);
}

TEST(Predicates, SegmentIntersection) {
  using hymesh::segments_cross_properly;
  using hymesh::segments_intersect;
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_TRUE(segments_cross_properly({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  // Touching at an endpoint: intersect, but do not cross.
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 0}, {1, 0}, {2, 1}));
  EXPECT_FALSE(segments_cross_properly({0, 0}, {1, 0}, {1, 0}, {2, 1}));
  // Collinear overlapping and disjoint.
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));
}
