#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "hymesh/error.hpp"
#include "hymesh/geometry_check.hpp"

using namespace hymesh;

namespace {

Loop make_loop(std::string name, std::vector<Vec2> pts, bool outer = false) {
  Loop l;
  l.name = std::move(name);
  l.points = std::move(pts);
  l.is_outer = outer;
  l.source = "shape.dat";
  for (std::size_t k = 0; k < l.points.size(); ++k) l.source_line.push_back(static_cast<long>(k) + 10);
  l.segment_marker.assign(l.points.size(), 0);
  return l;
}

Loop square(std::string name, double x0, double y0, double s, bool ccw, bool outer = false) {
  std::vector<Vec2> p{{x0, y0}, {x0 + s, y0}, {x0 + s, y0 + s}, {x0, y0 + s}};
  if (!ccw) std::reverse(p.begin(), p.end());
  return make_loop(std::move(name), p, outer);
}

Geometry with(std::vector<Loop> loops) {
  Geometry g;
  g.markers = {"wall"};
  g.loops = std::move(loops);
  return g;
}

std::string error_of(Geometry g) {
  try {
    validate_geometry(g);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GeometryCheck, ValidGeometryAndOrientationFixes) {
  Geometry g = with({square("outer", -10, -10, 20, false, true), square("body 'a'", 0, 0, 1, true)});
  const GeometryReport r = validate_geometry(g);
  EXPECT_EQ(r.notes.size(), 2u);  // both were in the wrong orientation
  EXPECT_EQ(loop_orientation(g.loops[0]), +1);
  EXPECT_EQ(loop_orientation(g.loops[1]), -1);
  EXPECT_TRUE(g.loops[1].reversed);
  // Lines travel with their points.
  EXPECT_EQ(g.loops[1].source_line.front(), 13);
  Geometry ok = with({square("outer", -10, -10, 20, true, true), square("body 'a'", 0, 0, 1, false)});
  EXPECT_TRUE(validate_geometry(ok).notes.empty());
}

TEST(GeometryCheck, MarkersFollowTheirSegmentsWhenReversed) {
  Loop l = square("outer", 0, 0, 1, false, true);
  l.segment_marker = {0, 1, 2, 3};  // segment k starts at point k
  const Vec2 a0 = l.points[0], a1 = l.points[1];
  Geometry g = with({l});
  validate_geometry(g);
  const Loop& r = g.loops[0];
  // Find the reversed segment a1 -> a0: it must carry marker 0.
  for (std::size_t k = 0; k < 4; ++k)
    if (r.points[k] == a1 && r.points[(k + 1) % 4] == a0) {
      EXPECT_EQ(r.segment_marker[k], 0);
    }
}

TEST(GeometryCheck, TooFewPoints) {
  const std::string e = error_of(with({make_loop("body 'b'", {{0, 0}, {1, 0}})}));
  EXPECT_NE(e.find("shape.dat: body 'b'"), std::string::npos) << e;
  EXPECT_NE(e.find("at least three points"), std::string::npos) << e;
}

TEST(GeometryCheck, NanAndInf) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string e = error_of(with({make_loop("body 'b'", {{0, 0}, {1, 0}, {nan, 1}})}));
  EXPECT_NE(e.find("shape.dat:12: body 'b' point 2"), std::string::npos) << e;
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(with({make_loop("b", {{0, 0}, {inf, 0}, {0, 1}})})).find("not a finite"),
            std::string::npos);
}

// The message names the coordinate that is not finite, with its value, not the whole point.
TEST(GeometryCheck, NanNamesTheCoordinate) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string e = error_of(with({make_loop("b", {{0, 0}, {1, 0}, {nan, 1}})}));
  EXPECT_NE(e.find("x = nan is not a finite number (the point is (nan, 1))"), std::string::npos) << e;
}

