#include "hymesh/carve.hpp"

#include <gtest/gtest.h>

#include <set>

#include "hymesh/box.hpp"
#include "hymesh/error.hpp"
#include "hymesh/predicates.hpp"
#include "stitch_fixture.hpp"

namespace hymesh {
namespace {

using test::Leaf;

// Two bodies (a circle and a tilted square, both clockwise) in a background refined near them.
struct Scene {
  std::vector<std::vector<Vec2>> bodies;
  Mesh background;
};

Scene two_bodies() {
  Scene s;
  s.bodies.push_back(test::circle_cw({-0.7, 0.1}, 0.55, 48));
  s.bodies.push_back({{0.9, -0.8}, {0.45, -0.1}, {1.15, 0.35}, {1.6, -0.35}});  // clockwise
  auto near = [&](const Leaf& b, int level) {
    if (level >= 2) return false;
    const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
    return std::hypot(cx + 0.7, cy - 0.1) < 1.1 || std::hypot(cx - 1.0, cy + 0.2) < 1.0;
  };
  s.background = test::voxel_mesh(test::quadtree_leaves(-2.0, 2.0, 16, near));
  return s;
}

// Reference decision by brute force over all cell-segment pairs, and a floating-point ray test
// of the cell centre (independent of the code under test).
std::vector<CarveState> brute_force(const Mesh& m, const std::vector<std::vector<Vec2>>& bodies) {
  std::vector<CarveState> state(static_cast<std::size_t>(m.num_cells()), CarveState::kept);
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto nodes = m.cell(c);
    bool cut = false;
    for (const auto& body : bodies)
      for (std::size_t i = 0; i < body.size() && !cut; ++i) {
        const Vec2 p = body[i], q = body[(i + 1) % body.size()];
        for (std::size_t k = 0; k < nodes.size() && !cut; ++k)
          cut = segments_intersect(p, q, m.points[nodes[k]], m.points[nodes[(k + 1) % nodes.size()]]);
      }
    if (cut) {
      state[c] = CarveState::cut;
      continue;
    }
    const Vec2 x = cell_centroid(m, c);
    for (const auto& body : bodies) {
      bool inside = false;
      for (std::size_t i = 0, j = body.size() - 1; i < body.size(); j = i++)
        if ((body[i].y > x.y) != (body[j].y > x.y) &&
            x.x < (body[j].x - body[i].x) * (x.y - body[i].y) / (body[j].y - body[i].y) + body[i].x)
          inside = !inside;
      if (inside) state[c] = CarveState::enclosed;
    }
  }
  return state;
}

TEST(Carve, FloodFillMarksExactlyTheCellsInsideTheBodies) {
  const Scene s = two_bodies();
  CarveOptions options;
  options.tolerance = 0.0;
  const CarveResult r = carve_background(s.background, s.bodies, options);
  const auto expected = brute_force(s.background, s.bodies);
  ASSERT_EQ(r.state.size(), expected.size());
  Index enclosed = 0, cut = 0;
  for (std::size_t c = 0; c < expected.size(); ++c) {
    EXPECT_EQ(static_cast<int>(r.state[c]), static_cast<int>(expected[c])) << "cell " << c;
    enclosed += r.state[c] == CarveState::enclosed;
    cut += r.state[c] == CarveState::cut;
  }
  EXPECT_GT(enclosed, 20);  // both bodies hold whole voxels
  EXPECT_GT(cut, 40);
  EXPECT_GE(r.num_blocks, 3);  // outside + one per body
  EXPECT_EQ(r.kept.num_cells(), s.background.num_cells() - enclosed - cut);
}

TEST(Carve, ToleranceRemovesCellsNearSegmentsAndOnlyThose) {
  const Scene s = two_bodies();
  CarveOptions options;
  options.tolerance = 0.5;
  const CarveResult r = carve_background(s.background, s.bodies, options);
  // Reference: does any segment meet the grown bounding box (brute force, Liang-Barsky clip in
  // floating point is not exact, so test the box sides with the exact predicate instead).
  for (Index c = 0; c < s.background.num_cells(); ++c) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (Index v : s.background.cell(c)) {
      const Vec2 p = s.background.points[v];
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
    const double gx = 0.5 * (x1 - x0), gy = 0.5 * (y1 - y0);
    x0 -= gx, x1 += gx, y0 -= gy, y1 += gy;
    const Vec2 c0{x0, y0}, c1{x1, y0}, c2{x1, y1}, c3{x0, y1};
    bool near = false;
    for (const auto& body : s.bodies)
      for (std::size_t i = 0; i < body.size(); ++i) {
        const Vec2 p = body[i], q = body[(i + 1) % body.size()];
        near = near || (p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1) ||
               segments_intersect(p, q, c0, c1) || segments_intersect(p, q, c1, c2) ||
               segments_intersect(p, q, c2, c3) || segments_intersect(p, q, c3, c0);
      }
    EXPECT_EQ(near, r.state[c] == CarveState::cut) << "cell " << c;
  }
  // A looser tolerance removes a strict superset.
  const CarveResult tight = carve_background(s.background, s.bodies, {0.0});
  for (std::size_t c = 0; c < r.state.size(); ++c) {
    if (tight.state[c] != CarveState::kept) {
      EXPECT_NE(r.state[c], CarveState::kept) << c;
    }
  }
}

// Distance from p to segment a-b in the max norm, the norm of the box-growth clearance
// (brute force: the closest point on the segment by ternary search of a convex function).
double max_norm_distance(Vec2 p, Vec2 a, Vec2 b) {
  auto f = [&](double t) {
    const Vec2 q = a + t * (b - a);
    return std::max(std::abs(q.x - p.x), std::abs(q.y - p.y));
  };
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 80; ++k) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (f(m1) < f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return f(0.5 * (lo + hi));
}

TEST(Carve, SegmentToleranceClearsCellsWithinAFractionOfTheSegmentLength) {
  const Scene s = two_bodies();
  CarveOptions options;
  options.tolerance = 0.0;
  options.segment_tolerance = 0.6;
  const CarveResult r = carve_background(s.background, s.bodies, options);
  const CarveResult plain = carve_background(s.background, s.bodies, {0.0});
  Index extra = 0;
  for (Index c = 0; c < s.background.num_cells(); ++c) {
    // Every node of a kept cell is farther than the clearance from every body segment (a node
    // is a point of the cell's box), and the cut is a superset of the plain one.
    if (r.state[c] == CarveState::kept) {
      EXPECT_EQ(plain.state[c], CarveState::kept) << "cell " << c;
      for (Index v : s.background.cell(c))
        for (const auto& body : s.bodies)
          for (std::size_t i = 0; i < body.size(); ++i) {
            const Vec2 p = body[i], q = body[(i + 1) % body.size()];
            EXPECT_GT(max_norm_distance(s.background.points[v], p, q), 0.6 * norm(q - p) * (1 - 1e-9))
                << "cell " << c;
          }
    } else if (plain.state[c] == CarveState::kept) {
      ++extra;
    }
  }
  EXPECT_GT(extra, 10);  // the square's long sides reach beyond the voxels they touch
  // Counter-clockwise barriers (an outer loop) get no segment clearance by default: a big square
  // around everything cuts only the cells it touches.
  const std::vector<Vec2> square{{-1.95, -1.95}, {1.95, -1.95}, {1.95, 1.95}, {-1.95, 1.95}};
  std::vector<std::vector<Vec2>> with_outer = s.bodies;
  with_outer.push_back(square);
  const CarveResult outer = carve_background(s.background, with_outer, options);
  const CarveResult outer_plain = carve_background(s.background, with_outer, {0.0});
  Index outer_extra = 0;
  for (std::size_t c = 0; c < outer.state.size(); ++c)
    outer_extra += outer.state[c] != CarveState::kept && outer_plain.state[c] == CarveState::kept &&
                   r.state[c] == CarveState::kept;
  EXPECT_EQ(outer_extra, 0);
  // With outer_segment_tolerance they get it only up to each cell's own size: the square (sides
  // of 3.9, clearance 0.6 x 3.9) cuts the cells whose box comes within one cell size of it, and
  // no deeper.
  CarveOptions with_clearance = options;
  with_clearance.outer_segment_tolerance = 0.6;
  const CarveResult outer_cut = carve_background(s.background, with_outer, with_clearance);
  outer_extra = 0;
  for (Index c = 0; c < s.background.num_cells(); ++c) {
    if (outer_cut.state[c] != CarveState::cut || r.state[c] != CarveState::kept) continue;
    ++outer_extra;
    Box box;
    for (Index v : s.background.cell(c)) box.include(s.background.points[v]);
    const double size = std::max(box.width(), box.height());
    double nearest = 1e300;
    for (Index v : s.background.cell(c))
      for (std::size_t i = 0; i < square.size(); ++i)
        nearest = std::min(nearest, max_norm_distance(s.background.points[v], square[i],
                                                      square[(i + 1) % square.size()]));
    EXPECT_LE(nearest, 2.0 * size * (1 + 1e-9)) << "cell " << c;  // a node within a cell of it
  }
  EXPECT_GT(outer_extra, 0);
  EXPECT_THROW(carve_background(s.background, s.bodies, {0.5, 0.5, -1.0}), InputError);
  EXPECT_THROW(carve_background(s.background, s.bodies, {0.5, -1.0}), InputError);
}

TEST(Carve, FrontsAreClosedWithTheRemovedRegionOnTheirLeft) {
  const Scene s = two_bodies();
  const CarveResult r = carve_background(s.background, s.bodies, {0.5});
  ASSERT_EQ(r.fronts.size(), 2u);  // one hole per body
  double removed_area = 0.0, kept_area = 0.0, total = 0.0;
  for (Index c = 0; c < s.background.num_cells(); ++c) {
    total += cell_area(s.background, c);
    if (r.state[c] != CarveState::kept) removed_area += cell_area(s.background, c);
  }
  for (Index c = 0; c < r.kept.num_cells(); ++c) kept_area += cell_area(r.kept, c);
  double front_area = 0.0;
  std::set<std::pair<Index, Index>> kept_edges;
  for (Index c = 0; c < r.kept.num_cells(); ++c) {
    const auto n = r.kept.cell(c);
    for (std::size_t i = 0; i < n.size(); ++i) kept_edges.insert({n[i], n[(i + 1) % n.size()]});
  }
  Index hanging = 0;
  for (const auto& loop : r.fronts) {
    std::vector<Vec2> p;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      p.push_back(r.kept.points[loop[i]]);
      const Index a = loop[i], b = loop[(i + 1) % loop.size()];
      // Every front edge is a kept voxel's edge, reversed (the bodies are far from the box).
      EXPECT_TRUE(kept_edges.contains({b, a})) << a << "-" << b;
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      hanging += orient2d(p[(i + p.size() - 1) % p.size()], p[i], p[(i + 1) % p.size()]) == 0;
    front_area += test::polygon_area(p);
  }
  EXPECT_GT(hanging, 0);  // the front runs through hanging nodes of coarser voxels
  EXPECT_NEAR(front_area, removed_area, 1e-12 * total);
  EXPECT_NEAR(kept_area + removed_area, total, 1e-12 * total);
  // The outer box markers carry over, and only edges of kept cells.
  EXPECT_EQ(r.kept.find_marker("farfield") >= 0, true);
  EXPECT_EQ(r.kept.boundary.size(), s.background.boundary.size());
  EXPECT_TRUE(r.front_boundary.empty());
}

TEST(Carve, FrontReachingTheOuterBoxIncludesTheBoxEdges) {
  // A body near the box's right side: the removed cells reach the box, and the front closes along
  // it with the background's marker.
  Mesh bg = test::voxel_mesh(test::quadtree_leaves(-1.0, 1.0, 8, [](const Leaf&, int) { return false; }));
  const std::vector<std::vector<Vec2>> bodies{{{0.55, -0.3}, {0.55, 0.3}, {0.9, 0.3}, {0.9, -0.3}}};
  const CarveResult r = carve_background(bg, bodies, {0.5});
  ASSERT_EQ(r.fronts.size(), 1u);
  ASSERT_FALSE(r.front_boundary.empty());
  for (const auto& e : r.front_boundary) {
    EXPECT_EQ(r.kept.points[e.a].x, 1.0);
    EXPECT_EQ(r.kept.points[e.b].x, 1.0);
    EXPECT_LT(r.kept.points[e.a].y, r.kept.points[e.b].y);  // CCW along the box: domain on the left
    EXPECT_EQ(r.kept.markers.at(static_cast<std::size_t>(e.marker)), "farfield");
  }
}

// A clockwise axis-aligned rectangle (a body).
std::vector<Vec2> rectangle_cw(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}};
}

