#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "hymesh/fv_geometry.hpp"
#include "hymesh/gradient.hpp"
#include "hymesh/limiter.hpp"
#include "solver_test_meshes.hpp"

using namespace hymesh;

namespace {

std::array<double, 4> as_array(const Primitive& w) { return {w.rho, w.u, w.v, w.p}; }

struct Limited {
  FvGeometry g;
  std::vector<Primitive> W, face_W;
  std::vector<PrimitiveGradient> grad;
  std::vector<LimiterValues> phi;
};

// Gradients by least squares of the cell values (as the residual computes them), then phi.
Limited limit(const Mesh& mesh, Primitive (*field)(Vec2), double kappa) {
  Limited l;
  l.g = build_fv_geometry(mesh);
  for (Index c = 0; c < l.g.num_cells(); ++c) l.W.push_back(field(l.g.centroid[c]));
  l.face_W.resize(static_cast<std::size_t>(l.g.num_faces()));
  for (Index f = l.g.faces.num_interior; f < l.g.num_faces(); ++f) l.face_W[f] = field(l.g.face_center[f]);
  l.grad.resize(l.W.size());
  compute_gradients(build_lsq_gradient(l.g), l.W, l.face_W, l.grad);
  l.phi.resize(l.W.size());
  venkatakrishnan_limiter(l.g, l.W, l.face_W, l.grad, kappa, 1.0, l.phi);
  return l;
}

Primitive linear(Vec2 x) { return {1.0 + x.x, 0.5 * x.y, x.x - x.y, 2.0 + 0.3 * x.x + 0.7 * x.y}; }

// A field with steep fronts and extrema: where a limiter has to act.
Primitive rough(Vec2 x) {
  const double s = std::tanh(40.0 * (x.x + 0.3 * x.y - 0.55));
  return {1.0 + 0.5 * s, std::sin(9.0 * x.x) * std::cos(7.0 * x.y), s * x.y, 1.0 + 0.2 * std::cos(11.0 * x.x * x.y)};
}

bool interior_cell(const FvGeometry& g, Index c) {
  for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k)
    if (g.faces.right[g.cell_faces[k]] == kNoCell) return false;
  return true;
}

}  // namespace

// A linear field on a uniform grid: every neighbour lies twice as far as the face midpoint
// (D1 = 2 D2), where Venkatakrishnan's function is 1 whatever the threshold (to round-off in
// D1 and D2).
TEST(Limiter, LinearFieldOnAUniformGridIsNotLimited) {
  RectangleGrid grid;
  grid.nx = grid.ny = 6;
  for (double kappa : {0.0, 0.05, 10.0}) {
    const Limited l = limit(rectangle_quads(grid), linear, kappa);
    int checked = 0;
    for (Index c = 0; c < l.g.num_cells(); ++c) {
      if (!interior_cell(l.g, c)) continue;
      ++checked;
      for (int v = 0; v < 4; ++v) EXPECT_NEAR(l.phi[c][v], 1.0, 1e-12) << "kappa " << kappa << " cell " << c;
    }
    EXPECT_EQ(checked, 16);
  }
}

// Without threshold (kappa = 0) the limited reconstruction q_c + phi grad . (x_f - x_c) stays
// within the cell's and its neighbours' values at every face: phi <= D1 / D2.
TEST(Limiter, WithoutThresholdTheReconstructionIsBoundedByTheNeighbours) {
  for (const Mesh& mesh : {test::triangle_mesh(12), test::quad_mesh(12), test::polygon_mesh(12)}) {
    const Limited l = limit(mesh, rough, 0.0);
    int limited = 0;
    for (Index c = 0; c < l.g.num_cells(); ++c) {
      const auto qc = as_array(l.W[c]);
      auto lo = qc, hi = qc;
      for (Index k = l.g.cell_face_offsets[c]; k < l.g.cell_face_offsets[c + 1]; ++k) {
        const Index f = l.g.cell_faces[k];
        const Index r = l.g.faces.right[f];
        const Index n = l.g.faces.left[f] == c ? r : l.g.faces.left[f];
        const auto qn = as_array(r == kNoCell ? l.face_W[f] : l.W[n]);
        for (int v = 0; v < 4; ++v) lo[v] = std::min(lo[v], qn[v]), hi[v] = std::max(hi[v], qn[v]);
      }
      for (int v = 0; v < 4; ++v) {
        EXPECT_GE(l.phi[c][v], 0.0);
        EXPECT_LE(l.phi[c][v], 1.0);
        limited += l.phi[c][v] < 1.0;
      }
      for (Index k = l.g.cell_face_offsets[c]; k < l.g.cell_face_offsets[c + 1]; ++k) {
        const Vec2 d = l.g.face_center[l.g.cell_faces[k]] - l.g.centroid[c];
        for (int v = 0; v < 4; ++v) {
          const double q = qc[v] + l.phi[c][v] * dot(l.grad[c][v], d);
          const double tol = 1e-12 * (1.0 + std::fabs(qc[v]));
          EXPECT_GE(q, lo[v] - tol) << "cell " << c << " variable " << v;
          EXPECT_LE(q, hi[v] + tol) << "cell " << c << " variable " << v;
        }
      }
    }
    // The field is rough enough that the bound is exercised, not met by phi = 1 everywhere.
    EXPECT_GT(limited, l.g.num_cells() / 4);
  }
}

