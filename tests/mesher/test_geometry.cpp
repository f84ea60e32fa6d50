#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hymesh/geometry.hpp"

using namespace hymesh;

namespace {

// A square with a different marker, height factor and file line on every segment and point.
Loop marked_square() {
  Loop l;
  l.name = "body 'main'";
  l.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  l.segment_marker = {10, 11, 12, 13};
  l.layer_scale = {1.0, 0.5, 0.25, 0.125};
  l.first_height_scale = {2.0, 3.0, 4.0, 5.0};
  l.source = "naca.dat";
  l.source_line = {3, 4, 5, 6};
  return l;
}

// The marker of the segment joining points a and b, in either direction.
int marker_between(const Loop& l, Vec2 a, Vec2 b) {
  const std::size_t n = l.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = l.points[i], q = l.points[(i + 1) % n];
    if ((p == a && q == b) || (p == b && q == a)) return l.segment_marker[i];
  }
  return -1;
}

}  // namespace

// Reversing keeps each marker on its piece of boundary and each per-point value with its point;
// twice is the identity.
TEST(Geometry, ReversingKeepsMarkersOnTheirSegmentsAndValuesWithTheirPoints) {
  const Loop original = marked_square();
  Loop l = original;
  reverse_loop(l);
  EXPECT_TRUE(l.reversed);
  const std::vector<Vec2> corners = original.points;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec2 a = corners[i], b = corners[(i + 1) % 4];
    EXPECT_EQ(marker_between(l, a, b), original.segment_marker[i]) << i;
  }
  // Segment k of the reversed loop runs from its point k to point k + 1: the old direction
  // backwards.
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t old = 3 - k;
    EXPECT_EQ(l.points[k], original.points[old]);
    EXPECT_EQ(l.layer_scale[k], original.layer_scale[old]);
    EXPECT_EQ(l.first_height_scale[k], original.first_height_scale[old]);
    EXPECT_EQ(l.source_line[k], original.source_line[old]);
  }
  reverse_loop(l);
  EXPECT_FALSE(l.reversed);
  EXPECT_EQ(l.points, original.points);
  EXPECT_EQ(l.segment_marker, original.segment_marker);
  EXPECT_EQ(l.layer_scale, original.layer_scale);
  EXPECT_EQ(l.source_line, original.source_line);
}

// Optional per-point arrays left empty stay empty.
TEST(Geometry, ReversingALoopWithoutOptionalArrays) {
  Loop l;
  l.points = {{0, 0}, {2, 0}, {1, 1}};
  l.segment_marker = {0, 1, 2};
  reverse_loop(l);
  EXPECT_TRUE(l.layer_scale.empty());
  EXPECT_TRUE(l.source_line.empty());
  EXPECT_EQ(l.points, (std::vector<Vec2>{{1, 1}, {2, 0}, {0, 0}}));
  // Old segment 1 ran (2,0) -> (1,1); new segment 0 runs (1,1) -> (2,0).
  EXPECT_EQ(l.segment_marker, (std::vector<int>{1, 0, 2}));
}

TEST(Geometry, BoundingBoxOfLoopsAndGeometry) {
  Geometry g;
  Loop a;
  a.points = {{-1, 2}, {3, 2}, {0, 5}};
  Loop b;
  b.points = {{10, -4}, {11, -3}, {10.5, 0}};
  g.loops = {a, b};
  const Box ba = bounding_box(a), bg = bounding_box(g);
  EXPECT_EQ(ba.lo, (Vec2{-1, 2}));
  EXPECT_EQ(ba.hi, (Vec2{3, 5}));
  EXPECT_EQ(bg.lo, (Vec2{-1, -4}));
  EXPECT_EQ(bg.hi, (Vec2{11, 5}));
  EXPECT_TRUE(bounding_box(Geometry{}).empty());
}

TEST(Geometry, PointLocationNamesFileLineLoopAndPoint) {
  Loop l = marked_square();
  EXPECT_EQ(point_location(l, 2), "naca.dat:5: body 'main' point 2");
  l.source_line.clear();
  EXPECT_EQ(point_location(l, 2), "naca.dat: body 'main' point 2");
  l.source.clear();
  EXPECT_EQ(point_location(l, 2), "body 'main' point 2");
}

TEST(Geometry, MarkerIdsAreAddedOnce) {
  Geometry g;
  EXPECT_EQ(g.marker_id("wall"), 0);
  EXPECT_EQ(g.marker_id("farfield"), 1);
  EXPECT_EQ(g.marker_id("wall"), 0);
  EXPECT_EQ(g.markers.size(), 2u);
}