// Kept cells across the edges of cell c (distinct).
Index kept_neighbours(const Mesh& m, const std::vector<CarveState>& state, Index c) {
  std::set<Index> around;
  const auto a = m.cell(c);
  for (Index d = 0; d < m.num_cells(); ++d) {
    if (d == c || state[d] != CarveState::kept) continue;
    const auto b = m.cell(d);
    for (std::size_t i = 0; i < a.size(); ++i)
      for (std::size_t j = 0; j < b.size(); ++j)
        if (a[i] == b[(j + 1) % b.size()] && a[(i + 1) % a.size()] == b[j]) around.insert(d);
  }
  return static_cast<Index>(around.size());
}

TEST(Carve, PruningRemovesStripsOneVoxelWideAndSmallIslands) {
  // A 16 x 16 grid of 0.25 voxels on [-2, 2]^2. Two bars cut the rows just above and below
  // y in [0, 0.25], which is left as a strip one voxel wide from the box side to x = 1.25;
  // four bars frame a pocket of 3 x 3 voxels (x in [0.5, 1.25], y in [-1.5, -0.75]) that the
  // cut separates from the rest.
  const Mesh bg = test::voxel_mesh(test::quadtree_leaves(-2.0, 2.0, 16, [](const Leaf&, int) { return false; }));
  const std::vector<std::vector<Vec2>> bodies{
      rectangle_cw(-1.9, 0.3, 1.0, 0.9),     rectangle_cw(-1.9, -0.45, 1.0, -0.05),
      rectangle_cw(0.3, -0.7, 1.45, -0.55),  rectangle_cw(0.3, -1.7, 1.45, -1.55),
      rectangle_cw(0.3, -1.7, 0.45, -0.55),  rectangle_cw(1.3, -1.7, 1.45, -0.55)};
  CarveOptions plain;
  plain.tolerance = 0.0;
  const CarveResult unpruned = carve_background(bg, bodies, plain);
  auto centre = [&](Index c) { return cell_centroid(bg, c); };
  auto in_strip = [&](Index c) { return centre(c).y > 0.0 && centre(c).y < 0.25 && centre(c).x < 1.25; };
  auto in_pocket = [&](Index c) {
    const Vec2 x = centre(c);
    return x.x > 0.5 && x.x < 1.25 && x.y > -1.5 && x.y < -0.75;
  };
  Index strip = 0, pocket = 0;
  for (Index c = 0; c < bg.num_cells(); ++c) {
    strip += in_strip(c) && unpruned.state[c] == CarveState::kept;
    pocket += in_pocket(c) && unpruned.state[c] == CarveState::kept;
  }
  ASSERT_EQ(strip, 13);  // x from -2 to 1.25
  ASSERT_EQ(pocket, 9);

  for (const Index island : {Index{8}, Index{10}}) {
    SCOPED_TRACE("min_island " + std::to_string(island));
    CarveOptions o = plain;
    o.min_neighbours = 2;
    o.min_island = island;
    const CarveResult r = carve_background(bg, bodies, o);
    for (Index c = 0; c < bg.num_cells(); ++c) {
      // Pruning only ever takes cells the cut and the fill kept.
      if (unpruned.state[c] != CarveState::kept) {
        EXPECT_EQ(r.state[c], unpruned.state[c]) << "cell " << c;
        continue;
      }
      const bool gone = in_strip(c) || (island > 9 && in_pocket(c));
      EXPECT_EQ(r.state[c], gone ? CarveState::pruned : CarveState::kept) << "cell " << c;
      if (r.state[c] == CarveState::kept) {
        EXPECT_GE(kept_neighbours(bg, r.state, c), 2) << "cell " << c;
      }
    }
    // The fronts still close around the (larger) gap, with the gap on their left.
    double removed_area = 0.0, front_area = 0.0;
    for (Index c = 0; c < bg.num_cells(); ++c)
      if (r.state[c] != CarveState::kept) removed_area += cell_area(bg, c);
    for (const auto& loop : r.fronts) {
      std::vector<Vec2> p;
      for (Index v : loop) p.push_back(r.kept.points[v]);
      front_area += test::polygon_area(p);
    }
    EXPECT_NEAR(front_area, removed_area, 1e-12);
  }
  CarveOptions bad = plain;
  bad.min_neighbours = -1;
  EXPECT_THROW(carve_background(bg, bodies, bad), InputError);
}