// Coordinates too large for the exact predicates are refused with that reason and the value;
// the largest allowed magnitude still passes.
TEST(GeometryCheck, HugeCoordinatesAreRefusedWithTheirValue) {
  const std::string e = error_of(with({square("b", 0.0, 0.0, 1e300, true)}));
  EXPECT_NE(e.find("shape.dat:11: b point 1: x = 1e+300 lies beyond +-1e+100"), std::string::npos) << e;
  EXPECT_NE(e.find("exact orientation tests"), std::string::npos) << e;
  EXPECT_EQ(error_of(with({square("b", -1e100, -1e100, 1e100, true)})), "");
}

TEST(GeometryCheck, ZeroLengthSegment) {
  const std::string e = error_of(with({make_loop("body 'b'", {{0, 0}, {1, 0}, {1, 0}, {0, 1}})}));
  EXPECT_NE(e.find("shape.dat:11: body 'b' point 1"), std::string::npos) << e;
  EXPECT_NE(e.find("zero-length segment"), std::string::npos) << e;
}

TEST(GeometryCheck, SelfIntersectingLoop) {
  // A bow-tie.
  std::string e = error_of(with({make_loop("body 'b'", {{0, 0}, {1, 1}, {1, 0}, {0, 1}})}));
  EXPECT_NE(e.find("self-intersecting"), std::string::npos) << e;
  EXPECT_NE(e.find("body 'b' point"), std::string::npos) << e;
  // A spike folding back on itself (consecutive collinear segments).
  e = error_of(with({make_loop("body 'c'", {{0, 0}, {2, 0}, {1, 0}, {1, 1}})}));
  EXPECT_NE(e.find("folds back"), std::string::npos) << e;
  // A loop touching itself at a vertex (exactly, without crossing).
  e = error_of(with({make_loop("body 'd'", {{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}})}));
  EXPECT_NE(e.find("self-intersecting"), std::string::npos) << e;
}

TEST(GeometryCheck, LoopsCrossing) {
  const std::string e = error_of(
      with({square("outer", -10, -10, 20, true, true), square("body 'a'", 0, 0, 1, false),
            square("body 'b'", 0.5, 0.5, 1, false)}));
  EXPECT_NE(e.find("loops cross"), std::string::npos) << e;
  EXPECT_NE(e.find("body 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find("body 'b'"), std::string::npos) << e;
}

TEST(GeometryCheck, BodyOutsideOuterOrInsideBody) {
  std::string e = error_of(with({square("outer", 0, 0, 1, true, true), square("body 'a'", 5, 5, 1, false)}));
  EXPECT_NE(e.find("body 'a' lies outside the outer boundary"), std::string::npos) << e;
  EXPECT_NE(e.find("shape.dat:"), std::string::npos) << e;
  e = error_of(with({square("outer", -10, -10, 20, true, true), square("body 'a'", 0, 0, 4, false),
                     square("body 'b'", 1, 1, 1, false)}));
  EXPECT_NE(e.find("body 'b' lies inside body 'a'"), std::string::npos) << e;
}

TEST(GeometryCheck, TwoOuterLoops) {
  EXPECT_NE(error_of(with({square("outer", 0, 0, 1, true, true), square("outer2", 5, 5, 1, true, true)}))
                .find("second outer"),
            std::string::npos);
}

TEST(GeometryCheck, HundredThousandSegmentsWithOneCrossing) {
  // A fine circle (10^5 segments) with a small body: must be near-linear, and catch one defect
  // placed at the end.
  const int n = 100000;
  std::vector<Vec2> c;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    c.push_back({std::cos(t), std::sin(t)});
  }
  Geometry g = with({make_loop("outer", c, true), square("body 'a'", -0.1, -0.1, 0.2, false)});
  EXPECT_NO_THROW(validate_geometry(g));
  // Move the last point outside so that the closing segment crosses its neighbour's.
  Geometry bad = with({make_loop("outer", c, true)});
  std::swap(bad.loops[0].points[n - 1], bad.loops[0].points[n - 2]);
  EXPECT_NE(error_of(bad).find("self-intersecting"), std::string::npos);
}
