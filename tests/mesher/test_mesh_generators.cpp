#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/error.hpp"
#include "hymesh/mesh_generators.hpp"

using namespace hymesh;

namespace {
double total_area(const Mesh& m) {
  double a = 0.0;
  for (Index c = 0; c < m.num_cells(); ++c) {
    EXPECT_GT(cell_area(m, c), 0.0) << "cell " << c;
    a += cell_area(m, c);
  }
  return a;
}
}  // namespace

TEST(MeshGenerators, RectangleQuadsAndTriangles) {
  RectangleGrid g;
  g.nx = 5;
  g.ny = 3;
  g.hi = {2.0, 1.0};
  const Mesh q = rectangle_quads(g);
  EXPECT_EQ(q.num_cells(), 15);
  EXPECT_NEAR(total_area(q), 2.0, 1e-14);
  const Faces fq = build_faces(q);  // every boundary edge marked, orientation consistent
  EXPECT_EQ(fq.num_faces() - fq.num_interior, 16);
  for (Diagonal d : {Diagonal::rising, Diagonal::falling, Diagonal::alternating}) {
    const Mesh t = rectangle_triangles(g, d);
    EXPECT_EQ(t.num_cells(), 30);
    EXPECT_NEAR(total_area(t), 2.0, 1e-14);
    EXPECT_NO_THROW(build_faces(t));
  }
}

TEST(MeshGenerators, OgridKeepsTheAirfoilPointsAndReachesTheFarField) {
  for (bool sharp : {true, false}) {
    const auto loop = naca0012_loop(32, sharp);
    OgridOptions o;
    o.radial_cells = 24;
    o.farfield_radius = 100.0;
    const Mesh m = ogrid(loop, o);
    EXPECT_EQ(m.num_cells(), static_cast<Index>(loop.size()) * 24);
    total_area(m);
    const Faces f = build_faces(m);
    const int wall = m.find_marker("airfoil"), far = m.find_marker("farfield");
    ASSERT_NE(wall, kNoMarker);
    ASSERT_NE(far, kNoMarker);
    int nw = 0, nf = 0;
    for (Index k = f.num_interior; k < f.num_faces(); ++k) {
      const Vec2 a = m.points[f.nodes[k][0]];
      if (f.marker[k] == wall) {
        ++nw;
        EXPECT_LT(a.x, 1.0 + 1e-12);
      } else {
        ++nf;
        EXPECT_NEAR(norm(a - o.center), 100.0, 1e-9);
      }
    }
    EXPECT_EQ(nw, static_cast<int>(loop.size()));
    EXPECT_EQ(nf, static_cast<int>(loop.size()));
    for (std::size_t i = 0; i < loop.size(); ++i) EXPECT_EQ(m.points[i], loop[i]);  // exact wall nodes
  }
}

// A grid family for a convergence study must refine every cell alike. Away from the body the
// O-grid's cells stay near square under refinement: with far-field points spread by arc length
// the lines from the clustered trailing-edge points bunched up behind it, and the worst cell
// more than a chord from mid-chord was 41 / 89 times longer than wide at N 32 / 64 (6 / 7 now).
TEST(MeshGenerators, OgridCellsAwayFromTheBodyStayNearSquareUnderRefinement) {
  std::vector<double> worst;
  for (int per_side : {32, 64}) {
    OgridOptions o;
    o.radial_cells = per_side;
    o.farfield_radius = 150.0;
    const Mesh m = ogrid(naca0012_loop(per_side, true), o);
    double w = 0.0;
    for (Index c = 0; c < m.num_cells(); ++c) {
      const auto nodes = m.cell(c);
      ASSERT_EQ(nodes.size(), 4u);
      Vec2 centre{0.0, 0.0};
      for (Index v : nodes) centre = centre + 0.25 * m.points[v];
      if (norm(centre - o.center) <= 1.0) continue;
      const auto edge = [&](int k) { return norm(m.points[nodes[(k + 1) % 4]] - m.points[nodes[k]]); };
      const double along = edge(0) + edge(2), across = edge(1) + edge(3);
      w = std::max(w, std::max(along / across, across / along));
    }
    worst.push_back(w);
  }
  EXPECT_LT(worst[0], 10.0);
  EXPECT_LT(worst[1], 10.0);
  EXPECT_LT(worst[1], 1.5 * worst[0]) << "the aspect ratio grows with refinement";
}

TEST(MeshGenerators, Naca0012Formula) {
  const auto blunt = naca0012_loop(64, false);
  const auto sharp = naca0012_loop(64, true);
  EXPECT_EQ(blunt.size(), 129u);  // both base corners, one leading-edge point
  EXPECT_EQ(sharp.size(), 128u);
  EXPECT_NEAR(blunt.front().y, 0.00126, 1e-6);  // blunt base half-thickness
  EXPECT_EQ(sharp.front().y, 0.0);
  double tmax = 0.0;
  for (Vec2 p : sharp) tmax = std::max(tmax, p.y);
  EXPECT_NEAR(tmax, 0.06, 1e-3);  // about 12 % thick
}

TEST(MeshGenerators, RampChannel) {
  RampChannelOptions o;
  o.nx = 30;
  o.ny = 10;
  const Mesh m = ramp_channel(o);
  const double t = std::tan(30.0 * M_PI / 180.0);
  const double area = o.length * o.height - 0.5 * (o.length - o.ramp_start) * (o.length - o.ramp_start) * t;
  EXPECT_NEAR(total_area(m), area, 1e-12);
  EXPECT_NO_THROW(build_faces(m));
  EXPECT_NE(m.find_marker("wall"), kNoMarker);
  o.height = 0.3;  // the ramp would pierce the top
  EXPECT_THROW(ramp_channel(o), InputError);
}
