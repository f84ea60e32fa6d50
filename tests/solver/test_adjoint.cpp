#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/adjoint.hpp"
#include "hymesh/error.hpp"
#include "hymesh/jacobian.hpp"
#include "hymesh/steady_solver.hpp"
#include "solver_test_problems.hpp"

using namespace hymesh;

namespace {

// First-order Rusanov: the scheme whose Jacobian jacobian.hpp assembles exactly, so its adjoint
// must predict output changes to the accuracy of the differences. The top is an outflow, not
// the characteristic far field: there the free stream runs along the boundary (u . n = 0),
// where the far-field condition switches between inflow and outflow and the residual has a kink
// that no linearisation follows (the Jacobian there differed from residual differences by 19 % of the largest entry).
std::unique_ptr<test::RampCase> first_order_ramp() {
  auto rc = test::ramp_case(24, 16, 1);
  rc->problem.disc.flux.scheme = FluxScheme::rusanov;
  for (std::size_t m = 0; m < rc->geometry.markers.size(); ++m)
    if (rc->geometry.markers[m] == "top") rc->problem.boundary[m].kind = BcKind::supersonic_outflow;
  return rc;
}

std::vector<Conserved> converged_state(const EulerProblem& p) {
  std::vector<Conserved> U(p.geometry->num_cells(), to_conserved(p.reference));
  SolverOptions so;
  so.residual_drop_orders = 12.0;
  so.max_iterations = 400;
  const SolveResult r = solve_steady(p, so, U);
  EXPECT_TRUE(r.converged) << r.message;
  return U;
}

void set_inflow_mach(EulerProblem& p, double mach) {
  for (BoundaryCondition& bc : p.boundary) bc.state = freestream_state(mach, 0.0);
}

double drag(const EulerProblem& p, const std::vector<Conserved>& U) {
  ResidualWorkspace ws;
  std::vector<Conserved> R(U.size());
  compute_residual(p, U, R, ws);
  return compute_forces(p, ws, ForceReference{}).cd;
}

}  // namespace

TEST(Adjoint, ForceGradientMatchesDifferencesOfTheForces) {
  auto rc = first_order_ramp();
  const EulerProblem& p = rc->problem;
  std::vector<Conserved> U(p.geometry->num_cells()), V(U.size());
  for (std::size_t c = 0; c < U.size(); ++c) {
    const Vec2 x = p.geometry->centroid[c];
    Primitive w = p.reference;
    w.rho *= 1.0 + 0.2 * std::sin(3.0 * x.x);
    w.u *= 1.0 + 0.1 * x.y;
    w.v = 0.1 * w.u * std::cos(2.0 * x.y);
    w.p *= 1.0 + 0.3 * x.x;
    U[c] = to_conserved(w);
    const double t = static_cast<double>(c);
    V[c] = {std::sin(1.0 + t), std::cos(2.0 * t), std::sin(0.5 * t), std::cos(0.3 + t)};
  }
  const auto dc = force_coefficient_gradient(p, U, drag_direction(p.reference), ForceReference{});
  double predicted = 0.0;
  for (std::size_t c = 0; c < U.size(); ++c)
    for (int k = 0; k < 4; ++k) predicted += dc[c][k] * V[c][k];
  const double e = 1e-6;
  const auto [Up, Um] = test::plus_minus(U, V, e);
  const double fd = (drag(p, Up) - drag(p, Um)) / (2.0 * e);
  ASSERT_GT(std::abs(fd), 1e-3);
  EXPECT_NEAR(predicted, fd, 1e-6 * std::abs(fd));
}

TEST(Adjoint, TransposeMirrorsEveryBlock) {
  auto rc = first_order_ramp();
  const EulerProblem& p = rc->problem;
  const std::vector<Conserved> U(p.geometry->num_cells(), to_conserved(p.reference));
  BlockCsr J = cell_graph_pattern(*p.geometry);
  assemble_jacobian(p, U, {}, J);
  const BlockCsr T = transpose_blocks(J);
  // x . (J y) = (T x) . y for any x, y.
  const std::size_t n = 4 * U.size();
  std::vector<double> x(n), y(n), Jy(n), Tx(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    x[i] = std::sin(0.7 * t + 0.1);
    y[i] = std::cos(1.3 * t);
  }
  multiply(J, y, Jy);
  multiply(T, x, Tx);
  double a = 0.0, b = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    a += x[i] * Jy[i];
    b += Tx[i] * y[i];
    scale += std::abs(x[i] * Jy[i]);
  }
  EXPECT_NEAR(a, b, 1e-12 * scale);
  // Not the matrix itself: the wall and inflow blocks are not symmetric.
  double asym = 0.0;
  for (std::size_t k = 0; k < J.blocks.size(); ++k) asym = std::max(asym, (J.blocks[k] - T.blocks[k]).cwiseAbs().maxCoeff());
  EXPECT_GT(asym, 1e-3);
}

