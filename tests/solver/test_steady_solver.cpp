#include <gtest/gtest.h>

#include <cmath>
#include <omp.h>

#include "hymesh/error.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/steady_solver.hpp"
#include "solver_test_problems.hpp"

using namespace hymesh;

using test::ramp_case;

TEST(SteadySolver, NewtonKrylovConvergesTheRampFromFreeStreamAndFindsTheShock) {
  auto rc = ramp_case(36, 24, 2);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions so;  // the defaults: no tuning
  so.residual_drop_orders = 10.0;
  const SolveResult r = solve_steady(rc->problem, so, U);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_GE(r.drop_orders, 10.0);
  EXPECT_LE(r.iterations, 120);
  // Against the oblique-shock value p2 / p1 = 6.356 of a 30-degree ramp at M 3.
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
  EXPECT_NEAR((sum / count * q + inf.p) / inf.p, 6.356, 0.1 * 6.356);
}

TEST(SteadySolver, TheFirstOrderStartEndsAtTheSameSolutionAndCountsBothPhases) {
  auto rc = ramp_case(36, 24, 2);
  const std::vector<Conserved> cold(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions with;
  SolverOptions without;
  without.first_order_start = false;
  std::vector<Conserved> U = cold, V = cold;
  const SolveResult a = solve_steady(rc->problem, with, U);
  const SolveResult b = solve_steady(rc->problem, without, V);
  ASSERT_TRUE(a.converged) << a.message;
  ASSERT_TRUE(b.converged) << b.message;
  // Both drops are measured from the second-order residual of the free stream.
  EXPECT_DOUBLE_EQ(a.initial_residual, b.initial_residual);
  EXPECT_GE(a.drop_orders, 10.0);
  EXPECT_NEAR(a.forces.cd, b.forces.cd, 1e-8 * std::abs(b.forces.cd));
  EXPECT_NEAR(a.forces.cl, b.forces.cl, 1e-8 * std::abs(b.forces.cl));
  // The first-order records first, numbered from 0, then the second order's, numbered on.
  ASSERT_GT(a.first_order_iterations, 0);
  EXPECT_EQ(b.first_order_iterations, 0);
  int first = 0;
  while (first < static_cast<int>(a.history.size()) && a.history[first].order == 1) ++first;
  EXPECT_EQ(a.history[first - 1].iteration, a.first_order_iterations);
  EXPECT_EQ(a.history[first].iteration, a.first_order_iterations);
  for (std::size_t k = first; k < a.history.size(); ++k) EXPECT_EQ(a.history[k].order, 2);
  EXPECT_EQ(a.history.back().iteration, a.iterations);
  EXPECT_GT(a.iterations, a.first_order_iterations);
  for (std::size_t k = 1; k < a.history.size(); ++k) EXPECT_GE(a.history[k].time_s, a.history[k - 1].time_s);
}

TEST(SteadySolver, TheLastIterationsAreNewtonsMethod) {
  // Once the transient is over the CFL number runs away and the residual falls by orders per
  // step: a solver that stays in pseudo-time (a capped CFL number, a lagged Jacobian) drops a
  // fixed fraction of an order per step instead.
  auto rc = ramp_case(24, 16, 1);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions so;
  so.residual_drop_orders = 11.0;
  const SolveResult r = solve_steady(rc->problem, so, U);
  ASSERT_TRUE(r.converged) << r.message;
  const auto& h = r.history;
  ASSERT_GE(h.size(), 4u);
  // The controller's CFL numbers of a capped or lagged solver stay near 10^3 (measured: 9.6e5).
  EXPECT_GE(h[h.size() - 2].cfl, 1e5);
  // The last three steps together: at least four orders.
  EXPECT_GE(std::log10(h[h.size() - 4].residual / h.back().residual), 4.0);
}

TEST(SteadySolver, AStopAtTheIterationLimitIsNotConvergence) {
  auto rc = ramp_case(24, 16, 2);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  SolverOptions so;
  so.max_iterations = 3;
  const SolveResult r = solve_steady(rc->problem, so, U);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.iterations, 3);
  // The limit came during the first-order start, and the message says so.
  EXPECT_NE(r.message.find("first-order start"), std::string::npos) << r.message;
  for (const IterationRecord& h : r.history) EXPECT_EQ(h.order, 1);
  EXPECT_NE(r.message.find("NOT converged"), std::string::npos) << r.message;
  EXPECT_EQ(first_unphysical_cell(U), kNoCell);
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

TEST(SteadySolver, BadInputIsRejected) {
  auto rc = ramp_case(8, 4, 1);
  std::vector<Conserved> U(rc->geometry.num_cells(), to_conserved(rc->problem.reference));
  U[5][0] = -1.0;
  EXPECT_THROW(solve_steady(rc->problem, SolverOptions{}, U), InputError);
  U[5][0] = 1.0;
  SolverOptions so;
  so.max_update_fraction = 0.0;
  EXPECT_THROW(solve_steady(rc->problem, so, U), InputError);
  so = SolverOptions{};
  so.krylov.method = "no_such_method";
  EXPECT_THROW(solve_steady(rc->problem, so, U), InputError);
  so = SolverOptions{};
  so.pseudo_time.cfl_initial = 0.0;
  EXPECT_THROW(solve_steady(rc->problem, so, U), InputError);
  std::vector<Conserved> short_state(3, U[0]);
  EXPECT_THROW(solve_steady(rc->problem, SolverOptions{}, short_state), InputError);
}
