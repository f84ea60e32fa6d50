// The solve stage of a cycle (cycle_solve.hpp) on a coarse structured ramp: a cold start counts
// no transfer; a start from a converged state counts the orders it begins below the free stream
// and still ends converged to the cold start's absolute level; the drag goal returns its adjoint.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "hymesh/cycle_solve.hpp"
#include "hymesh/flow_config.hpp"

using namespace hymesh;

namespace {
FlowConfig coarse_ramp() {
  const std::filesystem::path file = std::filesystem::path(HYMESH_SOURCE_DIR) / "cases/ramp30/case.toml";
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_flow_config(ss.str(), file,
                           std::vector<CaseOverride>{CaseOverride::integer("flow.mesh", "nx", 24, "test"),
                                                     CaseOverride::integer("flow.mesh", "ny", 20, "test")});
}
}  // namespace

TEST(CycleSolve, TransferredStartsConvergeToTheColdStartsLevel) {
  const FlowConfig flow = coarse_ramp();
  const Mesh mesh = generate_flow_mesh(*flow.mesh);
  std::vector<Conserved> state;
  const CycleSolution cold = solve_cycle(flow, mesh, state, MetricGoal::density, 0);
  ASSERT_TRUE(cold.solve.converged) << cold.solve.message;
  EXPECT_EQ(cold.transfer_orders, 0.0);
  EXPECT_EQ(static_cast<Index>(state.size()), mesh.num_cells());
  EXPECT_EQ(cold.outcome.cd, cold.solve.forces.cd);
  EXPECT_TRUE(cold.outcome.adjoint.empty());

  // The converged state, disturbed a little: it starts orders below the free stream.
  for (Conserved& u : state) u[0] *= 1.0 + 1e-6;
  const CycleSolution warm = solve_cycle(flow, mesh, state, MetricGoal::density, 1);
  ASSERT_TRUE(warm.solve.converged) << warm.solve.message;
  EXPECT_GT(warm.transfer_orders, 2.0);
  EXPECT_NEAR(warm.outcome.residual_drop_orders, warm.solve.drop_orders + warm.transfer_orders, 1e-12);
  // Converged to the same absolute residual as the cold start: the total drop reaches its tolerance.
  EXPECT_GE(warm.outcome.residual_drop_orders, flow.solver.residual_drop_orders - 1e-9);
  EXPECT_LT(warm.solve.iterations, cold.solve.iterations);
  EXPECT_NEAR(warm.outcome.cd, cold.outcome.cd, 1e-6);
}

TEST(CycleSolve, DragGoalReturnsTheAdjoint) {
  const FlowConfig flow = coarse_ramp();
  const Mesh mesh = generate_flow_mesh(*flow.mesh);
  std::vector<Conserved> state;
  const CycleSolution s = solve_cycle(flow, mesh, state, MetricGoal::drag, 0);
  ASSERT_EQ(static_cast<Index>(s.outcome.adjoint.size()), mesh.num_cells());
  EXPECT_GT(s.outcome.adjoint_iterations, 0);
  for (const Conserved& psi : s.outcome.adjoint)
    for (double v : psi) ASSERT_TRUE(std::isfinite(v));
}