TEST(Adjoint, PredictsTheDragChangeOfAnInflowMachChange) {
  // dC/da = psi . dR/da: the adjoint of the converged M 3 ramp against two more solves at
  // M 3 -+ 0.002.
  auto rc = first_order_ramp();
  EulerProblem& p = rc->problem;
  const std::vector<Conserved> U = converged_state(p);
  const auto dc = force_coefficient_gradient(p, U, drag_direction(p.reference), ForceReference{});
  const AdjointResult adj = solve_adjoint(p, U, dc);
  ASSERT_TRUE(adj.converged) << adj.drop_orders << " orders in " << adj.linear_iterations << " iterations";

  const double da = 2e-3;
  set_inflow_mach(p, 3.0 + da);
  const auto Rp = compute_residual(p, U);
  const double cp = drag(p, converged_state(p));
  set_inflow_mach(p, 3.0 - da);
  const auto Rm = compute_residual(p, U);
  const double cm = drag(p, converged_state(p));
  set_inflow_mach(p, 3.0);

  double predicted = 0.0;
  for (std::size_t c = 0; c < U.size(); ++c)
    for (int k = 0; k < 4; ++k) predicted += adj.psi[c][k] * (Rp[c][k] - Rm[c][k]) / (2.0 * da);
  const double measured = (cp - cm) / (2.0 * da);
  ASSERT_GT(std::abs(measured), 1e-4);
  EXPECT_NEAR(predicted, measured, 1e-3 * std::abs(measured));
}

// A Krylov solve cut short stops unconverged and says so; the default one is tighter than the
// six orders it asks for and agrees with a solve to eight.
TEST(Adjoint, AnUnconvergedSolveSaysSo) {
  auto rc = first_order_ramp();
  const EulerProblem& p = rc->problem;
  const std::vector<Conserved> U = converged_state(p);
  const auto dc = force_coefficient_gradient(p, U, drag_direction(p.reference), ForceReference{});
  const AdjointResult reference = solve_adjoint(p, U, dc);
  ASSERT_TRUE(reference.converged) << reference.message;
  EXPECT_GE(reference.drop_orders, 6.0);
  AdjointOptions tight;
  tight.drop_orders = 8.0;
  const AdjointResult fine = solve_adjoint(p, U, dc, tight);
  ASSERT_TRUE(fine.converged) << fine.message;
  double diff = 0.0, scale = 0.0;
  for (std::size_t c = 0; c < U.size(); ++c)
    for (int k = 0; k < 4; ++k) {
      diff = std::max(diff, std::abs(fine.psi[c][k] - reference.psi[c][k]));
      scale = std::max(scale, std::abs(fine.psi[c][k]));
    }
  EXPECT_LT(diff, 1e-4 * scale);
  AdjointOptions short_space;
  short_space.krylov.restart = 2;
  short_space.krylov.max_iterations = 6;
  const AdjointResult stuck = solve_adjoint(p, U, dc, short_space);
  EXPECT_FALSE(stuck.converged);
  EXPECT_LT(stuck.drop_orders, 6.0);
  EXPECT_EQ(stuck.linear_iterations, 6);
  EXPECT_FALSE(stuck.message.empty());
}

TEST(Adjoint, WrongSizesAreRejected) {
  auto rc = first_order_ramp();
  const EulerProblem& p = rc->problem;
  const std::vector<Conserved> U(p.geometry->num_cells(), to_conserved(p.reference));
  const std::vector<Conserved> short_gradient(3, Conserved{});
  EXPECT_THROW(solve_adjoint(p, U, short_gradient), InputError);
  EXPECT_THROW(force_coefficient_gradient(p, std::span<const Conserved>(U).first(5), Vec2{1.0, 0.0},
                                          ForceReference{}),
               InputError);
}
