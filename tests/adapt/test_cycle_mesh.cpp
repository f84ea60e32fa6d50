// The mesh stage of a cycle (cycle_mesh.hpp) on the ramp channel: cycle 0 is the case's own mesh,
// a uniform level and the metric's wall splitting hold their refined loops in memory (nothing is
// written next to the case), and plans the split-tree cannot make are refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hymesh/cycle_mesh.hpp"
#include "hymesh/error.hpp"
#include "hymesh/pipeline.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

namespace {
const fs::path kRamp = fs::path(HYMESH_SOURCE_DIR) / "cases/ramp30/case.toml";

AdaptCase ramp() {
  std::ifstream in(kRamp);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_adapt_case(ss.str(), kRamp, ss.str(), kRamp, {});
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}
}  // namespace

TEST(CycleMesh, UniformLevelsHoldTheirLoopsInMemory) {
  const AdaptCase c = ramp();
  const std::size_t files = files_in(kRamp.parent_path());
  const CycleMesher mesher(c, CyclePlan{{1, 2}, 1});
  const CycleMesh base = mesher.make(0, {});
  const CycleMesh fine = mesher.make(1, {});
  ASSERT_TRUE(fine.geometry.outer.loop.has_value());
  EXPECT_EQ(fine.geometry.outer.loop->points.size(), 2 * outer_loops(c.geometry.outer).loops.at(0).points.size());
  EXPECT_FALSE(base.geometry.outer.loop.has_value());  // level 1 is the case as it is
  EXPECT_GT(fine.mesh.num_cells(), 3 * base.mesh.num_cells());  // spacing halved: about 4x
  EXPECT_EQ(files_in(kRamp.parent_path()), files);
}

TEST(CycleMesh, AdaptedCyclesSplitTheWallsWhereTheMetricAsks) {
  const AdaptCase c = ramp();
  const CycleMesher mesher(c, CyclePlan{});
  const CycleMesh first = mesher.make(0, {});
  EXPECT_EQ(first.mesh.num_cells(), run_pipeline(c.geometry, Stage::full).mesh.num_cells());
  EXPECT_FALSE(first.surface.has_value());
  // A metric of spacing 0.01 everywhere: the outer loop's long segments split.
  const std::vector<Metric> metric(first.mesh.num_cells(), isotropic_metric(0.01));
  MeshRequest request;
  request.previous_mesh = &first.mesh;
  request.metric = metric;
  request.complexity = 2000.0;
  const CycleMesh next = mesher.make(1, request);
  ASSERT_TRUE(next.surface.has_value());
  EXPECT_GT(next.surface->outer_pieces, next.surface->outer_segments);
  ASSERT_TRUE(next.geometry.outer.loop.has_value());
  EXPECT_EQ(static_cast<Index>(next.geometry.outer.loop->points.size()), next.surface->outer_pieces);
}

TEST(CycleMesh, PlansTheTreeCannotMakeAreRefused) {
  EXPECT_THROW(check_cycle_plan(CyclePlan{{1, 3}, 1}), InputError);
  EXPECT_THROW(check_cycle_plan(CyclePlan{{}, 3}), InputError);
  EXPECT_THROW(check_cycle_plan(CyclePlan{{1, 2}, 2}), InputError);
  EXPECT_NO_THROW(check_cycle_plan(CyclePlan{{1, 2, 4}, 1}));
  EXPECT_NO_THROW(check_cycle_plan(CyclePlan{{}, 4}));
}
