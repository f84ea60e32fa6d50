#include "hymesh/stitch.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "hymesh/carve.hpp"
#include "hymesh/error.hpp"
#include "hymesh/plot.hpp"
#include "hymesh/predicates.hpp"
#include "stitch_fixture.hpp"

namespace hymesh {
namespace {

using Loops = std::vector<std::vector<Index>>;

// A counter-clockwise square front with `per_side` edges per side around the gap.
std::vector<Index> add_square(std::vector<Vec2>& pts, double half, int per_side) {
  std::vector<Index> loop;
  const Vec2 corner[4] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < per_side; ++i) {
      const double t = static_cast<double>(i) / per_side;
      loop.push_back(static_cast<Index>(pts.size()));
      pts.push_back(corner[s] + t * (corner[(s + 1) % 4] - corner[s]));
    }
  return loop;
}

std::vector<Index> add_polygon(std::vector<Vec2>& pts, const std::vector<Vec2>& poly) {
  std::vector<Index> loop;
  for (Vec2 p : poly) {
    loop.push_back(static_cast<Index>(pts.size()));
    pts.push_back(p);
  }
  return loop;
}

double loop_area(const std::vector<Vec2>& pts, const std::vector<Index>& loop) {
  std::vector<Vec2> p;
  for (Index v : loop) p.push_back(pts[v]);
  return test::polygon_area(p);
}

// Asserts the stitch is a valid conforming triangulation of the gap: CCW triangles, each front edge
// an edge of exactly one triangle (on its left, never split), every other edge shared by two
// triangles in opposite directions, and the area of the gap.
void expect_conforming(const StitchResult& r, const Loops& loops, double gap_area) {
  const Mesh& m = r.mesh;
  std::map<std::pair<Index, Index>, int> directed;
  double area = 0.0;
  for (Index c = 0; c < m.num_cells(); ++c) {
    ASSERT_EQ(m.cell_size(c), 3);
    const auto t = m.cell(c);
    EXPECT_GT(orient2d(m.points[t[0]], m.points[t[1]], m.points[t[2]]), 0) << "triangle " << c;
    EXPECT_EQ(m.cell_region[c], Region::stitch);
    area += cell_area(m, c);
    for (int i = 0; i < 3; ++i) ++directed[{t[i], t[(i + 1) % 3]}];
  }
  std::set<std::pair<Index, Index>> front;
  for (const auto& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) front.insert({loop[i], loop[(i + 1) % loop.size()]});
  for (const auto& e : front) EXPECT_EQ(directed[e], 1) << "front edge " << e.first << "-" << e.second;
  for (const auto& [e, count] : directed) {
    EXPECT_EQ(count, 1);
    const bool is_front = front.contains(e);
    const bool has_twin = directed.contains({e.second, e.first});
    EXPECT_NE(is_front, has_twin) << "edge " << e.first << "-" << e.second;
  }
  EXPECT_NEAR(area, gap_area, 1e-12 * gap_area);
}

// The gap between a square voxel-like front and a circle front of about the same spacing.
struct SquareCircle {
  std::vector<Vec2> pts;
  Loops loops;
  double area = 0.0;
};

SquareCircle square_circle(double half, int per_side, double radius, int n) {
  SquareCircle s;
  s.loops.push_back(add_square(s.pts, half, per_side));
  s.loops.push_back(add_polygon(s.pts, test::circle_cw({0.05, -0.03}, radius, n)));
  s.area = loop_area(s.pts, s.loops[0]) + loop_area(s.pts, s.loops[1]);
  return s;
}

TEST(Stitch, PlainCdtAddsNoPointAndConforms) {
  const SquareCircle s = square_circle(2.0, 16, 1.0, 25);
  StitchOptions o;
  o.steiner = false;
  const StitchResult r = stitch_gap(s.pts, s.loops, o);
  EXPECT_EQ(r.num_steiner, 0);
  EXPECT_EQ(r.mesh.num_points(), static_cast<Index>(s.pts.size()));
  // Euler: a gap with one hole has exactly as many triangles as front nodes when no point is added.
  EXPECT_EQ(r.mesh.num_cells(), static_cast<Index>(s.pts.size()));
  expect_conforming(r, s.loops, s.area);
  std::printf("square/circle gap, no Steiner: %d triangles, min angle %.2f deg, %d below 20\n",
              r.mesh.num_cells(), r.min_angle_deg, r.below_target);
}

TEST(Stitch, SteinerPointsReachTheMinimumAngleOnWellGradedFronts) {
  const SquareCircle s = square_circle(2.0, 16, 1.0, 25);
  const StitchResult plain = stitch_gap(s.pts, s.loops, {.steiner = false});
  const StitchResult r = stitch_gap(s.pts, s.loops);
  EXPECT_GT(r.num_steiner, 0);
  EXPECT_FALSE(r.hit_cap);
  expect_conforming(r, s.loops, s.area);
  EXPECT_GE(r.min_angle_deg, 20.0);
  EXPECT_EQ(r.below_target, 0);
  EXPECT_LT(plain.min_angle_deg, 20.0);  // the refinement had work to do
  std::printf("square/circle gap: min angle %.2f deg without Steiner, %.2f deg with %d Steiner points\n",
              plain.min_angle_deg, r.min_angle_deg, r.num_steiner);
}

TEST(Stitch, SizeFieldGradesAWideGap) {
  // Fine inner front (h = 0.05) in a coarse square (h = 0.5): the triangles grow away from the
  // circle, and none exceeds about size_ratio times the interpolated front spacing.
  const SquareCircle s = square_circle(2.0, 8, 0.5, 63);
  const StitchResult r = stitch_gap(s.pts, s.loops);
  expect_conforming(r, s.loops, s.area);
  EXPECT_GE(r.min_angle_deg, 20.0);
  double near_max = 0.0, far_min = 1e9;
  for (Index c = 0; c < r.mesh.num_cells(); ++c) {
    const Vec2 x = cell_centroid(r.mesh, c);
    const double d = norm(x - Vec2{0.05, -0.03});
    const double len = std::sqrt(2.0 * cell_area(r.mesh, c));
    if (d < 0.6) near_max = std::max(near_max, len);
    if (d > 1.6) far_min = std::min(far_min, len);
  }
  EXPECT_LT(near_max, far_min);  // small at the fine front, large at the coarse one
  std::printf("graded gap: %d triangles, %d Steiner, min angle %.2f deg\n", r.mesh.num_cells(),
              r.num_steiner, r.min_angle_deg);
}

TEST(Stitch, CarvedStaircaseFrontAroundACircle) {
  // The real configuration: voxels carved around a viscous front (circle), hanging nodes on the
  // staircase, stitched with and without Steiner points.
  const auto circle = test::circle_cw({0.0, 0.0}, 0.6, 64);
  auto refine = [](const test::Leaf& b, int level) {
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
    return level < 2 && std::abs(std::hypot(cx, cy) - 0.6) < 3.0 * (b.x1 - b.x0);
  };
  const Mesh bg = test::voxel_mesh(test::quadtree_leaves(-2.0, 2.0, 16, refine));
  const std::vector<std::vector<Vec2>> barriers{circle};
  const CarveResult carved = carve_background(bg, barriers, {0.5});
  ASSERT_EQ(carved.fronts.size(), 1u);
  GapBuilder gap;
  gap.add(carved.kept, carved.fronts);
  gap.add(barriers);
  ASSERT_EQ(gap.loops().size(), 2u);
  const double area = loop_area(gap.points(), gap.loops()[0]) + loop_area(gap.points(), gap.loops()[1]);
  const StitchResult plain = gap.stitch({.steiner = false});
  const StitchResult r = gap.stitch();
  expect_conforming(plain, gap.loops(), area);
  expect_conforming(r, gap.loops(), area);
  EXPECT_EQ(plain.num_steiner, 0);
  EXPECT_GE(r.min_angle_deg, plain.min_angle_deg);
  EXPECT_EQ(r.below_target, r.front_angle_limited + r.encroach_limited + r.unforced);
  EXPECT_EQ(r.unforced, 0);
  std::printf("carved staircase/circle: min angle %.2f deg (%d below 20) without Steiner; %.2f deg "
              "(%d below 20: %d front angles, %d encroaching) with %d Steiner points\n",
              plain.min_angle_deg, plain.below_target, r.min_angle_deg, r.below_target,
              r.front_angle_limited, r.encroach_limited, r.num_steiner);
}

TEST(Stitch, AirfoilFrontFinerThanTheVoxels) {
  // A NACA0012 front (cosine spacing: 0.0006 at the leading edge, 0.02 mid-chord) in voxels of
  // 1/32 carved with a wide tolerance: the gap has to grade from the fine front to the voxels.
  const auto airfoil = test::naca0012_cw(-0.5, 80);
  auto refine = [](const test::Leaf& b, int level) {
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
    return level < 3 && std::abs(cx) < 0.8 + 2.0 * (b.x1 - b.x0) && std::abs(cy) < 0.3 + 2.0 * (b.x1 - b.x0);
  };
  const Mesh bg = test::voxel_mesh(test::quadtree_leaves(-2.0, 2.0, 16, refine));
  const std::vector<std::vector<Vec2>> barriers{airfoil};
  const CarveResult carved = carve_background(bg, barriers, {1.0});
  ASSERT_EQ(carved.fronts.size(), 1u);
  GapBuilder gap;
  gap.add(carved.kept, carved.fronts);
  gap.add(barriers);
  const double area = loop_area(gap.points(), gap.loops()[0]) + loop_area(gap.points(), gap.loops()[1]);
  const StitchResult plain = gap.stitch({.steiner = false});
  const StitchResult r = gap.stitch();
  expect_conforming(plain, gap.loops(), area);
  expect_conforming(r, gap.loops(), area);
  EXPECT_LT(plain.min_angle_deg, 5.0);
  EXPECT_FALSE(r.hit_cap);
  EXPECT_EQ(r.below_target, r.front_angle_limited + r.encroach_limited + r.unforced);
  EXPECT_EQ(r.unforced, 0);
  // The only angles left below the target are forced by the fronts.
  EXPECT_GE(r.min_angle_deg, 20.0) << r.below_target << " below target";
  std::printf("airfoil gap: min angle %.2f deg (%d below 20) without Steiner; %.2f deg (%d below "
              "20: %d front angles, %d encroaching) with %d Steiner points, %d triangles\n",
              plain.min_angle_deg, plain.below_target, r.min_angle_deg, r.below_target,
              r.front_angle_limited, r.encroach_limited, r.num_steiner, r.mesh.num_cells());
  if (const char* dir = std::getenv("HYMESH_PICTURE_DIR")) {
    Mesh both = carved.kept;
    const Index offset = both.num_points();
    // The stitch uses the gap's own point ids; shift them after the voxel points for the picture.
    for (const Vec2 p : r.mesh.points) both.add_point(p);
    for (Index c = 0; c < r.mesh.num_cells(); ++c) {
      const auto t = r.mesh.cell(c);
      both.add_cell({t[0] + offset, t[1] + offset, t[2] + offset}, Region::stitch);
    }
    for (const auto& [name, window] :
         {std::pair<const char*, PlotWindow>{"airfoil", {-0.7, 0.7, -0.45, 0.45}},
          {"airfoil_le", {-0.56, -0.4, -0.07, 0.07}}, {"airfoil_te", {0.42, 0.58, -0.07, 0.07}}}) {
      PlotOptions o;
      o.window = window;
      o.width = 1400;
      o.title = std::string("stitch with Steiner points: ") + name;
      write_mesh_png(std::filesystem::path(dir) / (std::string("stitch_") + name + ".png"), both, o);
    }
  }
}

TEST(Stitch, RandomWavyBodiesInCarvedVoxels) {
  // Seeded wavy bodies (concave parts, fronts of uneven spacing) carved with tolerances from tight
  // to loose: every stitch conforms, every angle left below the target is accounted for, and
  // widening the gap removes the triangles the fronts forced.
  double worst_plain = 180.0, worst_steiner = 180.0, worst_widened = 180.0;
  Index limited_steiner = 0, limited_widened = 0, released = 0, unforced_steiner = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int n = 50 + static_cast<int>(100 * u(rng));
    const int waves = 2 + static_cast<int>(5 * u(rng));
    const double amp = 0.1 + 0.25 * u(rng), phase = 6.0 * u(rng);
    GapFronts fronts;
    fronts.exposed_loops.emplace_back();
    auto& body = fronts.exposed_loops.back();
    for (int i = 0; i < n; ++i) {
      const double t = -2.0 * std::numbers::pi * (i + 0.3 * u(rng)) / n;
      const double r = 0.7 * (1.0 + amp * std::sin(waves * t + phase));
      body.push_back({0.01 + r * std::cos(t), -0.02 + r * std::sin(t)});
    }
    auto refine = [](const test::Leaf& b, int level) {
      const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
      return level < 2 && std::hypot(cx, cy) < 1.3;
    };
    const Mesh bg = test::voxel_mesh(test::quadtree_leaves(-2.0, 2.0, 16, refine));
    const CarveOptions carve{0.05 + 0.9 * u(rng)};
    const auto plain = carve_and_stitch(bg, fronts.exposed_loops, fronts, carve, {.steiner = false}, 0);
    const auto steiner = carve_and_stitch(bg, fronts.exposed_loops, fronts, carve, {}, 0);
    const auto widened = carve_and_stitch(bg, fronts.exposed_loops, fronts, carve);
    for (const auto* r : {&plain, &steiner, &widened}) {
      GapBuilder gap;
      gap.add(r->carved.kept, r->carved.fronts);
      gap.add(fronts.exposed_loops);
      double area = 0.0;
      for (const auto& l : gap.loops()) area += loop_area(gap.points(), l);
      expect_conforming(r->stitch, gap.loops(), area);
      EXPECT_FALSE(r->stitch.hit_cap);
      EXPECT_EQ(r->stitch.below_target, r->stitch.front_angle_limited +
                                            r->stitch.encroach_limited + r->stitch.unforced);
    }
    // Voxel corners almost touching the body (the tightest tolerances) can leave unforced
    // triangles before widening; widening removes them.
    EXPECT_EQ(widened.stitch.unforced, 0);
    unforced_steiner += steiner.stitch.unforced;
    EXPECT_EQ(steiner.released, 0);
    EXPECT_LE(widened.stitch.limited_cells.size(), steiner.stitch.limited_cells.size());
    worst_plain = std::min(worst_plain, plain.stitch.min_angle_deg);
    worst_steiner = std::min(worst_steiner, steiner.stitch.min_angle_deg);
    worst_widened = std::min(worst_widened, widened.stitch.min_angle_deg);
    limited_steiner += steiner.stitch.below_target;
    limited_widened += widened.stitch.below_target;
    released += widened.released;
    if (const char* dir = std::getenv("HYMESH_PICTURE_DIR"); dir && seed == 9) {
      for (const auto* r : {&steiner, &widened}) {
        Mesh both = r->carved.kept;
        const Index offset = both.num_points();
        for (const Vec2 p : r->stitch.mesh.points) both.add_point(p);
        for (Index c = 0; c < r->stitch.mesh.num_cells(); ++c) {
          const auto t = r->stitch.mesh.cell(c);
          both.add_cell({t[0] + offset, t[1] + offset, t[2] + offset}, Region::stitch);
        }
        PlotOptions o;
        o.window = PlotWindow{-1.0, 0.0, -0.1, 0.9};
        o.width = 1200;
        const std::string tag = r == &widened ? "widened" : "steiner";
        o.title = "wavy body seed 9, " + tag;
        write_mesh_png(std::filesystem::path(dir) / ("stitch_wavy9_" + tag + ".png"), both, o);
      }
    }
    if (std::getenv("HYMESH_STITCH_VERBOSE"))
      std::printf("seed %u tol %.2f: plain %.2f, steiner %.2f (%d below: %d angle, %d edge, %d "
                  "unforced), widened %.2f (%d below, %d rounds, %d cells released)\n",
                  seed, carve.tolerance, plain.stitch.min_angle_deg, steiner.stitch.min_angle_deg,
                  steiner.stitch.below_target, steiner.stitch.front_angle_limited,
                  steiner.stitch.encroach_limited, steiner.stitch.unforced,
                  widened.stitch.min_angle_deg,
                  widened.stitch.below_target, widened.rounds, widened.released);
  }
  EXPECT_EQ(limited_widened, 0);
  EXPECT_GE(worst_widened, 20.0);
  std::printf("12 wavy bodies, worst min angle: %.2f deg without Steiner, %.2f deg with Steiner (%d "
              "triangles below 20, %d unforced), %.2f deg with Steiner and widening (%d below, %d "
              "voxels released)\n",
              worst_plain, worst_steiner, limited_steiner, unforced_steiner, worst_widened,
              limited_widened, released);
}

