// The adaptation run's one reader (adapt_case.hpp): the case's three tables from one text with
// the command line's overrides, the markers and the metric's anisotropy cap derived from them,
// and the checks between keys naming the key's place (file:line or the option).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hymesh/adapt_case.hpp"
#include "hymesh/error.hpp"

using namespace hymesh;

namespace {
const std::filesystem::path kRamp = std::filesystem::path(HYMESH_SOURCE_DIR) / "cases/ramp30/case.toml";

std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

AdaptCase ramp(const std::vector<CaseOverride>& o, bool uniform = false) {
  const std::string t = text_of(kRamp);
  return parse_adapt_case(t, kRamp, t, kRamp, o, uniform);
}

std::string error_of(const std::vector<CaseOverride>& o, bool uniform = false) {
  try {
    ramp(o, uniform);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(AdaptCase, ReadsTheTablesWithTheirOverrides) {
  const AdaptCase c = ramp({CaseOverride::integer("adapt", "cycles", 2, "--cycles"),
                            CaseOverride::integer("flow", "iterations", 7, "--iterations"),
                            CaseOverride::string("mesh", "output", "mixed", "--output-form")});
  EXPECT_EQ(c.options.max_cycles, 2);
  EXPECT_EQ(c.flow.solver.max_iterations, 7);
  EXPECT_EQ(c.geometry.mesh.output, OutputForm::mixed);
  EXPECT_EQ(c.options.complexities, (std::vector<double>{2000, 4000, 8000, 16000}));  // the file's
  EXPECT_EQ(c.options.farfield_markers, std::vector<std::string>{"top"});
  EXPECT_EQ(c.options.wall_markers, std::vector<std::string>{"wall"});
  // The tree's limit of 4 caps the metric's 50; the layers keep the table's.
  EXPECT_EQ(c.asked_max_aspect, 50.0);
  EXPECT_EQ(c.options.metric.max_aspect, 4.0);
  EXPECT_EQ(c.options.metric.max_aspect_unadapted, 50.0);
  const AdaptCase wide = ramp({CaseOverride::number("mesh", "aspect_ratio_limit", 16.0, "--x")});
  EXPECT_EQ(wide.options.metric.max_aspect, 16.0);
}

TEST(AdaptCase, OverridesAreCheckedAsTheirKeys) {
  std::string e = error_of({CaseOverride::string("adapt", "goal", "lift", "--goal")});
  EXPECT_EQ(e.rfind("--goal: ", 0), 0u) << e;
  e = error_of({CaseOverride::integer("adapt", "cycles", 0, "--cycles")});
  EXPECT_EQ(e.rfind("--cycles: ", 0), 0u) << e;
  e = error_of({CaseOverride::integer("flow", "iterations", -1, "--iterations")});
  EXPECT_EQ(e.rfind("--iterations: ", 0), 0u) << e;
  e = error_of({CaseOverride::number("adapt", "wall_turn_deg", 2.0, "--wall-turn-deg")});
  EXPECT_EQ(e.rfind("--wall-turn-deg: ", 0), 0u) << e;  // the ramp's wall is a polygon
}

// first_height = "metric" and farfield_merge act where adapted cycles rebuild the wall from the
// metric: with the geometry's wall they are errors, except for the uniform sequence.
TEST(AdaptCase, WallSettingsNeedTheMetricSurface) {
  const CaseOverride geometry = CaseOverride::string("adapt", "surface_spacing", "geometry", "--surface-spacing");
  const CaseOverride merge = CaseOverride::boolean("adapt", "farfield_merge", true, "--farfield-merge");
  const CaseOverride height = CaseOverride::string("adapt", "first_height", "metric", "--first-height");
  std::string e = error_of({geometry, merge});
  EXPECT_EQ(e.rfind("--farfield-merge: ", 0), 0u) << e;
  e = error_of({geometry, height});
  EXPECT_EQ(e.rfind("--first-height: ", 0), 0u) << e;
  EXPECT_EQ(error_of({geometry, merge, height}, true), "");
  EXPECT_TRUE(ramp({merge, height}).options.farfield_merge);
}

TEST(AdaptCase, DragGoalNeedsASlipWall) {
  const std::string t = text_of(kRamp);
  std::string no_wall = t;
  no_wall.replace(no_wall.find("type = \"slip_wall\""), 18, "type = \"farfield\"");
  const std::vector<CaseOverride> drag{CaseOverride::string("adapt", "goal", "drag", "--goal")};
  EXPECT_THROW(parse_adapt_case(t, kRamp, no_wall, "flow.toml", drag), InputError);
  EXPECT_EQ(parse_adapt_case(t, kRamp, t, kRamp, drag).options.goal, MetricGoal::drag);
}
