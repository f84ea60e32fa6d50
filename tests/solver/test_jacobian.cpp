#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/euler_flux.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/jacobian.hpp"
#include "hymesh/petsc_krylov.hpp"
#include "hymesh/numerical_flux.hpp"
#include "solver_test_meshes.hpp"
#include "solver_test_problems.hpp"

using namespace hymesh;

namespace {
// Central differences of a flux with respect to one argument.
template <class F>
Block4 central_difference(F&& flux, const Conserved& U) {
  Block4 J;
  for (int j = 0; j < 4; ++j) {
    const double h = 1e-6 * (1.0 + std::abs(U[j]));
    Conserved Up = U, Um = U;
    Up[j] += h;
    Um[j] -= h;
    const Conserved Fp = flux(Up), Fm = flux(Um);
    for (int i = 0; i < 4; ++i) J(i, j) = (Fp[i] - Fm[i]) / (2.0 * h);
  }
  return J;
}
}  // namespace

TEST(Jacobian, PhysicalFluxMatchesFiniteDifferences) {
  const Conserved U = to_conserved({1.2, 0.4, -0.3, 0.9});
  const Vec2 n{0.6, 0.8};
  const Block4 A = euler_flux_jacobian(U, n);
  const Block4 D = central_difference([&](const Conserved& V) { return euler_flux(V, n); }, U);
  EXPECT_LT((A - D).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Jacobian, RusanovIsExact) {
  const Conserved UL = to_conserved({1.2, 0.4, -0.3, 0.9}), UR = to_conserved({0.9, 0.1, 0.2, 0.7});
  const Vec2 n{0.6, -0.8};
  FluxOptions opt;
  opt.scheme = FluxScheme::rusanov;
  Block4 JL, JR;
  numerical_flux_jacobian(opt, UL, UR, n, JL, JR);
  const Block4 DL = central_difference(
      [&](const Conserved& V) { Conserved F; rusanov_flux(V, UR, n, F); return F; }, UL);
  const Block4 DR = central_difference(
      [&](const Conserved& V) { Conserved F; rusanov_flux(UL, V, n, F); return F; }, UR);
  EXPECT_LT((JL - DL).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((JR - DR).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(Jacobian, RoeLinearisationConvergesToTheExactJacobian) {
  // The frozen-dissipation Jacobian differs from the exact one by O(|UR - UL|): halving the jump
  // must roughly halve the error, and at a zero jump it must match.
  const Conserved UL = to_conserved({1.0, 0.5, 0.1, 0.8});
  const Primitive dw{0.2, -0.15, 0.1, 0.25};
  const Vec2 n{0.8, 0.6};
  FluxOptions opt;
  opt.scheme = FluxScheme::roe;
  double prev = 0.0;
  for (int level = 0; level < 4; ++level) {
    const double s = std::ldexp(1.0, -level);
    const Primitive wl = to_primitive(UL);
    const Conserved UR = to_conserved({wl.rho + s * dw.rho, wl.u + s * dw.u, wl.v + s * dw.v, wl.p + s * dw.p});
    Block4 JL, JR;
    numerical_flux_jacobian(opt, UL, UR, n, JL, JR);
    const Block4 DL = central_difference(
        [&](const Conserved& V) { Conserved F; roe_flux(V, UR, n, opt.entropy_fix, F); return F; }, UL);
    const double err = (JL - DL).cwiseAbs().maxCoeff();
    if (level > 0) {
      EXPECT_LT(err, 0.7 * prev) << "level " << level;
    }
    prev = err;
  }
  EXPECT_LT(prev, 0.05);
}

TEST(Jacobian, AssembledMatrixMatchesResidualDifferences) {
  // First-order Rusanov residual on a triangle mesh with far-field and wall boundaries:
  // J v against (R(U + e v) - R(U - e v)) / 2e for a random-ish direction v.
  Mesh mesh = test::triangle_mesh(6);
  const FvGeometry g = build_fv_geometry(mesh);
  EulerProblem p;
  p.geometry = &g;
  p.disc.order = 1;
  p.disc.flux.scheme = FluxScheme::rusanov;
  BoundaryCondition far;
  far.kind = BcKind::farfield;
  far.state = freestream_state(0.5, 10.0);
  p.boundary.assign(g.markers.size(), far);
  p.boundary[0].kind = BcKind::slip_wall;  // bottom
  p.reference = far.state;
  std::vector<Conserved> U(g.num_cells()), V(g.num_cells());
  for (Index c = 0; c < g.num_cells(); ++c) {
    const Vec2 x = g.centroid[c];
    U[c] = to_conserved({1.0 + 0.2 * std::sin(3 * x.x), 0.5 + 0.1 * x.y, 0.1 * std::cos(2 * x.y), 0.7 + 0.1 * x.x});
    V[c] = {std::sin(1.0 + c), std::cos(2.0 * c), std::sin(0.5 * c), std::cos(0.3 + c)};
  }
  BlockCsr J = cell_graph_pattern(g);
  assemble_jacobian(p, U, {}, J);
  const std::size_t N = 4 * U.size();
  std::vector<double> v(N), Jv(N);
  for (std::size_t c = 0; c < U.size(); ++c)
    for (int k = 0; k < 4; ++k) v[4 * c + k] = V[c][k];
  multiply(J, v, Jv);
  const double e = 1e-6;
  const auto [Up, Um] = test::plus_minus(U, V, e);
  const auto Rp = compute_residual(p, Up), Rm = compute_residual(p, Um);
  double err = 0.0, scale = 0.0;
  for (std::size_t c = 0; c < U.size(); ++c)
    for (int k = 0; k < 4; ++k) {
      const double fd = (Rp[c][k] - Rm[c][k]) / (2 * e);
      err = std::max(err, std::abs(fd - Jv[4 * c + k]));
      scale = std::max(scale, std::abs(fd));
    }
  EXPECT_LT(err, 1e-5 * scale);
}

TEST(Jacobian, TheAssembledMatrixSolvesWithPetscGmres) {
  Mesh mesh = test::quad_mesh(6);
  const FvGeometry g = build_fv_geometry(mesh);
  EulerProblem p;
  p.geometry = &g;
  p.disc.order = 1;
  BoundaryCondition far;
  far.kind = BcKind::farfield;
  far.state = freestream_state(0.8, 1.25);
  p.boundary.assign(g.markers.size(), far);
  std::vector<Conserved> U(g.num_cells(), to_conserved(far.state));
  std::vector<double> diag(g.num_cells(), 0.5);
  BlockCsr J = cell_graph_pattern(g);
  assemble_jacobian(p, U, diag, J);
  std::vector<double> b(4 * U.size()), x(b.size()), Ax(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::sin(0.1 * static_cast<double>(i));
  KrylovOptions opt;
  opt.relative_tolerance = 1e-10;
  opt.max_iterations = 200;
  opt.ilu_levels = 0;
  KrylovSolver ksp(J, opt);
  ksp.set_matrix(J);
  const KrylovResult r = ksp.solve({}, b, x);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_LE(r.relative_residual, 1e-10);
  multiply(J, x, Ax);
  double err = 0.0, bn = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    err += (Ax[i] - b[i]) * (Ax[i] - b[i]);
    bn += b[i] * b[i];
  }
  EXPECT_LT(std::sqrt(err / bn), 1e-9);
}