TEST(Stitch, SharpFrontAnglesAreReportedNotHidden) {
  // An inner front with a 10-degree notch open to the gap: no interior point can fix the angle at
  // the notch's tip, and the result says so.
  std::vector<Vec2> pts;
  Loops loops;
  loops.push_back(add_square(pts, 2.0, 16));
  const double t = 10.0 * std::numbers::pi / 180.0;
  // Clockwise body: a square with a slot cut into its top, tip at the centre.
  std::vector<Vec2> body{{-1, -1}, {-1, 1}, {-0.5 * std::tan(0.5 * t) * 2.0, 1.0}, {0, 0},
                         {0.5 * std::tan(0.5 * t) * 2.0, 1.0}, {1, 1}, {1, -1}};
  loops.push_back(add_polygon(pts, body));
  const double area = loop_area(pts, loops[0]) + loop_area(pts, loops[1]);
  const StitchResult r = stitch_gap(pts, loops);
  expect_conforming(r, loops, area);
  EXPECT_LT(r.min_angle_deg, 20.0);
  EXPECT_GE(r.front_angle_limited, 1);
  EXPECT_EQ(r.below_target, r.front_angle_limited + r.encroach_limited + r.unforced);
  std::printf("10-degree slot: %d below 20 (%d input angle, %d front edge, %d unforced)\n",
              r.below_target, r.front_angle_limited, r.encroach_limited, r.unforced);
  EXPECT_FALSE(r.hit_cap);
}

