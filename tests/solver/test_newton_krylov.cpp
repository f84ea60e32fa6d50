#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hymesh/error.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/newton_krylov.hpp"
#include "solver_test_problems.hpp"

using namespace hymesh;

// The unknowns' scales: rho, rho q, rho q, rho q^2 with q the larger of the speed and the sound
// speed, so that a flow at rest still has momentum and energy scales.
TEST(NewtonKrylov, ConservedScalesUseTheLargerOfSpeedAndSoundSpeed) {
  const Primitive subsonic{2.0, 0.3, 0.4, 2.0 / kGamma};  // c = 1, |V| = 0.5
  const auto s = conserved_scales(subsonic);
  EXPECT_DOUBLE_EQ(s[0], 2.0);
  EXPECT_NEAR(s[1], 2.0, 1e-15);
  EXPECT_NEAR(s[2], 2.0, 1e-15);
  EXPECT_NEAR(s[3], 2.0, 1e-15);
  const auto t = conserved_scales(freestream_state(3.0, 0.0));
  EXPECT_NEAR(t[1], 3.0, 1e-15);
  EXPECT_NEAR(t[3], 9.0, 1e-14);
}

namespace {

// An O-grid around NACA 0012 with the far-field vortex on, and a state whose pressure varies
// across the body so that it has lift.
struct Airfoil {
  FvGeometry g;
  EulerProblem p;
  std::vector<Conserved> U;
};

void make_airfoil(Airfoil& a, bool vortex) {
  OgridOptions o;
  o.radial_cells = 8;
  o.farfield_radius = 20.0;
  a.g = build_fv_geometry(ogrid(naca0012_loop(16, false), o));
  a.p.geometry = &a.g;
  a.p.reference = freestream_state(0.5, 2.0);
  a.p.boundary.resize(a.g.markers.size());
  for (std::size_t m = 0; m < a.g.markers.size(); ++m) {
    BoundaryCondition& bc = a.p.boundary[m];
    bc.state = a.p.reference;
    bc.kind = a.g.markers[m] == "airfoil" ? BcKind::slip_wall : BcKind::farfield;
    bc.vortex_correction = vortex && bc.kind == BcKind::farfield;
  }
  for (Index c = 0; c < a.g.num_cells(); ++c) {
    Primitive w = a.p.reference;
    w.p *= 1.0 - 0.1 * std::tanh(a.g.centroid[c].y);
    a.U.push_back(to_conserved(w));
  }
}

}  // namespace

// The residual is evaluated with the vortex at the state's own lift: afterwards the far field
// holds that lift, and R is the plain residual of the problem so set.
TEST(NewtonKrylov, EvaluationAtOwnLiftSetsTheVortexToTheForcesLift) {
  Airfoil a;
  make_airfoil(a, true);
  ASSERT_TRUE(has_vortex_correction(a.p));
  std::vector<Conserved> R(a.U.size());
  ResidualWorkspace ws;
  const Forces f = evaluate_at_own_lift(a.p, ForceReference{}, a.U, R, ws);
  EXPECT_GT(std::fabs(f.cl), 1e-3);
  for (const BoundaryCondition& bc : a.p.boundary)
    EXPECT_EQ(bc.vortex_cl, bc.kind == BcKind::farfield ? f.cl : 0.0);
  const std::vector<Conserved> plain = compute_residual(a.p, a.U);
  for (std::size_t c = 0; c < R.size(); ++c)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(R[c][k], plain[c][k]) << c;
  // The vortex changes the far-field residual: the lift is not ignored.
  set_vortex_lift(a.p, 0.0);
  const std::vector<Conserved> no_lift = compute_residual(a.p, a.U);
  double diff = 0.0;
  for (std::size_t c = 0; c < R.size(); ++c) diff += std::fabs(no_lift[c][0] - R[c][0]);
  EXPECT_GT(diff, 0.0);
}

TEST(NewtonKrylov, WithoutTheVortexTheProblemIsLeftAlone) {
  Airfoil a;
  make_airfoil(a, false);
  EXPECT_FALSE(has_vortex_correction(a.p));
  set_vortex_lift(a.p, 0.7);
  for (const BoundaryCondition& bc : a.p.boundary) EXPECT_EQ(bc.vortex_cl, 0.0);
  std::vector<Conserved> R(a.U.size());
  ResidualWorkspace ws;
  evaluate_at_own_lift(a.p, ForceReference{}, a.U, R, ws);
  for (const BoundaryCondition& bc : a.p.boundary) EXPECT_EQ(bc.vortex_cl, 0.0);
}

// Every update lowers no cell's density or pressure by more than max_update_fraction of its
// value: the states after k and k + 1 iterations (the solve is deterministic) of a ramp started
// impulsively from the free stream, where the first steps want to change the shock's cells by
// more than that.
TEST(NewtonKrylov, UpdatesLowerDensityAndPressureByAtMostTheAllowedFraction) {
  auto rc = test::ramp_case(24, 16, 1);
  SolverOptions so;
  so.max_update_fraction = 0.2;
  std::vector<Conserved> previous(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  int cut = 0;
  for (int k = 1; k <= 6; ++k) {
    so.max_iterations = k;
    std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
    const SolveResult r = solve_newton_krylov(rc->problem, so, U);
    ASSERT_FALSE(r.diverged) << r.message;
    for (std::size_t c = 0; c < U.size(); ++c) {
      const Primitive a = to_primitive(previous[c]), b = to_primitive(U[c]);
      EXPECT_GE(b.rho, (1.0 - 0.2) * a.rho * (1.0 - 1e-12)) << "iteration " << k << " cell " << c;
      EXPECT_GE(b.p, (1.0 - 0.2) * a.p * (1.0 - 1e-12)) << "iteration " << k << " cell " << c;
    }
    for (const IterationRecord& h : r.history) cut += h.limited_cells > 0;
    previous = U;
  }
  // The bound was reached somewhere, or the test shows nothing.
  EXPECT_GT(cut, 0);
}

// A converged solve's reported residual is that of the state it returns.
TEST(NewtonKrylov, TheReportedResidualIsThatOfTheReturnedState) {
  auto rc = test::ramp_case(24, 16, 1);
  SolverOptions so;
  so.residual_drop_orders = 8.0;
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  const SolveResult r = solve_newton_krylov(rc->problem, so, U);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GE(r.drop_orders, 8.0);
  const double res = residual_norm(rc->geometry, compute_residual(rc->problem, U));
  EXPECT_LE(res, r.initial_residual * 1e-8);
  for (const Conserved& u : U) EXPECT_TRUE(is_physical(u));
}

TEST(NewtonKrylov, ANonPositiveUpdateFractionIsRefused) {
  auto rc = test::ramp_case(8, 8, 1);
  SolverOptions so;
  so.max_update_fraction = 0.0;
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  EXPECT_THROW(solve_newton_krylov(rc->problem, so, U), InputError);
}
