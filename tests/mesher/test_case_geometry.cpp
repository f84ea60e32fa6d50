#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"

using namespace hymesh;

namespace {

// A 2 x 1 rectangle held in memory, its file name pointing nowhere: the geometry must come from
// the held loop. The top segment names its own boundary.
RawLoop rectangle() {
  RawLoop r;
  r.points = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  r.lines = {1, 2, 3, 4};
  r.segment_names = {"", "", "lid", ""};
  return r;
}

Case one_body_case() {
  Case c;
  CaseBody b;
  b.name = "block";
  b.file = "/nonexistent/block.dat";
  b.loop = rectangle();
  b.first_height = 1e-3;
  c.bodies.push_back(b);
  return c;
}

}  // namespace

TEST(CaseGeometry, HeldLoopsNeedNoFileAndKeepTheirSegmentNames) {
  const Case c = one_body_case();
  const Geometry g = build_geometry(c);
  ASSERT_EQ(g.loops.size(), 2u);
  EXPECT_TRUE(g.loops[0].is_outer);
  const Loop& body = g.loops[1];
  EXPECT_EQ(body.name, "body 'block'");
  EXPECT_EQ(body.points, rectangle().points);
  EXPECT_EQ(body.source, "/nonexistent/block.dat");
  EXPECT_EQ(body.source_line, rectangle().lines);
  EXPECT_EQ(body.first_height, 1e-3);
  std::vector<std::string> names;
  for (int m : body.segment_marker) names.push_back(g.markers[m]);
  EXPECT_EQ(names, (std::vector<std::string>{"wall", "wall", "lid", "wall"}));
}

// Scale about the origin, then rotation, then translation.
TEST(CaseGeometry, BodiesAreScaledThenRotatedThenTranslated) {
  Case c = one_body_case();
  c.bodies[0].scale = 3.0;
  c.bodies[0].rotation_deg = 90.0;
  c.bodies[0].translation = {10.0, 0.0};
  const Geometry g = build_geometry(c);
  // (2, 1) -> (6, 3) -> (-3, 6) -> (7, 6).
  EXPECT_NEAR(g.loops[1].points[2].x, 7.0, 1e-14);
  EXPECT_NEAR(g.loops[1].points[2].y, 6.0, 1e-14);
}

// The circle: `segments` points at distance chords from the bodies' box centre (or the given
// centre), the chord being the bodies' x-extent unless set.
TEST(CaseGeometry, CircleOuterBoundaryAtDistanceInChords) {
  Case c = one_body_case();
  c.outer.kind = OuterBoundary::Kind::circle;
  c.outer.distance = 5.0;
  c.outer.segments = 40;
  Geometry g = build_geometry(c);
  EXPECT_DOUBLE_EQ(case_chord(c, g), 2.0);
  const Loop& o = g.loops[0];
  ASSERT_EQ(o.points.size(), 40u);
  for (const Vec2 p : o.points) EXPECT_NEAR(norm(p - Vec2{1.0, 0.5}), 10.0, 1e-12);
  for (int m : o.segment_marker) EXPECT_EQ(g.markers[m], "farfield");
  // Counter-clockwise: the domain on the left of the outer loop.
  double area = 0.0;
  for (std::size_t i = 0; i < o.points.size(); ++i) area += cross(o.points[i], o.points[(i + 1) % o.points.size()]);
  EXPECT_GT(area, 0.0);

  c.chord = 0.5;
  c.outer.center = Vec2{-3.0, 4.0};
  c.outer.segments = 0;  // the default count
  g = build_geometry(c);
  EXPECT_EQ(g.loops[0].points.size(), 128u);
  for (const Vec2 p : g.loops[0].points) EXPECT_NEAR(norm(p - Vec2{-3.0, 4.0}), 2.5, 1e-12);
}

// The box: the bodies' box grown by distance chords, `segments` per side, each side its own
// marker where one is named.
TEST(CaseGeometry, BoxOuterBoundaryWithSideMarkers) {
  Case c = one_body_case();
  c.outer.kind = OuterBoundary::Kind::box;
  c.outer.distance = 1.0;
  c.outer.segments = 3;
  c.outer.left = "inflow";
  c.outer.right = "outflow";
  const Geometry g = build_geometry(c);
  const Loop& o = g.loops[0];
  ASSERT_EQ(o.points.size(), 12u);
  const Box b = bounding_box(o);
  EXPECT_EQ(b.lo, (Vec2{-2.0, -2.0}));
  EXPECT_EQ(b.hi, (Vec2{4.0, 3.0}));
  // Bottom, right, top, left, counter-clockwise from the lower-left corner.
  const std::vector<std::string> side{"farfield", "outflow", "farfield", "inflow"};
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(g.markers[o.segment_marker[i]], side[i / 3]) << i;
  EXPECT_EQ(o.points[0], b.lo);
  EXPECT_EQ(o.points[3], (Vec2{b.hi.x, b.lo.y}));
}