// The smallest angle of each triangle, in degrees, computed here rather than by the stitch.
std::vector<double> triangle_min_angles(const Mesh& m) {
  std::vector<double> out;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto t = m.cell(c);
    double smallest = 180.0;
    for (int i = 0; i < 3; ++i) {
      const Vec2 o = m.points[t[i]], p = m.points[t[(i + 1) % 3]], q = m.points[t[(i + 2) % 3]];
      smallest = std::min(smallest, std::atan2(std::abs(cross(p - o, q - o)), dot(p - o, q - o)) *
                                        180.0 / std::numbers::pi);
    }
    out.push_back(smallest);
  }
  return out;
}

TEST(Stitch, EveryUnforcedTriangleMeetsTheTarget) {
  // Carved voxel fronts around a fine airfoil, a coarse circle and viscous-like rings, stitched
  // with Steiner points: every triangle below 20 degrees (measured here) is one the fronts force,
  // and the stitch counts the same triangles.
  struct Scene {
    std::vector<Vec2> body;
    double tolerance;
  };
  const std::vector<Scene> scenes{{test::naca0012_cw(-0.5, 80), 1.0},
                                  {test::naca0012_cw(-0.5, 40), 0.5},
                                  {test::circle_cw({0.03, -0.05}, 0.6, 64), 0.5},
                                  {test::circle_cw({0.03, -0.05}, 0.9, 200), 0.3}};
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    SCOPED_TRACE("scene " + std::to_string(k));
    auto refine = [](const test::Leaf& b, int level) {
      const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
      return level < 3 && std::abs(cx) < 1.0 + 2.0 * (b.x1 - b.x0) &&
             std::abs(cy) < 1.0 + 2.0 * (b.x1 - b.x0);
    };
    const Mesh bg = test::voxel_mesh(test::quadtree_leaves(-2.0, 2.0, 16, refine));
    const std::vector<std::vector<Vec2>> barriers{scenes[k].body};
    GapFronts fronts;
    fronts.exposed_loops = barriers;
    const CarvedStitch cs = carve_and_stitch(bg, barriers, fronts, {scenes[k].tolerance, 0.5});
    const StitchResult& r = cs.stitch;
    EXPECT_FALSE(r.hit_cap);
    const std::vector<double> angles = triangle_min_angles(r.mesh);
    const Index below = static_cast<Index>(
        std::count_if(angles.begin(), angles.end(), [](double a) { return a < 20.0; }));
    EXPECT_EQ(below, r.below_target);
    EXPECT_EQ(r.unforced, 0);
    EXPECT_EQ(below, r.front_angle_limited + r.encroach_limited);
    const StitchResult plain = [&] {
      GapBuilder gap;
      gap.add(cs.carved.kept, cs.carved.fronts);
      gap.add(barriers);
      return gap.stitch({.steiner = false});
    }();
    std::printf("scene %zu: %d triangles, min angle %.2f deg (%.2f without Steiner points), %d "
                "below 20 (%d input angle, %d front edge)\n",
                k, r.mesh.num_cells(), r.min_angle_deg, plain.min_angle_deg, r.below_target,
                r.front_angle_limited, r.encroach_limited);
  }
}

