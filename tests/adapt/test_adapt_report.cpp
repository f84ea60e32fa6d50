// The run's records (adapt_report.hpp): a cycle's JSON carries its figures, the settings name the
// mode and its schedule, and the progress line shows the wall's split when there is one.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "hymesh/adapt_report.hpp"

using namespace hymesh;

TEST(AdaptReport, CycleJsonCarriesTheRecord) {
  CycleRecord r;
  r.cycle = 2;
  r.cells = 1234;
  r.cl = 0.25;
  r.cd = 0.0125;
  r.iterations = 17;
  r.converged = true;
  r.mesh_s = 1.5;
  r.metric_stats.clipped_aspect = 9;
  const nlohmann::json j = cycle_json(r);
  EXPECT_EQ(j["cycle"], 2);
  EXPECT_EQ(j["cells"], 1234);
  EXPECT_EQ(j["cl"].get<double>(), 0.25);
  EXPECT_EQ(j["cd"].get<double>(), 0.0125);
  EXPECT_EQ(j["iterations"], 17);
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["stage_time_s"]["mesh"].get<double>(), 1.5);
  EXPECT_EQ(j["next_metric"]["clipped_aspect"], 9);
}

TEST(AdaptReport, SettingsNameTheModeAndSchedule) {
  const std::filesystem::path file = std::filesystem::path(HYMESH_SOURCE_DIR) / "cases/ramp30/case.toml";
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const AdaptCase c = parse_adapt_case(ss.str(), file, ss.str(), file, {});
  const nlohmann::json adapt = run_settings_json(c, CyclePlan{});
  EXPECT_EQ(adapt["mode"], "adapt");
  EXPECT_EQ(adapt["complexities"].size(), 4u);
  EXPECT_EQ(adapt["metric_max_aspect"].get<double>(), 4.0);
  EXPECT_EQ(adapt["metric_max_aspect_asked"].get<double>(), 50.0);
  const nlohmann::json uniform = run_settings_json(c, CyclePlan{{1, 2}, 1});
  EXPECT_EQ(uniform["mode"], "uniform");
  EXPECT_EQ(uniform["surface_spacing"], "geometry");
  EXPECT_EQ(uniform["uniform_levels"], nlohmann::json({1, 2}));
  EXPECT_FALSE(uniform.contains("complexities"));
}

TEST(AdaptReport, ProgressLineShowsTheWallsSplit) {
  CycleRecord r;
  r.cycle = 1;
  r.cells = 500;
  SurfaceSpacingStats st;
  st.segments = 10;
  st.pieces = 25;
  st.outer_segments = 4;
  st.outer_pieces = 8;
  const nlohmann::json s = surface_json(st, 0.0, 1.5);
  EXPECT_EQ(s["pieces"], 25);
  const std::string line = progress_line(r, &s, 2.5, MetricGoal::drag);
  EXPECT_NE(line.find("cycle 1: 500 cells (wall 25 segments from 10, outer 8 from 4)"), std::string::npos) << line;
  EXPECT_NE(line.find("2.5 from the transfer"), std::string::npos) << line;
  EXPECT_NE(line.find("adjoint"), std::string::npos) << line;
  EXPECT_EQ(progress_line(r, nullptr, 0.0, MetricGoal::density).find("wall"), std::string::npos);
}
