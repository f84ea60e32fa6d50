#include <gtest/gtest.h>

#include <cmath>
#include <omp.h>

#include "hymesh/error.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/steady_solver.hpp"
#include "solver_test_problems.hpp"

using namespace hymesh;

using test::ramp_case;

TEST(SteadySolver, ImplicitConvergesTheRampAndFindsTheShock) {
  auto rc = ramp_case(36, 24, 2);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions so;
  so.residual_drop_orders = 8.0;
  so.max_iterations = 200;
  so.cfl = 5.0;
  so.cfl_max = 300.0;  // the first-order linearisation of a second-order residual allows no more
  const SolveResult r = solve_steady(rc->problem, so, U);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_GE(r.drop_orders, 8.0);
  // Mean wall pressure on the ramp's second half, against the oblique-shock value 6.356.
  double sum = 0.0;
  int count = 0;
  for (const WallPoint& w : r.wall_cp)
    if (w.x.x > 1.0) {
      sum += w.cp;
      ++count;
    }
  ASSERT_GT(count, 0);
  const Primitive& inf = rc->problem.reference;
  const double q = 0.5 * inf.rho * (inf.u * inf.u + inf.v * inf.v);
  const double p_ratio = (sum / count * q + inf.p) / inf.p;
  EXPECT_NEAR(p_ratio, 6.356, 0.1 * 6.356);
}

TEST(SteadySolver, EndGameReachesTheSameSolution) {
  // The end game only changes how the frozen-limiter system is solved (CFL ceiling, linear
  // tolerance, Jacobian reuse), never the system: every variant must end on the same state.
  // Measured here (36 x 24 ramp, 9 orders): plain 132 iterations; Jacobian reuse alone 132
  // (fewer assemblies); ceiling 3000 197; tolerance 0.1 206; all three 265. Which parts pay depends on the case
  // (SU2's NACA 0012 mesh gains from all three), hence off by default.
  auto rc = ramp_case(36, 24, 2);
  std::vector<Conserved> plain(rc->geometry.num_cells(), to_conserved(rc->problem.reference)), fast = plain;
  SolverOptions so;
  so.residual_drop_orders = 9.0;
  so.max_iterations = 400;
  so.cfl = 5.0;
  so.cfl_max = 300.0;
  const SolveResult a = solve_steady(rc->problem, so, plain);
  so.cfl_max_end_game = 3000.0;
  so.linear_tolerance_end_game = 0.1;
  so.jacobian_reuse = 1000;
  const SolveResult b = solve_steady(rc->problem, so, fast);
  so.cfl_max_end_game = 0.0;
  so.linear_tolerance_end_game = 0.0;
  std::vector<Conserved> reuse = plain;
  std::fill(reuse.begin(), reuse.end(), to_conserved(rc->problem.reference));
  const SolveResult c = solve_steady(rc->problem, so, reuse);
  ASSERT_TRUE(a.converged) << a.message;
  ASSERT_TRUE(b.converged) << b.message;
  ASSERT_TRUE(c.converged) << c.message;
  EXPECT_LE(c.iterations, a.iterations);  // reusing the Jacobian does not slow this case down
  for (const auto* other : {&fast, &reuse}) {
    double diff = 0.0;
    for (std::size_t i = 0; i < plain.size(); ++i)
      for (int k = 0; k < 4; ++k) diff = std::max(diff, std::abs(plain[i][k] - (*other)[i][k]));
    EXPECT_LT(diff, 1e-6);
  }
  EXPECT_NEAR(a.forces.cd, b.forces.cd, 1e-8);
  EXPECT_NEAR(a.forces.cd, c.forces.cd, 1e-8);
}