TEST(CaseGeometry, OuterBoundaryFromAHeldLoop) {
  Case c = one_body_case();
  c.bodies[0].translation = {10.0, 10.0};
  c.outer.kind = OuterBoundary::Kind::file;
  c.outer.file = "/nonexistent/outer.dat";
  RawLoop outer;
  outer.points = {{0, 0}, {30, 0}, {30, 30}, {0, 30}};
  outer.segment_names = {"", "outflow", "", ""};
  c.outer.loop = outer;
  const Geometry g = build_geometry(c);
  EXPECT_TRUE(g.loops[0].is_outer);
  EXPECT_EQ(g.loops[0].points, outer.points);
  EXPECT_EQ(g.markers[g.loops[0].segment_marker[1]], "outflow");
  EXPECT_EQ(g.markers[g.loops[0].segment_marker[0]], "farfield");
}

// Per-point factors must match the body's points.
TEST(CaseGeometry, LayerFactorsOfTheWrongLengthAreRefused) {
  Case c = one_body_case();
  c.bodies[0].layer_scale = {1.0, 0.5};
  try {
    build_geometry(c);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "/nonexistent/block.dat");
    EXPECT_NE(std::string(e.what()).find("2 layer factors"), std::string::npos) << e.what();
  }
  c.bodies[0].layer_scale = {1.0, 0.5, 0.25, 0.125};
  EXPECT_EQ(build_geometry(c).loops[1].layer_scale, c.bodies[0].layer_scale);
}

// A body file holding several loops gives several bodies, named after the body with -1, -2, ...
// in file order, each placed as the body says and marked with its boundary.
TEST(CaseGeometry, BodyFileOfSeveralLoopsGivesSeveralBodies) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hymesh_test_two_loops";
  std::filesystem::create_directories(dir);
  {
    std::ofstream os(dir / "pair.dat");
    os << "0 0\n1 0\n1 1\n0 1\n\n3 0\n4 0\n4 1\n3 1\n";
  }
  const Case c = parse_case("[[body]]\nfile = \"pair.dat\"\nname = \"pair\"\ntranslation = [0, 10]\n"
                            "boundary = \"hull\"\n",
                            dir / "case.toml");
  const Geometry g = build_geometry(c);
  std::vector<const Loop*> bodies;
  for (const Loop& l : g.loops)
    if (!l.is_outer) bodies.push_back(&l);
  ASSERT_EQ(bodies.size(), 2u);
  EXPECT_EQ(bodies[0]->name, "body 'pair-1'");
  EXPECT_EQ(bodies[1]->name, "body 'pair-2'");
  EXPECT_EQ(bodies[1]->points.front(), (Vec2{3, 10}));
  EXPECT_EQ(g.markers[bodies[1]->segment_marker.front()], "hull");
  EXPECT_EQ(bodies[1]->source_line.front(), 6);
  std::filesystem::remove_all(dir);
}

// one_loop_per_body splits a several-loop body file into bodies holding one loop each, named
// as build_geometry names the loops, so that the geometry is the same either way.
TEST(CaseGeometry, OneLoopPerBodySplitsSeveralLoopFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hymesh_test_one_loop_per_body";
  std::filesystem::create_directories(dir);
  {
    std::ofstream os(dir / "pair.dat");
    os << "0 0\n1 0\n1 1\n0 1\nsecond\n3 0\n4 0\n4 1\n3 1\n";
  }
  const Case c = parse_case("[[body]]\nfile = \"pair.dat\"\nfirst_height = 0.01\n", dir / "case.toml");
  const Case split = one_loop_per_body(c);
  ASSERT_EQ(split.bodies.size(), 2u);
  EXPECT_EQ(split.bodies[0].name, "pair-1");
  EXPECT_EQ(split.bodies[1].name, "pair-2");
  ASSERT_TRUE(split.bodies[1].loop.has_value());
  EXPECT_EQ(split.bodies[1].loop->points.front(), (Vec2{3, 0}));
  EXPECT_EQ(split.bodies[1].first_height, 0.01);
  const Geometry a = build_geometry(c), b = build_geometry(split);
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (std::size_t k = 0; k < a.loops.size(); ++k) {
    EXPECT_EQ(a.loops[k].name, b.loops[k].name);
    EXPECT_EQ(a.loops[k].points, b.loops[k].points);
  }
  Case factors = c;
  factors.bodies[0].layer_scale.assign(4, 1.0);
  try {
    (void)one_loop_per_body(factors);
    ADD_FAILURE() << "factors for a several-loop file were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pair.dat"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}
