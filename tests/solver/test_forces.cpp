#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hymesh/forces.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/mesh_generators.hpp"

using namespace hymesh;

namespace {

// An O-grid around a circle of radius 0.5 centred at (0.5, 0): the wall polygon is the loop
// itself, whose area the tests compute independently.
struct Body {
  std::vector<Vec2> loop;
  FvGeometry g;
  EulerProblem problem;
  ResidualWorkspace ws;
  double area = 0.0;   // of the wall polygon
  Vec2 centroid;       // of the wall polygon
};

void make_body(Body& b, double alpha_deg) {
  const int n = 48;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    b.loop.push_back({0.5 + 0.5 * std::cos(t), 0.5 * std::sin(t)});
  }
  double a = 0.0;
  Vec2 c{};
  for (int i = 0; i < n; ++i) {
    const Vec2 p = b.loop[i], q = b.loop[(i + 1) % n];
    a += 0.5 * cross(p, q);
    c += cross(p, q) / 6.0 * (p + q);
  }
  b.area = a;
  b.centroid = c / a;
  OgridOptions o;
  o.radial_cells = 6;
  o.farfield_radius = 10.0;
  b.g = build_fv_geometry(ogrid(b.loop, o));
  b.problem.geometry = &b.g;
  b.problem.reference = freestream_state(0.5, alpha_deg);
  b.problem.boundary.resize(b.g.markers.size());
  for (std::size_t m = 0; m < b.g.markers.size(); ++m) {
    b.problem.boundary[m].kind = b.g.markers[m] == "airfoil" ? BcKind::slip_wall : BcKind::farfield;
    b.problem.boundary[m].state = b.problem.reference;
  }
  b.ws.wall_pressure.assign(static_cast<std::size_t>(b.g.num_faces()), 0.0);
}

// Wall pressures from a field p(x) at the face midpoints.
template <class F>
void set_wall_pressure(Body& b, F p) {
  for (Index f = b.g.faces.num_interior; f < b.g.num_faces(); ++f) b.ws.wall_pressure[f] = p(b.g.face_center[f]);
}

}  // namespace

// A closed body in a uniform pressure feels no force and no moment, whatever that pressure:
// the wall normals times lengths sum to zero around a closed polygon.
TEST(Forces, UniformPressureOnAClosedBodyGivesNoForce) {
  Body b;
  make_body(b, 3.0);
  for (double dp : {0.0, 0.37, -0.2}) {
    set_wall_pressure(b, [&](Vec2) { return b.problem.reference.p + dp; });
    const Forces f = compute_forces(b.problem, b.ws, ForceReference{});
    EXPECT_NEAR(f.cl, 0.0, 1e-13);
    EXPECT_NEAR(f.cd, 0.0, 1e-13);
    EXPECT_NEAR(f.cm, 0.0, 1e-13);
    EXPECT_NEAR(f.cx, 0.0, 1e-13);
    EXPECT_NEAR(f.cy, 0.0, 1e-13);
  }
}

// A pressure rising linearly with height pushes the body down by its area times the gradient
// (Archimedes, with the sign of a pressure force); the midpoint rule is exact for a linear
// pressure on straight faces. Lift and drag are that force in the free stream's axes.
TEST(Forces, LinearPressureGivesTheBuoyancyOfTheBodyInWindAxes) {
  const double G = 0.3, alpha = 20.0;
  Body b;
  make_body(b, alpha);
  set_wall_pressure(b, [&](Vec2 x) { return b.problem.reference.p + G * x.y; });
  ForceReference ref;
  ref.chord = 2.0;
  const Forces f = compute_forces(b.problem, b.ws, ref);
  const double q = dynamic_pressure(b.problem.reference);
  EXPECT_NEAR(q, 0.5 * 0.25, 1e-15);
  const double fy = -G * b.area;
  EXPECT_NEAR(f.cx, 0.0, 1e-13);
  EXPECT_NEAR(f.cy, fy / (q * ref.chord), 1e-13);
  const double a = alpha * std::numbers::pi / 180.0;
  EXPECT_NEAR(f.cd, fy * std::sin(a) / (q * ref.chord), 1e-13);
  EXPECT_NEAR(f.cl, fy * std::cos(a) / (q * ref.chord), 1e-13);
  // Every face normal of a regular polygon passes through its centre: no moment about it.
  ref.moment_center = b.centroid;
  EXPECT_NEAR(norm(b.centroid - Vec2{0.5, 0.0}), 0.0, 1e-15);
  EXPECT_NEAR(compute_forces(b.problem, b.ws, ref).cm, 0.0, 1e-13);
  // About a point a distance d ahead of the centre (toward -x, the nose), the downward force
  // turns the nose up: cm = -F_y d / (q c^2), positive.
  ref.moment_center = b.centroid - Vec2{0.25, 0.0};
  EXPECT_NEAR(compute_forces(b.problem, b.ws, ref).cm, -fy * 0.25 / (q * ref.chord * ref.chord), 1e-13);
}

// Only slip walls count: the same pressures on a far-field marker add nothing.
TEST(Forces, OnlySlipWallsCount) {
  Body b;
  make_body(b, 0.0);
  for (auto& bc : b.problem.boundary) bc.kind = BcKind::farfield;
  set_wall_pressure(b, [&](Vec2 x) { return b.problem.reference.p + x.y; });
  const Forces f = compute_forces(b.problem, b.ws, ForceReference{});
  EXPECT_EQ(f.cl, 0.0);
  EXPECT_EQ(f.cd, 0.0);
  EXPECT_TRUE(wall_pressure_coefficients(b.problem, b.ws).empty());
}

TEST(Forces, WallCpAtEveryWallFaceMidpoint) {
  Body b;
  make_body(b, 0.0);
  set_wall_pressure(b, [&](Vec2 x) { return b.problem.reference.p + 0.1 * x.x; });
  const auto cp = wall_pressure_coefficients(b.problem, b.ws);
  ASSERT_EQ(cp.size(), b.loop.size());
  const double q = dynamic_pressure(b.problem.reference);
  for (const WallPoint& w : cp) {
    EXPECT_EQ(b.g.faces.right[w.face], kNoCell);
    EXPECT_EQ(w.x, b.g.face_center[w.face]);
    EXPECT_NEAR(w.cp, 0.1 * w.x.x / q, 1e-13);
    // The midpoints lie on the chords of the circle: inside it, close to its radius.
    EXPECT_NEAR(norm(w.x - Vec2{0.5, 0.0}), 0.5 * std::cos(std::numbers::pi / 48), 1e-13);
  }
}

TEST(Forces, DragDirectionFollowsTheFreeStream) {
  const Vec2 d = drag_direction(freestream_state(0.7, 90.0));
  EXPECT_NEAR(d.x, 0.0, 1e-15);
  EXPECT_NEAR(d.y, 1.0, 1e-15);
  // At rest: +x, and no coefficients (no dynamic pressure to divide by).
  EXPECT_EQ(drag_direction(Primitive{1.0, 0.0, 0.0, 1.0}), (Vec2{1.0, 0.0}));
  Body b;
  make_body(b, 0.0);
  b.problem.reference = Primitive{1.0, 0.0, 0.0, 1.0};
  set_wall_pressure(b, [](Vec2 x) { return 1.0 + x.y; });
  const Forces f = compute_forces(b.problem, b.ws, ForceReference{});
  EXPECT_EQ(f.cl, 0.0);
  EXPECT_EQ(f.cy, 0.0);
}