TEST(Carve, WindingNumberIsExactOnDyadicPoints) {
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(winding_number(square, {0.5, 0.5}), 1);
  EXPECT_EQ(winding_number(square, {1.5, 0.5}), 0);
  EXPECT_EQ(winding_number(square, {0.5, 1.0 + 1e-300}), 0);
  const std::vector<Vec2> cw(square.rbegin(), square.rend());
  EXPECT_EQ(winding_number(cw, {0.5, 0.999999999999}), -1);
}

TEST(Carve, ChainLoopsSeparatesLoopsTouchingAtACorner) {
  // Two unit squares touching at (1,1), both CCW: the chain turns right at the shared corner.
  const std::vector<Vec2> p{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 1}, {2, 2}, {1, 2}};
  const std::vector<std::array<Index, 2>> e{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {2, 4}, {4, 5}, {5, 6}, {6, 2}};
  const auto loops = chain_loops(p, e);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].size(), 4u);
  EXPECT_EQ(loops[1].size(), 4u);
  const std::vector<std::array<Index, 2>> open{{0, 1}, {1, 2}};
  EXPECT_THROW(chain_loops(p, open), InputError);
}

TEST(Carve, BadInputIsRefused) {
  const Scene s = two_bodies();
  const std::vector<std::vector<Vec2>> two_points{{{0, 0}, {1, 1}}};
  EXPECT_THROW(carve_background(s.background, two_points), InputError);
  EXPECT_THROW(carve_background(s.background, s.bodies, {-1.0}), InputError);
  const std::vector<std::vector<Vec2>> nan{{{0, 0}, {1, 0}, {0, std::nan("")}}};
  EXPECT_THROW(carve_background(s.background, nan), InputError);
}

}  // namespace
}  // namespace hymesh