TEST(Stitch, ForcedTrianglesAreClassifiedByCause) {
  // A body tip 0.1 from the middle of a 4-long front edge: every triangle on that edge has an
  // angle below 20 degrees (it would need an apex 0.73 away), a front edge that cannot be split.
  {
    std::vector<Vec2> pts;
    Loops loops;
    loops.push_back(add_polygon(pts, {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}}));
    loops.push_back(add_polygon(pts, {{0, -1.9}, {-0.5, 0.5}, {0.5, 0.5}}));
    const double area = loop_area(pts, loops[0]) + loop_area(pts, loops[1]);
    const StitchResult r = stitch_gap(pts, loops);
    expect_conforming(r, loops, area);
    EXPECT_GE(r.encroach_limited, 1);
    EXPECT_EQ(r.below_target, r.front_angle_limited + r.encroach_limited + r.unforced);
    std::printf("tip near an edge: %d below 20 (%d input angle, %d front edge, %d unforced)\n",
                r.below_target, r.front_angle_limited, r.encroach_limited, r.unforced);
  }
  // A 30-degree corner between front edges of lengths 1 and 0.1: its wedge holds one triangle
  // (two would need 40 degrees), and that one has an angle of about 3 degrees.
  {
    std::vector<Vec2> pts;
    Loops loops;
    const double t = 30.0 * std::numbers::pi / 180.0;
    loops.push_back(
        add_polygon(pts, {{0, 0}, {1, 0}, {1.5, 1.5}, {0.1 * std::cos(t), 0.1 * std::sin(t)}}));
    const StitchResult r = stitch_gap(pts, loops);
    expect_conforming(r, loops, loop_area(pts, loops[0]));
    EXPECT_GE(r.front_angle_limited, 1);
    EXPECT_LT(r.min_angle_deg, 5.0);
  }
}

