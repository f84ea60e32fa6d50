// The run's records (adapt_report.hpp): a cycle's JSON carries its figures, the settings name the
// mode and its schedule, and the progress line shows the wall's split when there is one.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "hymesh/adapt_report.hpp"
#include "hymesh/adapt_resume.hpp"
#include "hymesh/error.hpp"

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

// A resumed run takes its complete cycles' records back from the report, every figure of them.
TEST(AdaptReport, CycleRecordReadsBackFromItsJson) {
  CycleRecord r;
  r.cycle = 3;
  r.cells = 98765;
  r.complexity = 8000.0;
  r.cl = 0.1 + 1e-16 * 3;  // a double that prints with 17 digits
  r.cd = 1.0 / 3.0;
  r.cm = -0.0625;
  r.iterations = 41;
  r.converged = true;
  r.residual_drop_orders = 10.25;
  r.adjoint_s = 0.5;
  r.adjoint_drop_orders = 6.5;
  r.adjoint_converged = true;
  r.adjoint_iterations = 77;
  r.mesh_s = 1.0, r.transfer_s = 2.0, r.solve_s = 3.0, r.metric_s = 4.0, r.write_s = 5.0, r.time_s = 15.5;
  r.metric_stats.complexity = 7999.5;
  r.metric_stats.clipped_min_size = 1, r.metric_stats.clipped_max_size = 2;
  r.metric_stats.clipped_aspect = 3, r.metric_stats.clipped_floor = 4;
  const nlohmann::json j = nlohmann::json::parse(cycle_json(r).dump());
  const CycleRecord b = cycle_record_from_json(j, "DIR/report.json");
  EXPECT_EQ(b.cycle, r.cycle);
  EXPECT_EQ(b.cells, r.cells);
  EXPECT_EQ(b.complexity, r.complexity);
  EXPECT_EQ(b.cl, r.cl);
  EXPECT_EQ(b.cd, r.cd);
  EXPECT_EQ(b.cm, r.cm);
  EXPECT_EQ(b.iterations, r.iterations);
  EXPECT_EQ(b.converged, r.converged);
  EXPECT_EQ(b.residual_drop_orders, r.residual_drop_orders);
  EXPECT_EQ(b.adjoint_s, r.adjoint_s);
  EXPECT_EQ(b.adjoint_drop_orders, r.adjoint_drop_orders);
  EXPECT_EQ(b.adjoint_converged, r.adjoint_converged);
  EXPECT_EQ(b.adjoint_iterations, r.adjoint_iterations);
  EXPECT_EQ(b.mesh_s + b.transfer_s + b.solve_s + b.metric_s + b.write_s, 15.0);
  EXPECT_EQ(b.time_s, r.time_s);
  EXPECT_EQ(b.metric_stats.complexity, r.metric_stats.complexity);
  EXPECT_EQ(b.metric_stats.clipped_min_size + b.metric_stats.clipped_max_size + b.metric_stats.clipped_aspect +
                b.metric_stats.clipped_floor, 10);
  nlohmann::json broken = j;
  broken.erase("cd");
  try {
    cycle_record_from_json(broken, "DIR/report.json");
    FAIL() << "a record without cd";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("DIR/report.json: not a cycle's record"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cd"), std::string::npos) << e.what();
  }
}

// The settings a resumed run must share: any but the thread count and the files' paths.
TEST(AdaptReport, ResumeNeedsTheSameSettings) {
  const nlohmann::json saved = {{"threads", 2}, {"case", "a/case.toml"}, {"complexities", {300.0, 600.0}},
                                {"inputs", {{"case_file_digest", "0123"}, {"overrides", {"--cycles = 4"}}}}};
  nlohmann::json now = saved;
  now["threads"] = 1;
  now["case"] = "b/case.toml";
  EXPECT_NO_THROW(check_same_settings(saved, now, "DIR/report.json"));
  const auto message = [&](const nlohmann::json& other) {
    try {
      check_same_settings(saved, other, "DIR/report.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  now["complexities"][1] = 700.0;
  EXPECT_EQ(message(now), "DIR/report.json: cannot resume: the run's setting /complexities/1 was 600.0, it is "
                          "now 700.0 (resume with the case, flow file and options the run was started with)");
  now = saved;
  now["inputs"]["case_file_digest"] = "4567";
  EXPECT_NE(message(now).find("/inputs/case_file_digest was \"0123\", it is now \"4567\""), std::string::npos)
      << message(now);
  now = saved;
  now["inputs"].erase("overrides");
  EXPECT_NE(message(now).find("/inputs/overrides/0 was \"--cycles = 4\", it is now absent"), std::string::npos)
      << message(now);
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
