#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/geometry_check.hpp"

using namespace hymesh;

namespace {
const std::string kCases = std::string(HYMESH_SOURCE_DIR) + "/cases/";

std::string error_of(const std::string& text) {
  try {
    parse_case(text, kCases + "naca0012/case.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CaseFile, ShippedCasesReadAndValidate) {
  for (const char* name : {"naca0012", "rae2822", "30p30n"}) {
    SCOPED_TRACE(name);
    const Case c = read_case(kCases + name);
    EXPECT_EQ(c.name, name);
    EXPECT_EQ(c.outer.kind, OuterBoundary::Kind::circle);
    EXPECT_DOUBLE_EQ(c.outer.distance, 100.0);
    Geometry g = build_geometry(c);
    const GeometryReport r = validate_geometry(g);
    EXPECT_EQ(r.loops, static_cast<Index>(c.bodies.size()) + 1);
    EXPECT_TRUE(g.loops[0].is_outer);
    // The far field: radius 100 chords about the bodies' box centre.
    const Box outer = bounding_box(g.loops[0]);
    EXPECT_NEAR(outer.width(), 200.0 * case_chord(c, g), 1e-9 * outer.width());
    for (std::size_t k = 1; k < g.loops.size(); ++k) {
      EXPECT_EQ(loop_orientation(g.loops[k]), -1);
      EXPECT_GT(g.loops[k].first_height, 0.0);
      EXPECT_EQ(g.markers[g.loops[k].segment_marker[0]], "wall");
    }
    EXPECT_FALSE(c.zoom.empty());
  }
}

TEST(CaseFile, PlacementOfBodies) {
  const std::string text = R"(
[[body]]
file = "naca0012_blunt.dat"
scale = 2.0
rotation = 90.0
translation = [1.0, -1.0]
boundary = "airfoil"
[outer]
type = "box"
distance = 5
left = "inflow"
right = "outflow"
)";
  const Case c = parse_case(text, kCases + "naca0012/case.toml");
  const Geometry g = build_geometry(c);
  // (1, 0.00126) -> scaled (2, 0.00252) -> rotated 90 deg (-0.00252, 2) -> (0.99748, 1).
  const Vec2 p = g.loops[1].points[0];
  EXPECT_NEAR(p.x, 1.0 - 0.00252, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_EQ(g.markers[g.loops[1].segment_marker[0]], "airfoil");
  // Box outer boundary, 5 chords (the body's x-extent, 0.24 after rotation) around the body.
  const Box b = bounding_box(g.loops[0]), body = bounding_box(g.loops[1]);
  EXPECT_NEAR(b.lo.x, body.lo.x - 5 * body.width(), 1e-12);
  bool inflow = false, outflow = false, farfield = false;
  for (int m : g.loops[0].segment_marker) {
    inflow = inflow || g.markers[m] == "inflow";
    outflow = outflow || g.markers[m] == "outflow";
    farfield = farfield || g.markers[m] == "farfield";
  }
  EXPECT_TRUE(inflow && outflow && farfield);
}

TEST(CaseFile, SpacingBoxesAndMeshOptions) {
  const std::string text = R"(
[[body]]
file = "naca0012_blunt.dat"
[[spacing_box]]
min = [1.0, -0.1]
max = [3.0, 0.1]
spacing = [0.05, 0.01]
angle = 10
[[spacing_box]]
min = [0, 0]
max = [1, 1]
spacing = 0.2
[mesh]
aspect_ratio_limit = 1
min_spacing = 1e-3
output = "triangles"
formats = ["h5", "su2"]
extent = "exact"
corner_gradation = false
[[zoom]]
name = "te"
min = [0.9, -0.1]
max = [1.1, 0.1]
)";
  const Case c = parse_case(text, kCases + "naca0012/case.toml");
  ASSERT_EQ(c.spacing_boxes.size(), 2u);
  EXPECT_DOUBLE_EQ(c.spacing_boxes[0].h_across, 0.01);
  EXPECT_DOUBLE_EQ(c.spacing_boxes[0].angle_deg, 10.0);
  EXPECT_DOUBLE_EQ(c.spacing_boxes[1].h_along, 0.2);
  EXPECT_EQ(c.mesh.output, OutputForm::triangles);
  EXPECT_EQ(c.mesh.formats.size(), 2u);
  EXPECT_EQ(c.mesh.segment_metric.extent.kind, ExtentKind::exact);
  EXPECT_FALSE(c.mesh.tree.corner_gradation);
  EXPECT_DOUBLE_EQ(c.mesh.tree.aspect_ratio_limit, 1.0);
  ASSERT_EQ(c.zoom.size(), 1u);
  EXPECT_EQ(c.zoom[0].name, "te");
}

TEST(CaseFile, IntegersBeyondADoublesPrecisionAreNumbers) {
  // 11111111114444446 has no exact double: toml++ gives no double for it, and the reader took
  // that for one (std::bad_optional_access, found by fuzz_case). It reads as the nearest double.
  const Case c = parse_case("[[body]]\nfile = \"a.dat\"\nscale = 3\n[[zoom]]\nmin = [-1, 0]\n"
                            "max = [0.25, 11111111114444446]\n",
                            kCases + "naca0012/case.toml");
  ASSERT_EQ(c.zoom.size(), 1u);
  EXPECT_EQ(c.zoom[0].box.lo, (Vec2{-1.0, 0.0}));
  EXPECT_EQ(c.zoom[0].box.hi, (Vec2{0.25, 11111111114444446.0}));
  ASSERT_EQ(c.bodies.size(), 1u);
  EXPECT_EQ(c.bodies[0].scale, 3.0);
}

// A box of finite corners whose sides overflow (a zoom window from -1e308 to 1e308) is refused
// at its line, with its corners: a picture of it was drawn with a NaN scale and no cell.
TEST(CaseFile, BoxesWhoseSidesOverflowAreRefused) {
  const std::string e = error_of("[[body]]\nfile = \"a.dat\"\n[[zoom]]\nname = \"huge\"\n"
                                 "min = [-1e308, 0]\nmax = [1e308, 1]\n");
  EXPECT_NE(e.find("case.toml:3: [[zoom]]: min [-1e+308, 0] and max [1e+308, 1] are too far apart"),
            std::string::npos) << e;
  EXPECT_NO_THROW(parse_case("[[body]]\nfile = \"a.dat\"\n[[zoom]]\nmin = [-1e307, 0]\nmax = [1e307, 1]\n",
                             kCases + "naca0012/case.toml"));
}

TEST(CaseFile, ErrorsNameFileLineAndKey) {
  std::string e = error_of("[[body]]\nfile = \"a.dat\"\nscal = 2\n");
  EXPECT_NE(e.find("case.toml:3: unknown key 'scal' in [[body]]"), std::string::npos) << e;
  e = error_of("[[body]]\nfile = \"a.dat\"\n[mesh]\noutput = \"hexes\"\n");
  EXPECT_NE(e.find("case.toml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("polygon, mixed or triangles"), std::string::npos) << e;
  e = error_of("[[body]]\nfile = \"a.dat\"\nscale = -1\n");
  EXPECT_NE(e.find("'scale' must be positive"), std::string::npos) << e;
  e = error_of("[[body]]\nfile = \"a.dat\"\n[outer]\ntype = \"ellipse\"\n");
  EXPECT_NE(e.find("circle, box or file"), std::string::npos) << e;
  e = error_of("[[body]]\nfile = \"a.dat\"\n[mesh]\naspect_ratio_limit = 0.5\n");
  EXPECT_NE(e.find("aspect_ratio_limit"), std::string::npos) << e;
  e = error_of("name = \"x\"\n");
  EXPECT_NE(e.find("no [[body]]"), std::string::npos) << e;
  // Only a loop-file domain may go without bodies.
  e = error_of("[outer]\ntype = \"box\"\n");
  EXPECT_NE(e.find("no [[body]]"), std::string::npos) << e;
  EXPECT_NO_THROW(parse_case("[outer]\ntype = \"file\"\nfile = \"channel.dat\"\n", kCases + "ramp30/case.toml"));
  e = error_of("[[body]\nfile = 1\n");  // TOML syntax error
  EXPECT_NE(e.find("case.toml:1:"), std::string::npos) << e;
  e = error_of("[[body]]\nfile = \"a.dat\"\nunknown_top = 1\n[mesh]\n");
  EXPECT_NE(e.find("unknown key 'unknown_top'"), std::string::npos) << e;
  // A missing geometry file is named when the geometry is built.
  const Case c = parse_case("[[body]]\nfile = \"missing.dat\"\n", kCases + "naca0012/case.toml");
  try {
    build_geometry(c);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("missing.dat"), std::string::npos);
  }
}

// The adaptation loop's in-memory per-point factors reach the body's loop, one per point of
// the file's loop; another count is an error naming the file.
TEST(CaseFile, PerPointLayerFactorsReachTheLoop) {
  Case c = read_case(kCases + "naca0012_sharp");
  const Geometry plain = build_geometry(c);
  const Loop& body = plain.loops[0].is_outer ? plain.loops[1] : plain.loops[0];
  ASSERT_TRUE(body.first_height_scale.empty());
  const std::size_t n = body.points.size();
  c.bodies[0].first_height_scale.assign(n, 2.0);
  c.bodies[0].layer_scale.assign(n, 0.5);
  const Geometry scaled = build_geometry(c);
  const Loop& s = scaled.loops[0].is_outer ? scaled.loops[1] : scaled.loops[0];
  EXPECT_EQ(s.first_height_scale, std::vector<double>(n, 2.0));
  EXPECT_EQ(s.layer_scale, std::vector<double>(n, 0.5));
  for (auto* factors : {&c.bodies[0].first_height_scale, &c.bodies[0].layer_scale}) {
    const std::vector<double> good = *factors;
    factors->assign(n + 1, 1.0);
    try {
      build_geometry(c);
      ADD_FAILURE() << "a wrong count of factors was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("naca0012_sharp_tmr.dat"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("factors"), std::string::npos) << e.what();
    }
    *factors = good;
  }
}