TEST(Stitch, SeveralBodiesInOneGap) {
  std::vector<Vec2> pts;
  Loops loops;
  loops.push_back(add_square(pts, 2.0, 20));
  loops.push_back(add_polygon(pts, test::circle_cw({-0.9, 0.0}, 0.5, 30)));
  loops.push_back(add_polygon(pts, test::circle_cw({0.9, 0.3}, 0.4, 24)));
  double area = 0.0;
  for (const auto& l : loops) area += loop_area(pts, l);
  const StitchResult r = stitch_gap(pts, loops);
  expect_conforming(r, loops, area);
  EXPECT_GE(r.min_angle_deg, 20.0);
}

TEST(Stitch, GapRegionsTouchingAtANode) {
  // Two gap squares sharing only the corner (1, 1), as removed voxels touching diagonally leave
  // them: the marking by orientation copes where nesting parity would be ambiguous.
  const std::vector<Vec2> pts{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 1}, {2, 2}, {1, 2}};
  const Loops loops{{0, 1, 2, 3}, {2, 4, 5, 6}};
  const StitchResult r = stitch_gap(pts, loops, {.steiner = false});
  EXPECT_EQ(r.mesh.num_cells(), 4);
  expect_conforming(r, loops, 2.0);
  const Loops figure_eight{{0, 1, 2, 4, 5, 6, 2, 3}};  // one loop through the node twice
  const StitchResult r8 = stitch_gap(pts, figure_eight);
  expect_conforming(r8, figure_eight, 2.0);
  EXPECT_GE(r8.min_angle_deg, 20.0);
}