// At a strict local maximum the gradient points up toward some face, where no neighbour is
// higher: D1 = 0 there, and without threshold phi = 0 (first order at extrema).
TEST(Limiter, ZeroAtAStrictExtremumWithoutThreshold) {
  const Mesh mesh = test::triangle_mesh(5);
  const auto bump = [](Vec2 x) {
    const double r2 = (x.x - 0.5) * (x.x - 0.5) + (x.y - 0.5) * (x.y - 0.5);
    return Primitive{1.0 + std::exp(-8.0 * r2), 1.0, 1.0, 1.0};
  };
  const Limited l = limit(mesh, +bump, 0.0);
  Index top = 0;
  for (Index c = 1; c < l.g.num_cells(); ++c)
    if (l.W[c].rho > l.W[top].rho) top = c;
  ASSERT_TRUE(norm(l.grad[top][0]) > 0.0);
  EXPECT_EQ(l.phi[top][0], 0.0);
  // A constant variable has a zero gradient and is never limited.
  EXPECT_EQ(l.phi[top][1], 1.0);
  // With the threshold, the same extremum is limited only where the bump is large against it.
  const Limited soft = limit(mesh, +bump, 1.0);
  EXPECT_GT(soft.phi[top][0], 0.9);
}

// A large threshold turns the limiter off (phi -> 1 like 1 - O((D / eps)^2)).
TEST(Limiter, LargeThresholdLeavesTheReconstructionAlone) {
  const Limited l = limit(test::triangle_mesh(12), rough, 1e4);
  for (Index c = 0; c < l.g.num_cells(); ++c)
    for (int v = 0; v < 4; ++v) EXPECT_GT(l.phi[c][v], 1.0 - 1e-6) << c;
}

// The velocity threshold is scaled by the given velocity scale: velocity variations small
// against it are not limited, the same variations with scale 1 are; density and pressure,
// whose thresholds come from the cell's own values, are untouched.
TEST(Limiter, VelocityThresholdScalesWithTheGivenScale) {
  const Limited l = limit(test::triangle_mesh(12), rough, 0.05);
  std::vector<LimiterValues> phi(l.W.size());
  venkatakrishnan_limiter(l.g, l.W, l.face_W, l.grad, 0.05, 1e5, phi);
  double min_default = 1.0, min_scaled = 1.0;
  for (std::size_t c = 0; c < phi.size(); ++c) {
    min_default = std::min(min_default, l.phi[c][1]);
    min_scaled = std::min(min_scaled, phi[c][1]);
    EXPECT_EQ(phi[c][0], l.phi[c][0]);
    EXPECT_EQ(phi[c][3], l.phi[c][3]);
  }
  EXPECT_LT(min_default, 0.5);
  EXPECT_GT(min_scaled, 1.0 - 1e-6);
}

// The Euler equations are unchanged by scaling density and pressure together (velocity fixed),
// and so is the limiter: the same rough flow at a millionth of the density and pressure (a
// region near vacuum) is limited exactly as at unit scale. A threshold in free-stream units
// would turn the limiter off there (phi -> 1), which this would catch.
TEST(Limiter, DensityAndPressureScalingLeavesTheLimiterUnchanged) {
  const Mesh mesh = test::polygon_mesh(12);
  const Limited unit = limit(mesh, rough, 0.05);
  const Limited thin = limit(mesh, +[](Vec2 x) {
    Primitive w = rough(x);
    w.rho *= 1e-6;
    w.p *= 1e-6;
    return w;
  }, 0.05);
  int limited = 0;
  for (std::size_t c = 0; c < unit.phi.size(); ++c)
    for (int v = 0; v < 4; ++v) {
      EXPECT_NEAR(thin.phi[c][v], unit.phi[c][v], 1e-9) << "cell " << c << " variable " << v;
      limited += unit.phi[c][v] < 0.9;
    }
  EXPECT_GT(limited, 20);
}

// Newton's method needs phi differentiable in the state. Here the gradient of one cell turns
// through a full circle while its neighbours stay fixed, so the face that limits the cell most
// changes several times. Where phi is smooth its second difference over a step h, divided by
// h^2, tends to phi'' as h shrinks; at a kink (a plain minimum over faces switching face) it
// grows like 1/h. So the largest scaled second difference must not grow when h is quartered.
TEST(Limiter, SmoothAsTheLimitingFaceChanges) {
  const Mesh mesh = test::quad_mesh(3);
  const FvGeometry g = build_fv_geometry(mesh);
  const Index c = 4;  // the centre cell: four face neighbours
  std::vector<Primitive> W(9, Primitive{1.0, 0.0, 0.0, 1.0});
  const double rho[9] = {1.0, 1.3, 1.0, 0.8, 1.0, 1.1, 1.0, 0.9, 1.0};
  for (int i = 0; i < 9; ++i) W[i].rho = rho[i];
  std::vector<Primitive> face_W(static_cast<std::size_t>(g.num_faces()), Primitive{1.0, 0.0, 0.0, 1.0});
  std::vector<PrimitiveGradient> grad(9);
  std::vector<LimiterValues> phi(9);
  const double pi = std::acos(-1.0);
  const auto phi_at = [&](double theta) {
    grad[c][0] = Vec2{std::cos(theta), 0.6 * std::sin(theta)} * 2.5;
    venkatakrishnan_limiter(g, W, face_W, grad, 0.05, 1.0, phi);
    return phi[c][0];
  };
  const auto largest_second_difference = [&](int steps) {
    const double h = 2.0 * pi / steps;
    double worst = 0.0, lowest = 1.0;
    for (int i = 0; i < steps; ++i) {
      const double t = i * h;
      const double p = phi_at(t);
      lowest = std::min(lowest, p);
      worst = std::max(worst, std::fabs(phi_at(t + h) - 2.0 * p + phi_at(t - h)) / (h * h));
    }
    EXPECT_LT(lowest, 0.8);  // the limiter acts along the way
    return worst;
  };
  const double coarse = largest_second_difference(2000);
  const double fine = largest_second_difference(8000);
  EXPECT_LT(fine, 1.5 * coarse) << "coarse " << coarse << " fine " << fine;
}
