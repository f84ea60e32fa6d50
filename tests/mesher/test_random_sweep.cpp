// The first 20 seeds of the robustness sweep (scripts/random_sweep runs 500 through the program),
// in one process: each seed's random case is written and read back exactly as
// `hymesh random-geometry --seed N` and `hymesh mesh` do, meshed by the full pipeline, and held to
// the acceptance criteria of scripts/check_mesh_report.py. One ctest entry per seed, so the
// seeds run in parallel under ctest -j and a failure names its seed. No pictures or mesh files
// are written: that path is covered by tests/cli/mesh_cases.sh and tests/cli/random_seeds.sh.
// Every stitch triangle below 20 degrees must be one the fronts force (stitch.hpp): before the
// stitch's repair, smoothing and fan rollback, 9 of these 20 seeds had unforced ones (seed 11:
// 11, down to 8.6 degrees), as had seeds 28 and 30 of the known bad seeds below.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "hymesh/case_file.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/quality.hpp"
#include "hymesh/random_geometry.hpp"
#include "hymesh/validity.hpp"

using namespace hymesh;

namespace {

PipelineResult mesh_seed(int seed) {
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) / ("hymesh_random_sweep_" + std::to_string(seed));
  std::filesystem::remove_all(dir);
  write_random_case(random_geometry(static_cast<std::uint64_t>(seed)), dir);
  const Case c = read_case(dir);
  PipelineResult r = run_pipeline(c, Stage::full);
  std::filesystem::remove_all(dir);
  return r;
}

class RandomSweepSeed : public testing::TestWithParam<int> {};

TEST_P(RandomSweepSeed, MeshIsValid) {
  const PipelineResult r = mesh_seed(GetParam());

  ASSERT_TRUE(r.validity.has_value());
  const ValidityReport& v = *r.validity;
  EXPECT_EQ(v.negative_cells, 0);
  EXPECT_TRUE(v.watertight) << v.summary();
  EXPECT_TRUE(v.ok(1e-10)) << v.summary();
  EXPECT_LT(v.area_relative_error, 1e-10);
  EXPECT_EQ(r.crossing_edges, 0);
  const QualitySummary q = summarize_quality(r.mesh);
  constexpr int kMinAngle = 1;  // quality_metric_names(): "area", "min_angle", ...
  ASSERT_STREQ(quality_metric_names()[kMinAngle], "min_angle");
  EXPECT_GE(q.all[kMinAngle].min, 1.0);
  // Every region is there: layers on every body, voxels, and the stitch between them.
  for (Region g : {Region::viscous, Region::background, Region::stitch})
    EXPECT_GT(q.region[static_cast<int>(g)].cells, 100) << "region " << static_cast<int>(g);
  EXPECT_GT(r.carved.stitch.num_steiner, 0);
  const StitchResult& st = r.carved.stitch;
  EXPECT_EQ(st.unforced, 0) << "stitch min angle " << st.min_angle_deg;
  EXPECT_EQ(st.below_target, st.front_angle_limited + st.encroach_limited + st.unforced);
}

INSTANTIATE_TEST_SUITE_P(FirstTwenty, RandomSweepSeed, testing::Range(1, 21));

// Seeds whose narrow passages between viscous fronts (steps of the fronts where the layer count
// changes, short front edges between long ones) left unforced triangles below 20 degrees.
class KnownBadSeed : public testing::TestWithParam<int> {};

TEST_P(KnownBadSeed, NoUnforcedStitchTriangle) {
  const PipelineResult r = mesh_seed(GetParam());
  ASSERT_TRUE(r.validity.has_value());
  EXPECT_TRUE(r.validity->ok(1e-10)) << r.validity->summary();
  EXPECT_EQ(r.carved.stitch.unforced, 0) << "stitch min angle " << r.carved.stitch.min_angle_deg;
  EXPECT_FALSE(r.carved.stitch.hit_cap);
}

INSTANTIATE_TEST_SUITE_P(Passages, KnownBadSeed, testing::Values(28, 30));

}  // namespace
