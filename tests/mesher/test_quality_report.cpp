// The quality report (quality_report.cpp): the JSON object and the text table built from the
// quality summary and the validity check.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hymesh/quality_report.hpp"
#include "io_test_support.hpp"

using namespace hymesh;

namespace {

// A JSON number equal to `v`, or null where v is not finite.
void expect_number(const nlohmann::json& j, double v, const std::string& what) {
  if (std::isfinite(v)) {
    ASSERT_TRUE(j.is_number()) << what;
    EXPECT_DOUBLE_EQ(j.get<double>(), v) << what;
  } else {
    EXPECT_TRUE(j.is_null()) << what;
  }
}

// Every value of a REGION object against the summary it came from.
void expect_region(const nlohmann::json& j, const RegionQuality& rq, const std::string& where) {
  EXPECT_EQ(j["cells"], rq.cells) << where;
  EXPECT_EQ(j["points"], rq.points) << where;
  EXPECT_EQ(j["triangles"], rq.triangles) << where;
  EXPECT_EQ(j["quads"], rq.quads) << where;
  EXPECT_EQ(j["polygons"], rq.polygons) << where;
  EXPECT_EQ(j["negative_cells"], rq.negative_cells) << where;
  const auto& names = quality_metric_names();
  ASSERT_EQ(j["metrics"].size(), names.size()) << where;
  for (int k = 0; k < kNumQualityMetrics; ++k) {
    const std::string name(names[static_cast<std::size_t>(k)]);
    const nlohmann::json& m = j["metrics"][name];
    EXPECT_EQ(m["count"], rq[k].count) << where << " " << name;
    expect_number(m["min"], rq[k].min, where + " " + name + " min");
    expect_number(m["mean"], rq[k].mean, where + " " + name + " mean");
    expect_number(m["max"], rq[k].max, where + " " + name + " max");
  }
  // The named shortcuts are the same numbers as the metric table.
  expect_number(j["min_angle_deg"], rq[1].min, where + " min_angle_deg");
  expect_number(j["max_angle_deg"], rq[2].max, where + " max_angle_deg");
  expect_number(j["max_skew"], rq[4].max, where + " max_skew");
  expect_number(j["min_scaled_jacobian"], rq[6].min, where + " min_scaled_jacobian");
}

}  // namespace

// The JSON holds the summary's numbers region by region (only regions with cells), the counts
// by node count and by marker (markers without edges too), and the validity report.
TEST(QualityReport, JsonHoldsTheSummaryAndTheValidity) {
  const Mesh m = test::mixed_mesh().mesh;
  const QualitySummary s = summarize_quality(m);
  const ValidityReport v = check_mesh(m);
  const nlohmann::json j = quality_json(m);
  EXPECT_EQ(j, quality_json(m, s, v));
  EXPECT_EQ(j["points"], m.num_points());
  EXPECT_EQ(j["cells"]["total"], 9);
  EXPECT_EQ(j["cells"]["triangle"], 5);
  EXPECT_EQ(j["cells"]["quad"], 3);
  EXPECT_EQ(j["cells"]["polygon"], 1);
  EXPECT_EQ(j["markers"]["wall"], 3);
  EXPECT_EQ(j["markers"]["farfield"], 3);
  EXPECT_EQ(j["markers"]["symmetry"], 0);
  ASSERT_EQ(j["regions"].size(), 3u);
  for (int r = 0; r < kNumRegions; ++r) {
    const std::string name(region_name(static_cast<Region>(r)));
    expect_region(j["regions"][name], s.region[static_cast<std::size_t>(r)], name);
  }
  expect_region(j["all"], s.all, "all");
  EXPECT_EQ(j["valid"]["ok"], v.ok());
  EXPECT_EQ(j["valid"]["watertight"], v.watertight);
  EXPECT_EQ(j["valid"]["problems_total"], v.problems_total);
  expect_number(j["valid"]["cell_area"], v.cell_area, "cell_area");
  expect_number(j["valid"]["boundary_area"], v.boundary_area, "boundary_area");
}

// A region without cells is left out; a broken mesh says so in `valid`, with its problems.
TEST(QualityReport, EmptyRegionsAreLeftOutAndDefectsListed) {
  Mesh m = test::mixed_mesh().mesh;
  for (Region& r : m.cell_region) r = Region::background;
  m.boundary.pop_back();  // an open boundary
  const nlohmann::json j = quality_json(m);
  EXPECT_EQ(j["regions"].size(), 1u);
  EXPECT_TRUE(j["regions"].contains("background"));
  EXPECT_EQ(j["valid"]["ok"], false);
  EXPECT_GT(j["valid"]["open_boundary_edges"].get<int>(), 0);
  EXPECT_FALSE(j["valid"]["problems"].empty());
}

// The table: the counts line, the boundary edges by marker, one block per region with cells
// (metrics undefined for its cells marked so), all cells, and the validity line.
TEST(QualityReport, TableHasABlockPerRegionAndTheValidity) {
  const Mesh m = test::mixed_mesh().mesh;
  const std::string t = quality_table(m);
  EXPECT_EQ(t, quality_table(m, summarize_quality(m), check_mesh(m)));
  EXPECT_EQ(t.rfind("13 points, 9 cells (5 triangles, 3 quads, 1 polygons)\n", 0), 0u) << t;
  EXPECT_NE(t.find("10 boundary edges: wall 3, outflow 2, farfield 3, inflow 2, symmetry 0\n"), std::string::npos) << t;
  const std::size_t viscous = t.find("region viscous: 2 cells"), stitch = t.find("region stitch: 5 cells"),
                    background = t.find("region background: 2 cells"), all = t.find("all cells: 9 cells"),
                    valid = t.find("validity: valid");
  ASSERT_NE(background, std::string::npos) << t;
  ASSERT_NE(viscous, std::string::npos) << t;
  ASSERT_NE(stitch, std::string::npos) << t;
  ASSERT_NE(all, std::string::npos) << t;
  ASSERT_NE(valid, std::string::npos) << t;
  EXPECT_LT(background, viscous);
  EXPECT_LT(viscous, stitch);
  EXPECT_LT(stitch, all);
  EXPECT_LT(all, valid);
  // Skew is not defined on the stitch triangles.
  const std::string stitch_block = t.substr(stitch, all - stitch);
  EXPECT_NE(stitch_block.find("skew"), std::string::npos);
  EXPECT_NE(stitch_block.find("(not defined for these cells)"), std::string::npos);
}
