#include <gtest/gtest.h>

#include <string>

#include "hymesh/error.hpp"
#include "hymesh/flow_config.hpp"

using namespace hymesh;

namespace {
FlowConfig parse(const std::string& flow) { return parse_flow_config("[flow]\n" + flow, "case.toml"); }

// The message of the InputError that parsing throws ("" when it does not).
std::string error_of(const std::string& flow) {
  try {
    parse(flow);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(FlowConfig, SolverKeysReachTheSolverOptions) {
  const FlowConfig c = parse(
      "mach = 0.7\nalpha_deg = 1.5\ncfl = 20.0\niterations = 77\ntolerance = 9.0\nlinear_tolerance = 0.05\n"
      "linear_iterations = 40\npreconditioner = \"asm\"\nilu_levels = 2\nlimiter_threshold = 0.2\n");
  EXPECT_DOUBLE_EQ(c.mach, 0.7);
  EXPECT_EQ(c.solver.scheme, TimeScheme::newton_krylov);
  EXPECT_DOUBLE_EQ(c.solver.pseudo_time.cfl_initial, 20.0);
  EXPECT_EQ(c.solver.max_iterations, 77);
  EXPECT_DOUBLE_EQ(c.solver.residual_drop_orders, 9.0);
  EXPECT_DOUBLE_EQ(c.solver.krylov.relative_tolerance, 0.05);
  EXPECT_EQ(c.solver.krylov.max_iterations, 40);
  EXPECT_EQ(c.solver.krylov.preconditioner, "asm");
  EXPECT_EQ(c.solver.krylov.ilu_levels, 2);
  EXPECT_DOUBLE_EQ(c.disc.limiter_threshold, 0.2);
  const FlowConfig mg = parse("preconditioner = \"mg\"\n");
  EXPECT_EQ(mg.solver.krylov.preconditioner, "mg");
  EXPECT_EQ(mg.solver.krylov.method, "fgmres");  // its Krylov smoothers need a flexible method
  EXPECT_EQ(c.solver.krylov.method, "gmres");
  const FlowConfig d = parse("mach = 0.5\n");
  EXPECT_EQ(d.solver.krylov.preconditioner, "auto");  // mg on one process, ilu on ranks
  const FlowConfig e = parse("scheme = \"explicit\"\ncfl = 0.5\n");
  EXPECT_EQ(e.solver.scheme, TimeScheme::explicit_rk);
  EXPECT_DOUBLE_EQ(e.solver.cfl, 0.5);
}

TEST(FlowConfig, RetiredAndBadKeysAreErrorsNamingTheLine) {
  // Keys of a frozen-limiter solver, which this one does not have: an old case file is told so.
  for (const char* key : {"cfl_max = 300.0", "limiter_refreshes = 8", "jacobian_reuse = 10", "venkat_k = 5.0",
                          "freeze_limiter_orders = 4.0", "cfl_max_end_game = 3000.0"}) {
    const std::string msg = error_of(std::string("mach = 0.8\n") + key + "\n");
    EXPECT_NE(msg.find("case.toml:3"), std::string::npos) << key << ": " << msg;
  }
  EXPECT_NE(error_of("scheme = \"implicit\"\n").find("newton_krylov"), std::string::npos);
  EXPECT_NE(error_of("preconditioner = \"magic\"\n").find("case.toml:2"), std::string::npos);
  EXPECT_NE(error_of("ilu_levels = 11\n"), "");
  EXPECT_NE(error_of("limiter_threshold = -1.0\n"), "");
}
