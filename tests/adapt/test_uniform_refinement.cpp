// Uniform refinement of a case (the reference sequence of the drag study): every spacing of the
// case divided by the level, the geometry polygon kept, the base mesh's spacing as sources.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/geometry_io.hpp"
#include "hymesh/loop_curve.hpp"
#include "hymesh/mesh_families.hpp"
#include "hymesh/uniform_refinement.hpp"

namespace fs = std::filesystem;
using namespace hymesh;

TEST(UniformRefinement, SplitSegmentsKeepThePolygon) {
  const std::vector<Vec2> square{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  const auto split = split_loop_segments(square, 4);
  ASSERT_EQ(split.size(), 16u);
  for (std::size_t i = 0; i < square.size(); ++i) {
    EXPECT_EQ(split[4 * i].x, square[i].x);
    EXPECT_EQ(split[4 * i].y, square[i].y);
    const Vec2 a = square[i], b = square[(i + 1) % square.size()];
    for (int k = 1; k < 4; ++k) {
      const Vec2 p = split[4 * i + k];
      EXPECT_LT(distance_to_segment(p, a, b), 1e-15);
      // Equal pieces: the k-th point is k/4 of the way.
      const Vec2 d = p - a;
      EXPECT_NEAR(std::sqrt(dot(d, d)), 0.25 * k * std::sqrt(dot(b - a, b - a)), 1e-14);
    }
  }
  EXPECT_EQ(split_loop_segments(square, 1).size(), 4u);
}

TEST(UniformRefinement, RefinedCaseDividesEverySpacing) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012");
  const Case c = uniformly_refined_case(base, 4);
  ASSERT_EQ(c.bodies.size(), base.bodies.size());
  EXPECT_DOUBLE_EQ(c.bodies[0].first_height, base.bodies[0].first_height / 4);
  EXPECT_DOUBLE_EQ(c.bodies[0].growth, base.bodies[0].growth / 4);
  EXPECT_EQ(c.outer.segments, 4 * (base.outer.segments > 0 ? base.outer.segments : 128));
  EXPECT_DOUBLE_EQ(c.mesh.tree.min_spacing, base.mesh.tree.min_spacing / 4);
  EXPECT_EQ(c.viscous.max_layers, 4 * base.viscous.max_layers);
  // The written body file reads back as the same polygon with four times the points.
  const LoopFile original = body_loops(base.bodies[0]);
  const LoopFile split = body_loops(c.bodies[0]);
  ASSERT_EQ(split.loops.size(), 1u);
  ASSERT_EQ(split.loops[0].points.size(), 4 * original.loops[0].points.size());
  for (std::size_t i = 0; i < original.loops[0].points.size(); ++i) {
    EXPECT_EQ(split.loops[0].points[4 * i].x, original.loops[0].points[i].x);
    EXPECT_EQ(split.loops[0].points[4 * i].y, original.loops[0].points[i].y);
  }
  EXPECT_EQ(base.bodies[0].file.parent_path(), base.dir);  // the base case is untouched
}

// The ramp's outer loop is a file with boundary names: every split point lies on a segment of
// the same name.
TEST(UniformRefinement, OuterLoopFileKeepsItsBoundaryNames) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/ramp30");
  const Case c = uniformly_refined_case(base, 2);
  const RawLoop a = outer_loops(base.outer).loops.at(0);
  const RawLoop b = outer_loops(c.outer).loops.at(0);
  ASSERT_EQ(b.points.size(), 2 * a.points.size());
  auto name_of = [](const RawLoop& l, std::size_t i) {
    // A point without a name continues the previous segment's (geometry_io.hpp).
    for (std::size_t k = i + 1; k-- > 0;)
      if (!l.segment_names[k].empty()) return l.segment_names[k];
    return std::string();
  };
  for (std::size_t i = 0; i < b.points.size(); ++i) EXPECT_EQ(name_of(b, i), name_of(a, i / 2)) << i;
}

TEST(UniformRefinement, RefusesLevelsTheTreeCannotMake) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012");
  EXPECT_THROW(uniformly_refined_case(base, 3), InputError);
  EXPECT_THROW(uniformly_refined_case(base, 0), InputError);
  Case with_mesh = base;
  with_mesh.spacing_meshes.push_back({});
  EXPECT_THROW(uniformly_refined_case(with_mesh, 2), InputError);
}

// The sources are the implied metrics with every spacing times the factor: on a uniform quad
// grid of spacing h, halving gives isotropic sources of spacing h / 2; viscous cells give none.
TEST(UniformRefinement, ScaledSourcesHalveTheImpliedSpacing) {
  FamilyOptions fo;
  fo.base = 8;
  Mesh m = family_mesh(MeshFamily::quads, 0, fo);
  const Index n = m.num_cells();
  m.cell_region.assign(static_cast<std::size_t>(n), Region::background);
  m.cell_region[0] = Region::viscous;
  const auto sources = scaled_mesh_sources(m, 0.5);
  ASSERT_EQ(static_cast<Index>(sources.size()), n - 1);
  const double h = 1.0 / 8.0;
  for (const MetricSource& s : sources) {
    EXPECT_NEAR(x_spacing(s.m), 0.5 * h, 1e-12);
    EXPECT_NEAR(y_spacing(s.m), 0.5 * h, 1e-12);
    EXPECT_NEAR(s.m.b, 0.0, 1e-9 * s.m.a);
    // Inside the cell's box, so that it does not refine the cells beyond the cell's edges.
    EXPECT_LT(s.extent.width(), h);
    EXPECT_GT(s.extent.width(), 0.999 * h);
  }
  EXPECT_THROW(scaled_mesh_sources(m, 0.0), InputError);
}

TEST(UniformRefinement, CurveSplitConvergesToTheAirfoil) {
  // Level 2 of the sharp NACA 0012 (the TMR formula sampled at 257 points) with the new points on
  // the loop's curve: the originals kept, the trailing edge still a corner, and the new points on
  // the airfoil ~100x closer than the polygon's midpoints (measured 3.7e-6 against 4.5e-4).
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012_sharp");
  const Case c = uniformly_refined_case(base, 2, 30.0);
  const RawLoop original = body_loops(base.bodies[0]).loops.at(0);
  const RawLoop split = body_loops(c.bodies[0]).loops.at(0);
  ASSERT_EQ(split.points.size(), 2 * original.points.size());
  const auto thickness = [](double x) {
    return 0.594689181 * (0.298222773 * std::sqrt(x) - 0.127125232 * x - 0.357907906 * x * x +
                          0.291984971 * x * x * x - 0.105174606 * x * x * x * x);
  };
  const std::size_t n = original.points.size();
  double curve_error = 0.0, polygon_error = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(split.points[2 * i], original.points[i]);
    const Vec2 q = split.points[2 * i + 1];
    const Vec2 mid = 0.5 * (original.points[i] + original.points[(i + 1) % n]);
    curve_error = std::max(curve_error, std::abs(std::abs(q.y) - thickness(std::clamp(q.x, 0.0, 1.0))));
    polygon_error = std::max(polygon_error, std::abs(std::abs(mid.y) - thickness(std::clamp(mid.x, 0.0, 1.0))));
  }
  EXPECT_LT(curve_error, 0.02 * polygon_error) << curve_error << " " << polygon_error;
  EXPECT_EQ(loop_corners(split.points, 30.0)[0], 1);  // the trailing-edge point (1, 0)
}
