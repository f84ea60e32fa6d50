// An adaptation run in process (adapt_run.hpp) on the ramp channel, kept small: DIR/report.json
// lists the cycles the loop returned with their figures, each cycle's folder is there, and the
// uniform sequence's schedule is one cycle per level without an early stop or an adjoint.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hymesh/adapt_run.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

TEST(AdaptRun, TheReportListsTheLoopsCycles) {
  const fs::path out = fs::temp_directory_path() /
                       ("hymesh_test_adapt_run_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(out);
  AdaptCaseSource source;
  source.case_path = fs::path(HYMESH_SOURCE_DIR) / "cases/ramp30";
  source.overrides = {CaseOverride::integer("adapt", "cycles", 2, "test"),
                      CaseOverride::numbers("adapt", "complexities", std::vector<double>{400.0}, "test"),
                      CaseOverride::integer("flow", "iterations", 100, "test")};
  AdaptRunOptions run;
  run.out = out;
  run.pictures = false;
  const AdaptResult result = run_adapt_case(read_adapt_case(source), run);
  ASSERT_EQ(result.cycles.size(), 2u);
  std::ifstream in(out / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  ASSERT_EQ(report["cycles"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const nlohmann::json& j = report["cycles"][k];
    EXPECT_EQ(j["cells"], result.cycles[k].cells);
    EXPECT_EQ(j["cd"].get<double>(), result.cycles[k].cd);
    EXPECT_TRUE(j.contains("cells_by_region"));
    EXPECT_TRUE(fs::exists(out / fmt::format("cycle-{}", k) / "solution.h5"));
  }
  EXPECT_TRUE(report["cycles"][1].contains("surface_spacing"));
  EXPECT_NE(result.cycles[1].cells, result.cycles[0].cells);
  fs::remove_all(out);
}

TEST(AdaptRun, UniformScheduleIsOneCyclePerLevel) {
  AdaptOptions o;
  o.goal = MetricGoal::drag;
  o.complexities = {1000, 2000};
  const AdaptOptions u = uniform_schedule(o, 4);
  EXPECT_EQ(u.max_cycles, 4);
  EXPECT_EQ(u.complexities, (std::vector<double>{1000, 2000, 2000}));
  EXPECT_EQ(u.force_tolerance, 0.0);
  EXPECT_EQ(u.goal, MetricGoal::density);
  EXPECT_EQ(uniform_schedule(o, 1).complexities.size(), 1u);
}