TEST(SteadySolver, LimiterRefreshesReachAStateTheLiveLimiterKeeps) {
  // A limiter frozen during the transient (here after 0.3 orders, the shock still forming) fixes
  // phi of a state that is not the solution: the frozen problem converges, but evaluated with its
  // own live limiter the converged state is far from steady. Refreshing phi (blended half and
  // half) at each 5-order point until the forces stop changing must end on a state the live
  // limiter nearly keeps.
  auto rc = ramp_case(36, 24, 2);
  const std::vector<Conserved> start(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions so;
  so.residual_drop_orders = 9.0;
  so.max_iterations = 600;
  so.cfl = 5.0;
  so.cfl_max = 300.0;
  so.freeze_limiter_orders = 0.3;
  std::vector<Conserved> early = start, refreshed = start;
  const SolveResult a = solve_steady(rc->problem, so, early);
  so.limiter_refreshes = 10;
  so.limiter_refresh_orders = 5.0;
  so.refresh_force_tolerance = 1e-6;
  so.limiter_refresh_weight = 0.5;
  const SolveResult b = solve_steady(rc->problem, so, refreshed);
  ASSERT_TRUE(a.converged) << a.message;
  ASSERT_TRUE(b.converged) << b.message;
  EXPECT_EQ(a.limiter_refreshes, 0);
  EXPECT_GE(b.limiter_refreshes, 1);
  EXPECT_TRUE(b.limiter_settled) << b.message;
  EXPECT_EQ(b.refresh_points.size(), static_cast<std::size_t>(b.limiter_refreshes));
  EXPECT_LE(b.refresh_force_change, 1e-6);
  const auto live_residual = [&](const std::vector<Conserved>& U) {
    return residual_norm(rc->geometry, compute_residual(rc->problem, U));
  };
  const double live_early = live_residual(early), live_refreshed = live_residual(refreshed);
  // Measured: 0.65 early, 0.0067 refreshed (9 refreshes), from 5.4 at the start. Unblended
  // (weight 1) the refreshes overshoot, do not settle in 10, and leave 0.16.
  EXPECT_LT(live_refreshed, 0.05 * live_early) << live_early << " " << live_refreshed;
}

TEST(SteadySolver, LimiterRefreshWeightOutsideItsRangeIsRejected) {
  auto rc = ramp_case(8, 6, 2);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions so;
  so.limiter_refresh_weight = 0.0;
  EXPECT_THROW(solve_steady(rc->problem, so, U), InputError);
}

TEST(SteadySolver, ExplicitRungeKuttaReducesTheResidual) {
  auto rc = ramp_case(24, 16, 1);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions so;
  so.scheme = TimeScheme::explicit_rk;
  so.cfl = 1.0;
  so.max_iterations = 400;
  so.residual_drop_orders = 2.0;
  const SolveResult r = solve_steady(rc->problem, so, U);
  EXPECT_TRUE(r.converged) << r.message;
}

TEST(SteadySolver, OneAndTwoThreadsGiveTheSameIterates) {
  std::vector<std::vector<Conserved>> results;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    // Big enough that the loops run in parallel (more than 4096 cells).
    auto rc = ramp_case(96, 48, 2);
    std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
    SolverOptions so;
    so.max_iterations = 6;
    so.cfl = 5.0;
    so.cfl_max = 300.0;
    solve_steady(rc->problem, so, U);
    SolverOptions ex;
    ex.scheme = TimeScheme::explicit_rk;
    ex.max_iterations = 4;
    solve_steady(rc->problem, ex, U);
    results.push_back(U);
  }
  for (std::size_t c = 0; c < results[0].size(); ++c)
    for (int k = 0; k < 4; ++k) ASSERT_EQ(results[0][c][k], results[1][c][k]) << "cell " << c;
}

TEST(SteadySolver, DivergenceStopsWithTheCellNamedAndTheLastGoodState) {
  auto rc = ramp_case(24, 16, 2);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions so;
  so.scheme = TimeScheme::explicit_rk;
  so.rk_stages = 1;
  so.cfl = 40.0;  // far beyond the explicit stability limit
  so.max_iterations = 500;
  const SolveResult r = solve_steady(rc->problem, so, U);
  EXPECT_TRUE(r.diverged);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.bad_cell, kNoCell);
  EXPECT_NE(r.message.find("cell " + std::to_string(r.bad_cell)), std::string::npos) << r.message;
  EXPECT_EQ(first_unphysical_cell(U), kNoCell);  // the returned state is the last good one
}

TEST(SteadySolver, UnphysicalInitialStateIsRejected) {
  auto rc = ramp_case(8, 4, 1);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  U[5][0] = -1.0;
  EXPECT_THROW(solve_steady(rc->problem, SolverOptions{}, U), InputError);
}
