#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "hymesh/euler_flux.hpp"

using namespace hymesh;

namespace {

std::vector<Conserved> random_states(int count) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> rho(0.2, 3.0), vel(-2.0, 2.0), p(0.1, 4.0);
  std::vector<Conserved> out;
  for (int i = 0; i < count; ++i) out.push_back(to_conserved({rho(rng), vel(rng), vel(rng), p(rng)}));
  return out;
}

Conserved rotate_momentum(const Conserved& U, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {U[0], c * U[1] - s * U[2], s * U[1] + c * U[2], U[3]};
}

void expect_near(const Conserved& a, const Conserved& b, double tol) {
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a[k], b[k], tol * (1.0 + std::fabs(b[k]))) << "component " << k;
}

}  // namespace

// The flux through a face is that of the state rotated into the face's frame, rotated back:
// F(U) . n = |n| T^-1 F(T U) . e_x, T turning n onto e_x.
TEST(EulerFlux, RotationallyInvariant) {
  for (const Conserved& U : random_states(50))
    for (double angle : {0.3, 1.7, -2.9}) {
      const Vec2 n{3.0 * std::cos(angle), 3.0 * std::sin(angle)};
      const Conserved local = euler_flux(rotate_momentum(U, -angle), {1.0, 0.0});
      Conserved back = rotate_momentum(local, angle);
      for (double& f : back) f *= 3.0;
      expect_near(euler_flux(U, n), back, 1e-13);
    }
}

// The x-direction flux written out from the primitive variables (the textbook form, not the
// conserved one the code uses), and linearity in the normal: F . n = nx F_x + ny F_y.
TEST(EulerFlux, ConsistentWithTheAnalyticFluxAndLinearInTheNormal) {
  for (const Conserved& U : random_states(50)) {
    const Primitive W = to_primitive(U);
    const double E = W.p / (kGm1 * W.rho) + 0.5 * (W.u * W.u + W.v * W.v);
    const Conserved Fx{W.rho * W.u, W.rho * W.u * W.u + W.p, W.rho * W.u * W.v, W.u * (W.rho * E + W.p)};
    const Conserved Fy{W.rho * W.v, W.rho * W.u * W.v, W.rho * W.v * W.v + W.p, W.v * (W.rho * E + W.p)};
    expect_near(euler_flux(U, {1.0, 0.0}), Fx, 1e-13);
    expect_near(euler_flux(U, {0.0, 1.0}), Fy, 1e-13);
    const Vec2 n{-0.8, 2.5};
    Conserved mix;
    for (int k = 0; k < 4; ++k) mix[k] = n.x * Fx[k] + n.y * Fy[k];
    expect_near(euler_flux(U, n), mix, 1e-13);
  }
}

// A wall face (no normal velocity) carries pressure only.
TEST(EulerFlux, NoNormalVelocityCarriesOnlyPressure) {
  const Vec2 n{0.6, 0.8};
  const Primitive W{1.3, 0.8 * 0.7, -0.6 * 0.7, 0.9};  // velocity along the face
  const Conserved F = euler_flux(to_conserved(W), n);
  EXPECT_NEAR(F[0], 0.0, 1e-15);
  EXPECT_NEAR(F[1], W.p * n.x, 1e-15);
  EXPECT_NEAR(F[2], W.p * n.y, 1e-15);
  EXPECT_NEAR(F[3], 0.0, 1e-15);
}

// The Euler flux is homogeneous of degree one in U, so its Jacobian maps U to the flux:
// A(U) U = F(U) (a check of every entry's combination, independent of finite differences).
TEST(EulerFlux, JacobianTimesTheStateIsTheFlux) {
  for (const Conserved& U : random_states(50)) {
    const Vec2 n{0.37, -1.2};
    const Block4 A = euler_flux_jacobian(U, n);
    const Eigen::Vector4d AU = A * Eigen::Vector4d(U[0], U[1], U[2], U[3]);
    const Conserved F = euler_flux(U, n);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(AU[k], F[k], 1e-12 * (1.0 + std::fabs(F[k])));
  }
}

// The Jacobian's eigenvalues are the wave speeds u.n (twice), u.n + c |n| and u.n - c |n|.
TEST(EulerFlux, JacobianEigenvaluesAreTheWaveSpeeds) {
  for (const Conserved& U : random_states(20)) {
    const Vec2 n{1.1, 0.45};
    const Primitive W = to_primitive(U);
    const double un = W.u * n.x + W.v * n.y, c = sound_speed(W) * norm(n);
    Eigen::EigenSolver<Eigen::Matrix4d> es(euler_flux_jacobian(U, n));
    std::array<double, 4> got;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(es.eigenvalues()[k].imag(), 0.0, 1e-9);
      got[k] = es.eigenvalues()[k].real();
    }
    std::sort(got.begin(), got.end());
    const std::array<double, 4> want{un - c, un, un, un + c};
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(got[k], want[k], 1e-7 * (1.0 + std::fabs(want[k])));
  }
}