TEST(Stitch, BadFrontsAreRefused) {
  SquareCircle s = square_circle(2.0, 16, 1.0, 25);
  // Inner loop reversed: the gap would be inside the circle as well.
  Loops reversed = s.loops;
  std::reverse(reversed[1].begin(), reversed[1].end());
  EXPECT_THROW(stitch_gap(s.pts, reversed), InputError);
  // Outer loop reversed: the gap would be unbounded.
  Loops outward = s.loops;
  std::reverse(outward[0].begin(), outward[0].end());
  EXPECT_THROW(stitch_gap(s.pts, outward), InputError);
  // A circle poking through the square.
  std::vector<Vec2> pts = s.pts;
  for (Index v : s.loops[1]) pts[v] = 2.5 * pts[v];
  EXPECT_THROW(stitch_gap(pts, s.loops), InputError);
  // A front node on another front edge.
  pts = s.pts;
  pts[s.loops[1][0]] = {2.0, 0.1};
  EXPECT_THROW(stitch_gap(pts, s.loops), InputError);
  // Two ids at one position.
  pts = s.pts;
  pts.push_back(pts[s.loops[1][3]]);
  Loops dup = s.loops;
  dup[1][3] = static_cast<Index>(pts.size()) - 1;
  dup[1].insert(dup[1].begin() + 4, s.loops[1][3]);
  EXPECT_THROW(stitch_gap(pts, dup), InputError);
  // Ids out of range, short loops, bad options.
  Loops out_of_range = s.loops;
  out_of_range[1][0] = 9999;
  EXPECT_THROW(stitch_gap(s.pts, out_of_range), InputError);
  EXPECT_THROW(stitch_gap(s.pts, Loops{{0, 1}}), InputError);
  EXPECT_THROW(stitch_gap(s.pts, s.loops, {.min_angle_deg = 40.0}), InputError);
  EXPECT_THROW(stitch_gap(s.pts, s.loops, {.size_ratio = -1.0}), InputError);
}

TEST(Stitch, DelaunayOfJitteredPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<Vec2> pts;
  const int n = 12;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool edge_x = i == 0 || i == n, edge_y = j == 0 || j == n;
      pts.push_back({(i + (edge_x ? 0.0 : jitter(rng))) / n, (j + (edge_y ? 0.0 : jitter(rng))) / n});
    }
  const Mesh m = delaunay_of_points(pts);
  double area = 0.0;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto t = m.cell(c);
    ASSERT_GT(orient2d(m.points[t[0]], m.points[t[1]], m.points[t[2]]), 0);
    area += cell_area(m, c);
    // Empty circumcircle (floating point, with a margin far above round-off).
    const Vec2 a = m.points[t[0]], b = m.points[t[1]], d = m.points[t[2]];
    const Vec2 u = b - a, v = d - a;
    const double w = 2.0 * cross(u, v);
    const Vec2 cc = a + Vec2{(v.y * dot(u, u) - u.y * dot(v, v)) / w, (u.x * dot(v, v) - v.x * dot(u, u)) / w};
    const double r2 = dot(a - cc, a - cc);
    for (const Vec2 p : pts) EXPECT_GE(dot(p - cc, p - cc), r2 * (1.0 - 1e-9));
  }
  EXPECT_NEAR(area, 1.0, 1e-12);
  EXPECT_EQ(m.num_cells(), 2 * n * n);  // Euler: 2 V - B - 2 with B = 4 n points on the box
  std::vector<Vec2> dup = pts;
  dup.push_back(pts[5]);
  EXPECT_THROW(delaunay_of_points(dup), InputError);
  EXPECT_THROW(delaunay_of_points(std::vector<Vec2>{{0, 0}, {1, 1}, {2, 2}}), InputError);
}

}  // namespace
}  // namespace hymesh
