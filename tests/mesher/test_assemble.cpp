#include "hymesh/assemble.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "hymesh/carve.hpp"
#include "hymesh/error.hpp"
#include "hymesh/plot.hpp"
#include "hymesh/stitch.hpp"
#include "hymesh/validity.hpp"
#include "png_image.hpp"
#include "stitch_fixture.hpp"

namespace hymesh {
namespace {

// The three parts of a hybrid mesh around a circle, made the way the mesher makes them: viscous
// rings, a background refined toward the viscous front and carved, and the stitch between.
struct ThreeParts {
  test::Rings rings;
  CarveResult carved;
  StitchResult stitch;
  Geometry geometry;
  double domain_area = 0.0;
};

ThreeParts three_parts(bool mark_background, bool steiner = true) {
  ThreeParts p;
  const int n = 96;
  p.rings = test::viscous_rings({0.0, 0.0}, {0.5, 0.505, 0.512, 0.522, 0.536, 0.556}, n);
  auto refine = [](const test::Leaf& b, int level) {
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
    const double h = b.x1 - b.x0;
    return level < 3 && std::abs(std::hypot(cx, cy) - 0.556) < 2.0 * h + 0.25 * level;
  };
  Mesh bg = test::voxel_mesh(test::quadtree_leaves(-2.0, 2.0, 16, refine));
  if (!mark_background) {
    bg.boundary.clear();
    bg.markers.clear();
  }
  std::vector<std::vector<Vec2>> barriers(2);
  for (Index v : p.rings.front) barriers[0].push_back(p.rings.mesh.points[v]);
  for (Index v : p.rings.wall) barriers[1].push_back(p.rings.mesh.points[v]);
  p.carved = carve_background(bg, barriers, {0.5});
  GapBuilder gap;
  gap.add(p.carved.kept, p.carved.fronts, p.carved.front_boundary);
  const std::vector<std::vector<Index>> viscous_fronts{p.rings.front};
  gap.add(p.rings.mesh, viscous_fronts);
  p.stitch = gap.stitch({.steiner = steiner});

  // The case's geometry: a box with four named sides and the wall.
  Loop outer;
  outer.name = "outer";
  outer.is_outer = true;
  outer.points = {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
  outer.segment_marker = {p.geometry.marker_id("symmetry"), p.geometry.marker_id("outflow"),
                          p.geometry.marker_id("farfield"), p.geometry.marker_id("inflow")};
  Loop body;
  body.name = "body 'circle'";
  for (Index v : p.rings.wall) body.points.push_back(p.rings.mesh.points[v]);
  body.segment_marker.assign(body.points.size(), p.geometry.marker_id("wall"));
  p.geometry.loops = {outer, body};
  p.domain_area = 16.0 + test::polygon_area(body.points);
  return p;
}

Index count_marker(const Mesh& m, const char* name) {
  const int id = m.find_marker(name);
  Index k = 0;
  for (const auto& e : m.boundary) k += e.marker == id;
  return k;
}

TEST(Assemble, ThreePartsMakeOneValidMeshInEveryForm) {
  const ThreeParts p = three_parts(/*mark_background=*/false);
  const Mesh* parts[] = {&p.rings.mesh, &p.carved.kept, &p.stitch.mesh};
  for (MeshForm form : {MeshForm::polygon, MeshForm::mixed, MeshForm::triangles}) {
    SCOPED_TRACE(std::string(mesh_form_name(form)));
    const Mesh m = assemble_mesh(parts, {.form = form, .geometry = &p.geometry});
    const ValidityReport v = check_mesh(m);
    EXPECT_TRUE(v.ok(1e-10)) << v.summary();
    EXPECT_LT(v.area_relative_error, 1e-10);
    double area = 0.0;
    for (Index c = 0; c < m.num_cells(); ++c) area += cell_area(m, c);
    EXPECT_NEAR(area, p.domain_area, 1e-10 * p.domain_area);
    EXPECT_EQ(count_marker(m, "wall"), 96);
    for (const char* side : {"symmetry", "outflow", "farfield", "inflow"}) EXPECT_EQ(count_marker(m, side), 16) << side;
    EXPECT_EQ(m.boundary.size(), 96u + 64u);
    std::array<Index, kNumRegions> per_region{};
    Index big = 0, non_triangles = 0;
    for (Index c = 0; c < m.num_cells(); ++c) {
      ++per_region[static_cast<std::size_t>(m.cell_region[c])];
      big += m.cell_size(c) > 4;
      non_triangles += m.cell_size(c) > 3;
    }
    if (form == MeshForm::polygon) {
      EXPECT_EQ(per_region[static_cast<int>(Region::viscous)], p.rings.mesh.num_cells());
      EXPECT_EQ(per_region[static_cast<int>(Region::background)], p.carved.kept.num_cells());
      EXPECT_EQ(per_region[static_cast<int>(Region::stitch)], p.stitch.mesh.num_cells());
      EXPECT_GT(big, 0);  // voxels with hanging nodes
      // Nodes merged: every stitch front node is shared with a voxel or a ring node.
      EXPECT_EQ(m.num_points(), p.rings.mesh.num_points() + p.carved.kept.num_points() + p.stitch.num_steiner);
    }
    if (form == MeshForm::mixed) {
      EXPECT_EQ(big, 0);
    }
    if (form == MeshForm::triangles) {
      EXPECT_EQ(non_triangles, 0);
    }
  }
}

TEST(Assemble, BackgroundMarkersCarryOverWithoutGeometry) {
  // The background's own box markers and the rings' wall markers suffice.
  const ThreeParts p = three_parts(/*mark_background=*/true);
  const Mesh* parts[] = {&p.rings.mesh, &p.carved.kept, &p.stitch.mesh};
  const Mesh m = assemble_mesh(parts);
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok(1e-10)) << v.summary();
  EXPECT_EQ(count_marker(m, "farfield"), 64);
  EXPECT_EQ(count_marker(m, "wall"), 96);
  // Without the rings' wall markers and no geometry, the wall edges are unmarked: refused.
  test::Rings bare = p.rings;
  bare.mesh.boundary.clear();
  const Mesh* unmarked[] = {&bare.mesh, &p.carved.kept, &p.stitch.mesh};
  EXPECT_THROW(assemble_mesh(unmarked), InputError);
}

TEST(Assemble, GapReachingTheOuterBoundaryKeepsItsMarkers) {
  // A body so close to the box's right side that the removed voxels reach it: the stitch carries
  // the box edges of the gap (CarveResult::front_boundary) with the background's marker.
  Mesh bg = test::voxel_mesh(test::quadtree_leaves(-1.0, 1.0, 16, [](const test::Leaf&, int) { return false; }),
                             "outflow");
  const auto body = test::circle_cw({0.8, 0.05}, 0.15, 40);
  const std::vector<std::vector<Vec2>> barriers{body};
  const CarveResult carved = carve_background(bg, barriers, {0.5});
  ASSERT_FALSE(carved.front_boundary.empty());
  GapBuilder gap;
  gap.add(carved.kept, carved.fronts, carved.front_boundary);
  gap.add(barriers);
  const StitchResult stitch = gap.stitch();
  Geometry g;
  Loop wall;
  wall.points = body;
  wall.segment_marker.assign(body.size(), g.marker_id("wall"));
  g.loops = {wall};
  const Mesh* parts[] = {&carved.kept, &stitch.mesh};
  const Mesh m = assemble_mesh(parts, {.geometry = &g});
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok(1e-10)) << v.summary();
  EXPECT_EQ(count_marker(m, "wall"), 40);
  EXPECT_EQ(count_marker(m, "outflow"), 64);
  EXPECT_NEAR(v.cell_area, 4.0 + test::polygon_area(body), 1e-12);
}

TEST(Assemble, OuterLoopInsideTheBackgroundBox) {
  // The root box larger than the outer boundary (a circle): the outer loop is a barrier, the voxels
  // beyond it are enclosed, and the stitch fills the gap up to the outer loop as well.
  const Mesh bg = test::voxel_mesh(test::quadtree_leaves(-2.0, 2.0, 32, [](const test::Leaf&, int) { return false; }));
  auto outer = test::circle_cw({0.0, 0.0}, 1.8, 120);
  std::reverse(outer.begin(), outer.end());  // counter-clockwise: the domain inside
  const auto body = test::circle_cw({0.1, 0.0}, 0.4, 40);
  GapFronts fronts;
  fronts.exposed_loops = {outer, body};
  const CarvedStitch cs = carve_and_stitch(bg, fronts.exposed_loops, fronts);
  EXPECT_TRUE(cs.carved.front_boundary.empty());
  EXPECT_EQ(cs.carved.fronts.size(), 2u);
  EXPECT_GE(cs.stitch.min_angle_deg, 20.0);
  Geometry g;
  Loop o, w;
  o.points = outer;
  o.is_outer = true;
  o.segment_marker.assign(outer.size(), g.marker_id("farfield"));
  w.points = body;
  w.segment_marker.assign(body.size(), g.marker_id("wall"));
  g.loops = {o, w};
  const Mesh* parts[] = {&cs.carved.kept, &cs.stitch.mesh};
  for (MeshForm form : {MeshForm::polygon, MeshForm::triangles}) {
    const Mesh m = assemble_mesh(parts, {.form = form, .geometry = &g});
    const ValidityReport v = check_mesh(m);
    EXPECT_TRUE(v.ok(1e-10)) << v.summary();
    EXPECT_NEAR(v.cell_area, test::polygon_area(outer) + test::polygon_area(body), 1e-12);
    EXPECT_EQ(count_marker(m, "farfield"), 120);
    EXPECT_EQ(count_marker(m, "wall"), 40);
  }
}

TEST(Assemble, PicturesOfTheStitchedExample) {
  // Pictures for people (region colours as in the thesis), into HYMESH_PICTURE_DIR when it is
  // set, else into a scratch folder: either way the assembled mesh is valid and every picture is
  // a PNG of the asked size with the three regions' colours in it.
  const char* asked = std::getenv("HYMESH_PICTURE_DIR");
  const std::filesystem::path dir =
      asked ? std::filesystem::path(asked) : std::filesystem::temp_directory_path() / "hymesh_assemble_pictures";
  std::filesystem::create_directories(dir);
  for (bool steiner : {false, true}) {
    const ThreeParts p = three_parts(true, steiner);
    const Mesh* parts[] = {&p.rings.mesh, &p.carved.kept, &p.stitch.mesh};
    const Mesh m = assemble_mesh(parts);
    EXPECT_TRUE(check_mesh(m).ok()) << (steiner ? "with" : "without") << " Steiner points";
    const std::string tag = steiner ? "steiner" : "plain";
    PlotOptions o;
    o.title = "stitched example (" + tag + "): viscous green, background red, stitch blue";
    o.width = 800;
    const auto full = dir / ("assemble_" + tag + "_full.png");
    write_mesh_png(full, m, o);
    o.window = PlotWindow{0.2, 0.8, 0.1, 0.6};
    o.width = 1200;
    const auto zoom = dir / ("assemble_" + tag + "_zoom.png");
    write_mesh_png(zoom, m, o);
    EXPECT_EQ(read_png(full).width, 800);
    const RgbImage img = read_png(zoom);
    EXPECT_EQ(img.width, 1200);
    // Each region's fill is the dominant channel somewhere in the zoom.
    bool green = false, red = false, blue = false;
    for (int y = 0; y < img.height; y += 2)
      for (int x = 0; x < img.width; x += 2) {
        const auto c = img.pixel(x, y);
        green = green || (c[1] > c[0] + 40 && c[1] > c[2] + 40);
        red = red || (c[0] > c[1] + 40 && c[0] > c[2] + 40);
        blue = blue || (c[2] > c[0] + 40 && c[2] > c[1] + 40);
      }
    EXPECT_TRUE(green && red && blue) << tag << ": green " << green << " red " << red << " blue " << blue;
  }
  if (!asked) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hymesh
