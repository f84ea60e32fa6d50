// Metric-driven surface spacing: segments measured in the metric along the wall, split into whole
// pieces, graded along the loop, the original polygon kept, and the hybrid mesh of the refined
// case valid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <numbers>
#include <string>

#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/geometry_io.hpp"
#include "hymesh/loop_curve.hpp"
#include "hymesh/mesh_families.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/surface_spacing.hpp"
#include "hymesh/uniform_refinement.hpp"
#include "hymesh/validity.hpp"

namespace fs = std::filesystem;
using namespace hymesh;

namespace {

// The gradation property segment_pieces promises (surface_spacing.hpp) for every pair of
// neighbours of the closed loop.
void expect_graded(std::span<const Vec2> loop, std::span<const Index> pieces, double beta) {
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i)
    for (const std::size_t j : {(i + n - 1) % n, (i + 1) % n}) {
      const double li = norm(loop[(i + 1) % n] - loop[i]), lj = norm(loop[(j + 1) % n] - loop[j]);
      const double hi = li / pieces[i], hj = lj / pieces[j];
      const double r = std::max(beta, lj / li);
      const double whole = pieces[i] >= 2 ? pieces[i] / (pieces[i] - 1.0) : 1.0;
      EXPECT_LE(hj, r * hi * whole * (1.0 + 1e-9)) << "segments " << i << ", " << j;
    }
}

}  // namespace

// On the unit square's quad grid the wall is the square: a metric asking for half the side along
// x splits the bottom and top in two and leaves the sides (spacing 1 along y) whole.
TEST(SurfaceSpacing, HalfSpacingAlongASegmentSplitsItInTwo) {
  FamilyOptions fo;
  fo.base = 8;
  const Mesh m = family_mesh(MeshFamily::quads, 0, fo);
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};

  const std::vector<Metric> iso(m.num_cells(), isotropic_metric(0.5));
  const SegmentMetric a = measure_segments(m, iso, square);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(a.metric_length[i], 2.0, 1e-12);
    EXPECT_NEAR(a.normal_spacing[i], 0.5, 1e-12);
  }
  EXPECT_EQ(segment_pieces(square, a.metric_length, {}), (std::vector<Index>{2, 2, 2, 2}));

  const std::vector<Metric> aniso(m.num_cells(), metric_from_spacing(0.5, 1.0, {1.0, 0.0}));
  const SegmentMetric b = measure_segments(m, aniso, square);
  EXPECT_NEAR(b.metric_length[0], 2.0, 1e-12);
  EXPECT_NEAR(b.metric_length[1], 1.0, 1e-12);
  EXPECT_NEAR(b.normal_spacing[0], 1.0, 1e-12);  // across the bottom: y spacing
  SurfaceSpacingOptions wide;
  wide.gradation = 2.5;  // lets 1/2 sit next to 1
  EXPECT_EQ(segment_pieces(square, b.metric_length, wide), (std::vector<Index>{2, 1, 2, 1}));
  // With the default limit the sides follow their neighbours' half spacing.
  EXPECT_EQ(segment_pieces(square, b.metric_length, {}), (std::vector<Index>{2, 2, 2, 2}));

  // A loop the mesh's boundary does not hold is not measured.
  const std::vector<Vec2> elsewhere{{2, 0}, {3, 0}, {3, 1}};
  const SegmentMetric c = measure_segments(m, iso, elsewhere);
  for (double l : c.metric_length) EXPECT_TRUE(std::isnan(l));
  EXPECT_EQ(segment_pieces(elsewhere, c.metric_length, {}), (std::vector<Index>{1, 1, 1}));
}

// A spike of 20 pieces on one segment of a 64-gon grades down along the loop both ways; the far
// side stays whole; the whole-piece property holds everywhere.
TEST(SurfaceSpacing, GradationHoldsAlongTheLoop) {
  std::vector<Vec2> circle;
  for (int k = 0; k < 64; ++k) {
    const double t = 2.0 * std::numbers::pi * k / 64;
    circle.push_back({std::cos(t), std::sin(t)});
  }
  std::vector<double> asked(64, 0.5);
  asked[10] = 20.0;
  for (const double beta : {1.5, 2.0, 1.2}) {
    SurfaceSpacingOptions o;
    o.gradation = beta;
    const std::vector<Index> p = segment_pieces(circle, asked, o);
    EXPECT_EQ(p[10], 20);
    expect_graded(circle, p, beta);
    EXPECT_EQ(p[42], 1) << beta;  // the opposite side
    EXPECT_GE(p[9], 20 / beta - 1);
    EXPECT_GE(p[11], 20 / beta - 1);
    for (std::size_t i = 0; i < 64; ++i) EXPECT_GE(p[i], 1);
    // Monotone down from the spike on each side.
    for (int k = 11; k < 30; ++k) EXPECT_LE(p[k + 1], p[k]) << beta << " at " << k;
    for (int k = 10; k > -10; --k) EXPECT_LE(p[(k + 63) % 64], p[(k + 64) % 64]) << beta << " at " << k;
  }
  // The original polygon's own ratio is allowed: a short segment between long ones forces nothing.
  const std::vector<Vec2> uneven{{0, 0}, {1, 0}, {1.01, 0}, {2, 0}, {2, 1}, {0, 1}};
  const std::vector<Index> q = segment_pieces(uneven, std::vector<double>(6, 0.9), {});
  EXPECT_EQ(q, (std::vector<Index>(6, 1)));
  // ... and a metric length of 1 up to round-off is one piece.
  EXPECT_EQ(segment_pieces(uneven, std::vector<double>(6, 1.0 + 1e-12), {}), q);
}

TEST(SurfaceSpacing, SplitKeepsEveryGeometryPoint) {
  const std::vector<Vec2> tri{{0, 0}, {3, 0}, {0, 2}};
  const std::vector<Index> pieces{3, 1, 2};
  const std::vector<Vec2> s = split_loop_segments(tri, pieces);
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0].x, 0.0);
  EXPECT_EQ(s[3].x, 3.0);  // the second original point, after three pieces
  EXPECT_EQ(s[4].y, 2.0);
  EXPECT_NEAR(s[1].x, 1.0, 1e-15);
  EXPECT_NEAR(s[5].y, 1.0, 1e-15);
  for (std::size_t k = 0; k < s.size(); ++k) {
    double d = 1e300;
    for (std::size_t i = 0; i < 3; ++i) d = std::min(d, distance_to_segment(s[k], tri[i], tri[(i + 1) % 3]));
    EXPECT_LT(d, 1e-15);
  }
}

TEST(SurfaceSpacing, RefusesBadInput) {
  const std::vector<Vec2> tri{{0, 0}, {1, 0}, {0, 1}};
  SurfaceSpacingOptions o;
  o.gradation = 1.0;
  EXPECT_THROW(segment_pieces(tri, std::vector<double>(3, 1.0), o), InputError);
  EXPECT_THROW(segment_pieces(tri, std::vector<double>{1.0, -1.0, 1.0}, {}), InputError);
  EXPECT_THROW(segment_pieces(tri, std::vector<double>{1.0, INFINITY, 1.0}, {}), InputError);
  EXPECT_THROW(segment_pieces(tri, std::vector<double>(2, 1.0), {}), InputError);
  SurfaceSpacingOptions few;
  few.max_pieces = 10;
  EXPECT_THROW(segment_pieces(tri, std::vector<double>{50.0, 1.0, 1.0}, few), InputError);
  FamilyOptions fo;
  const Mesh m = family_mesh(MeshFamily::quads, 0, fo);
  EXPECT_THROW(measure_segments(m, std::vector<Metric>(3), tri), InputError);
}

// The loop's own use: the NACA 0012 case meshed, a metric asking for 1e-3 along the wall near the
// upper shock foot (x ~ 0.6) and nothing elsewhere; the refined case keeps all 257 points, splits
// only there (and its graded neighbours), and the full hybrid pipeline meshes it validly with the
// layers on the finer surface.
TEST(SurfaceSpacing, RefinedNacaCaseMeshesValidly) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012");
  const Mesh m = run_pipeline(base, Stage::full).mesh;
  const Vec2 foot{0.6, 0.045};
  auto near_foot = [&](Vec2 p) { return norm(p - foot) < 0.03; };
  std::vector<Metric> metric(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c)
    metric[c] = isotropic_metric(near_foot(cell_centroid(m, c)) ? 1e-3 : 1.0);

  SurfaceSpacingStats st;
  const Case refined = surface_refined_case(base, m, metric, {}, &st);
  EXPECT_EQ(refined.bodies[0].first_height, base.bodies[0].first_height);
  EXPECT_EQ(st.unmeasured_segments, 0);
  EXPECT_EQ(st.segments, 257);
  EXPECT_GT(st.split_segments, 0);
  EXPECT_GT(st.graded_segments, 0);
  EXPECT_LT(st.split_segments + st.graded_segments, 60);  // only around the foot
  EXPECT_GT(st.pieces, st.segments);

  const RawLoop original = body_loops(base.bodies[0]).loops.at(0);
  const RawLoop split = body_loops(refined.bodies[0]).loops.at(0);
  ASSERT_EQ(static_cast<Index>(split.points.size()), st.pieces);
  // Every original point, in order; every new one on the original polygon.
  std::size_t k = 0;
  for (const Vec2& p : original.points) {
    while (k < split.points.size() && !(split.points[k].x == p.x && split.points[k].y == p.y)) ++k;
    ASSERT_LT(k, split.points.size()) << "original point lost";
  }
  const std::size_t n = original.points.size();
  for (const Vec2& p : split.points) {
    double d = 1e300;
    for (std::size_t i = 0; i < n; ++i)
      d = std::min(d, distance_to_segment(p, original.points[i], original.points[(i + 1) % n]));
    EXPECT_LT(d, 1e-14);
  }

  const PipelineResult pr = run_pipeline(refined, Stage::full);
  const ValidityReport v = check_mesh(pr.mesh);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front());
  // The wall of the new mesh is the refined polygon; near the foot its edges meet the metric.
  const int wall = pr.mesh.find_marker("wall");
  Index wall_edges = 0;
  for (const BoundaryEdge& e : pr.mesh.boundary) {
    if (e.marker != wall) continue;
    ++wall_edges;
    const Vec2 a = pr.mesh.points[e.a], b = pr.mesh.points[e.b];
    // Well inside the disc (a segment that only reaches into it was measured outside it).
    if (norm(0.5 * (a + b) - foot) < 0.02) {
      EXPECT_LE(norm(b - a), 1e-3 * (1.0 + 1e-9));
    }
  }
  EXPECT_EQ(wall_edges, st.pieces);
  Index viscous = 0, viscous_base = 0;
  for (Region r : pr.mesh.cell_region) viscous += r == Region::viscous;
  for (Region r : m.cell_region) viscous_base += r == Region::viscous;
  EXPECT_GT(viscous, viscous_base);  // the layers follow the finer surface
}

// The outer loop where the metric reaches it (the wake at the far field): a metric asking for
// spacing 0.5 downstream of x = 90 splits the 100-chord circle's 4.9-chord segments there (and
// their graded neighbours) and nowhere else; the refined outer boundary is a loop file with the
// circle's 128 points kept and its marker named on every point, and the case meshes validly on
// it. With options.outer off the outer boundary stays the generated circle.
TEST(SurfaceSpacing, OuterBoundarySplitsWhereTheMetricReachesIt) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012");
  const Mesh m = run_pipeline(base, Stage::full).mesh;
  std::vector<Metric> metric(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c)
    metric[c] = isotropic_metric(cell_centroid(m, c).x > 90.0 ? 0.5 : 50.0);

  SurfaceSpacingStats st;
  const Case refined = surface_refined_case(base, m, metric, {}, &st);
  EXPECT_EQ(st.split_segments, 0);  // the body's segments are all finer than 50
  EXPECT_EQ(st.outer_segments, 128);
  EXPECT_GT(st.outer_pieces, 128 + 20);
  ASSERT_EQ(refined.outer.kind, OuterBoundary::Kind::file);
  const RawLoop split = outer_loops(refined.outer).loops.at(0);
  ASSERT_EQ(static_cast<Index>(split.points.size()), st.outer_pieces);
  for (const std::string& name : split.segment_names) EXPECT_EQ(name, "farfield");
  const Geometry circle = build_geometry(base);
  const std::vector<Vec2>& original = circle.loops.front().points;
  ASSERT_TRUE(circle.loops.front().is_outer);
  std::size_t k = 0;
  for (const Vec2& p : original) {
    while (k < split.points.size() && norm(split.points[k] - p) > 1e-12) ++k;
    ASSERT_LT(k, split.points.size()) << "original outer point lost";
  }
  // New points only on the downstream side (segments near x = 90 and their graded neighbours).
  for (const Vec2& p : split.points) {
    const bool original_point = std::any_of(original.begin(), original.end(),
                                            [&](Vec2 q) { return norm(p - q) < 1e-12; });
    if (!original_point) {
      EXPECT_GT(p.x, 40.0) << p.x << " " << p.y;
    }
  }
  const PipelineResult pr = run_pipeline(refined, Stage::full);
  const ValidityReport v = check_mesh(pr.mesh);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front());
  const int farfield = pr.mesh.find_marker("farfield");
  Index far_edges = 0;
  for (const BoundaryEdge& e : pr.mesh.boundary) far_edges += e.marker == farfield;
  EXPECT_EQ(far_edges, st.outer_pieces);

  SurfaceSpacingOptions off;
  off.outer = false;
  SurfaceSpacingStats st_off;
  const Case kept = surface_refined_case(base, m, metric, off, &st_off);
  EXPECT_EQ(kept.outer.kind, OuterBoundary::Kind::circle);
  EXPECT_EQ(st_off.outer_pieces, 0);
}

// Merging: between kept points, groups of segments whose metric lengths sum to at most 1, each
// at most `gradation` times the one before; corners, unmergeable segments' ends and point 0 stay.
TEST(SurfaceSpacing, MergedOuterPointsGroupWhereTheMetricAllows) {
  std::vector<Vec2> circle;
  for (int i = 0; i < 16; ++i)
    circle.push_back(Vec2{std::cos(2 * std::numbers::pi * i / 16), std::sin(2 * std::numbers::pi * i / 16)});
  const std::vector<double> ml(16, 0.3);
  const std::vector<char> all(16, 1);
  // Groups 2 (graded from 1), 3 (ceil 1.5 * 2; 0.9 <= 1), 3, 3, and the last 2 before point 0.
  EXPECT_EQ(hymesh::merged_outer_points(circle, ml, all, 30.0, 1.5), (std::vector<Index>{0, 2, 5, 8, 11, 14}));
  // A segment that may not merge (split by the metric, or another marker) keeps both its ends;
  // one the metric did not reach (NaN) stays alone.
  std::vector<char> some = all;
  some[7] = 0;
  std::vector<double> ml_nan = ml;
  ml_nan[12] = std::nan("");
  EXPECT_EQ(hymesh::merged_outer_points(circle, ml_nan, some, 30.0, 1.5),
            (std::vector<Index>{0, 2, 5, 7, 8, 10, 12, 13, 15}));
  // Nothing merges where every segment is already as long as the metric asks.
  EXPECT_EQ(hymesh::merged_outer_points(circle, std::vector<double>(16, 1.0), all, 30.0, 1.5).size(), 16u);
  // A square of 4 x 4 segments: its corners stay whatever the metric asks.
  std::vector<Vec2> square;
  for (int side = 0; side < 4; ++side)
    for (int j = 0; j < 4; ++j) {
      const double t = j / 4.0;
      const Vec2 corners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      square.push_back(corners[side] + t * (corners[(side + 1) % 4] - corners[side]));
    }
  const std::vector<Index> kept = hymesh::merged_outer_points(square, std::vector<double>(16, 0.01), all, 30.0, 100.0);
  EXPECT_EQ(kept, (std::vector<Index>{0, 4, 8, 12}));
  EXPECT_THROW(hymesh::merged_outer_points(circle, ml, all, 30.0, 1.0), InputError);
  EXPECT_THROW(hymesh::merged_outer_points(circle, std::vector<double>(15, 0.3), all, 30.0, 1.5), InputError);
  std::vector<double> negative = ml;
  negative[3] = -1.0;
  EXPECT_THROW(hymesh::merged_outer_points(circle, negative, all, 30.0, 1.5), InputError);
}

// On the sharp NACA 0012 a metric asking for 20 chords at the 100-chord circle merges its
// 4.9-chord segments (the far field's 128 into a few dozen, every kept point one of the
// circle's), the case meshes validly on it with far fewer cells beyond 30 chords; the wall keeps
// its segments, and a marker not in merge_markers merges nothing.
TEST(SurfaceSpacing, FarFieldSegmentsMergeWhereTheMetricIsCoarse) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012_sharp");
  const Mesh m = run_pipeline(base, Stage::full).mesh;
  std::vector<Metric> metric(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c)
    metric[c] = isotropic_metric(norm(cell_centroid(m, c)) > 30.0 ? 20.0 : 0.5);
  SurfaceSpacingOptions opt;
  opt.merge_markers = {"farfield"};
  SurfaceSpacingStats st;
  const Case merged = surface_refined_case(base, m, metric, opt, &st);
  EXPECT_EQ(st.outer_segments, 128);
  EXPECT_LT(st.outer_pieces, 64);
  EXPECT_GT(st.outer_pieces, 20);  // 20-chord pieces: at least 2 pi 100 / 20 = 31
  EXPECT_EQ(st.outer_merged, 128 - st.outer_pieces);
  ASSERT_EQ(merged.outer.kind, OuterBoundary::Kind::file);
  const RawLoop loop = outer_loops(merged.outer).loops.at(0);
  ASSERT_EQ(static_cast<Index>(loop.points.size()), st.outer_pieces);
  const Geometry circle = build_geometry(base);
  const std::vector<Vec2>& original = circle.loops.front().points;
  for (std::size_t i = 0; i < loop.points.size(); ++i) {
    EXPECT_TRUE(std::any_of(original.begin(), original.end(), [&](Vec2 q) { return norm(loop.points[i] - q) < 1e-9; }))
        << "a merged loop's point is not the circle's: " << loop.points[i].x << " " << loop.points[i].y;
    EXPECT_LE(norm(loop.points[(i + 1) % loop.points.size()] - loop.points[i]), 20.0 * (1 + 1e-9));
  }
  const auto far_cells = [](const Mesh& mesh) {
    Index n = 0;
    for (Index c = 0; c < mesh.num_cells(); ++c) n += norm(cell_centroid(mesh, c)) > 30.0;
    return n;
  };
  const Mesh next = run_pipeline(merged, Stage::full).mesh;
  const ValidityReport v = check_mesh(next);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_LT(far_cells(next), far_cells(m) / 3) << far_cells(next) << " of " << far_cells(m);
  // The next cycle measures the circle's segments on the merged chords only with `chords`.
  std::vector<Metric> next_metric(next.num_cells());
  for (Index c = 0; c < next.num_cells(); ++c)
    next_metric[c] = isotropic_metric(norm(cell_centroid(next, c)) > 30.0 ? 20.0 : 0.5);
  const SegmentMetric on_chords = hymesh::measure_segments(next, next_metric, original, 0.0, true);
  const SegmentMetric off_chords = hymesh::measure_segments(next, next_metric, original, 0.0, false);
  int measured = 0, unmeasured = 0;
  for (std::size_t i = 0; i < original.size(); ++i) {
    if (!std::isnan(on_chords.metric_length[i])) {
      ++measured;
      EXPECT_NEAR(on_chords.metric_length[i], norm(original[(i + 1) % original.size()] - original[i]) / 20.0, 1e-9);
    }
    unmeasured += std::isnan(off_chords.metric_length[i]);
  }
  EXPECT_EQ(measured, 128);
  EXPECT_GT(unmeasured, st.outer_merged);  // a chord over k segments leaves all k unmeasured

  opt.merge_markers = {"inflow"};
  SurfaceSpacingStats none;
  surface_refined_case(base, m, metric, opt, &none);
  EXPECT_EQ(none.outer_pieces, 128);
  EXPECT_EQ(none.outer_merged, 0);
}

// The same foot split on the loop's curve (curve_corner_deg, loop_curve.hpp): the new points
// leave the polygon (towards the airfoil, by less than the chord's sagitta), the refined case
// meshes validly, and the next cycle's measurement finds every wall edge of that mesh on the
// base loop only when it allows for the curve.
TEST(SurfaceSpacing, CurveSplitLeavesThePolygonAndIsMeasuredOnTheNextCycle) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012");
  const Mesh m = run_pipeline(base, Stage::full).mesh;
  const Vec2 foot{0.6, 0.045};
  std::vector<Metric> metric(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c)
    metric[c] = isotropic_metric(norm(cell_centroid(m, c) - foot) < 0.03 ? 1e-3 : 1.0);
  SurfaceSpacingOptions opt;
  opt.curve_corner_deg = kDefaultWallCornerDeg;
  SurfaceSpacingStats st;
  const Case refined = surface_refined_case(base, m, metric, opt, &st);
  EXPECT_GT(st.split_segments, 0);

  const RawLoop original = body_loops(base.bodies[0]).loops.at(0);
  const RawLoop split = body_loops(refined.bodies[0]).loops.at(0);
  const std::size_t n = original.points.size();
  int off_polygon = 0;
  for (const Vec2& p : split.points) {
    double d = 1e300;
    std::size_t seg = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double di = distance_to_segment(p, original.points[i], original.points[(i + 1) % n]);
      if (di < d) d = di, seg = i;
    }
    const double chord = norm(original.points[(seg + 1) % n] - original.points[seg]);
    EXPECT_LT(d, 0.05 * chord);  // on a curve through the vertices, not anywhere
    if (d > 1e-9 * chord) ++off_polygon;
  }
  EXPECT_GT(off_polygon, 0);

  const Mesh next = run_pipeline(refined, Stage::full).mesh;
  const ValidityReport v = check_mesh(next);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front());
  const std::vector<Metric> iso(next.num_cells(), isotropic_metric(1.0));
  int unmeasured_polygon = 0, unmeasured_curve = 0;
  const SegmentMetric on_polygon = measure_segments(next, iso, original.points);
  const SegmentMetric on_curve = measure_segments(next, iso, original.points, kDefaultWallCornerDeg);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    unmeasured_polygon += std::isnan(on_polygon.metric_length[i]);
    unmeasured_curve += std::isnan(on_curve.metric_length[i]);
    total += on_curve.metric_length[i];
  }
  EXPECT_GT(unmeasured_polygon, 0);
  EXPECT_EQ(unmeasured_curve, 0);
  // Metric spacing 1: the lengths add up to the wall's length (the blunt NACA 0012's ~2.04).
  EXPECT_NEAR(total, 2.04, 0.02);
}

// A regular 24-gon turns by 15 degrees at every vertex: a 5-degree limit asks three pieces of
// every segment, and the square's corners (90 degrees, kept by the curve) ask for none.
TEST(SurfaceSpacing, TurnPiecesFollowTheTurningAndSkipCorners) {
  std::vector<Vec2> circle;
  for (int k = 0; k < 24; ++k) {
    const double t = 2.0 * std::numbers::pi * k / 24.0;
    circle.push_back({std::cos(t), std::sin(t)});
  }
  for (double l : turn_pieces(circle, kDefaultWallCornerDeg, 5.0)) EXPECT_NEAR(l, 3.0, 1e-9);
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (double l : turn_pieces(square, kDefaultWallCornerDeg, 1.0)) EXPECT_EQ(l, 0.0);
  EXPECT_THROW(turn_pieces(circle, kDefaultWallCornerDeg, 0.0), InputError);
}

// On the sharp NACA 0012 with a metric that asks for nothing finer than the wall (spacing 10),
// the turning limit alone splits the leading edge, where the 256-gon turns by up to 8 degrees, and
// leaves the flat middle of the chord alone; after the split no vertex but the trailing edge turns
// by much more than the limit. Without the limit the same metric splits nothing.
TEST(SurfaceSpacing, LayerFactorsSpreadTheSmallerOneAroundTheLoop) {
  std::vector<double> f(20, 1.0);
  f[1] = 0.25;  // near the loop's start: the spread wraps round to its end
  f[10] = 0.5;
  hymesh::grade_layer_factors(f, 1.5);
  EXPECT_DOUBLE_EQ(f[1], 0.25);  // the split points keep their factors
  EXPECT_DOUBLE_EQ(f[10], 0.5);
  EXPECT_DOUBLE_EQ(f[0], 0.375);
  EXPECT_DOUBLE_EQ(f[19], 0.5625);
  EXPECT_DOUBLE_EQ(f[4], 0.84375);
  EXPECT_DOUBLE_EQ(f[9], 0.75);
  EXPECT_DOUBLE_EQ(f[15], 1.0);  // 0.5 * 1.5^5 and 0.25 * 1.5^6 are both above 1
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_LE(f[i], 1.5 * f[(i + 19) % 20]);
    EXPECT_LE(f[i], 1.5 * f[(i + 1) % 20]);
  }
  for (double bad : {1.0, 0.5, std::nan("")})
    EXPECT_THROW(hymesh::grade_layer_factors(f, bad), InputError);
}

// The metric first height: g = s / h0 at the wall points of a segment asking for normal spacing
// s, at least 1, no taller than the neighbouring pieces are long, 1 where unmeasured, graded.
TEST(SurfaceSpacing, MetricFirstHeightFactorsFollowTheNormalSpacing) {
  const double inf = std::numeric_limits<double>::infinity();
  // A 1 x 1 square of four segments, the first split in four pieces of 0.25.
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Index> pieces{4, 1, 1, 1};
  const double h0 = 1e-3;
  const std::vector<double> s{0.01, 2.0, inf, 1e-4};
  std::vector<double> g = hymesh::metric_first_height_factors(square, pieces, s, h0, 1000.0);
  ASSERT_EQ(g.size(), 7u);
  EXPECT_DOUBLE_EQ(g[0], 1.0);    // the corner shared with segment 3, whose 1e-4 < h0
  EXPECT_DOUBLE_EQ(g[1], 10.0);   // segment 0's new points: 0.01 / h0
  EXPECT_DOUBLE_EQ(g[3], 10.0);
  EXPECT_DOUBLE_EQ(g[4], 10.0);    // corner 1: min(0.01, 2)
  EXPECT_DOUBLE_EQ(g[5], 1000.0);  // corner 2: segment 1's 2 capped at its length 1
  EXPECT_DOUBLE_EQ(g[6], 1.0);    // corner 3: segment 3's 1e-4 again
  // Graded: the large factors fall to `ratio` times their neighbours', the 1s stay.
  g = hymesh::metric_first_height_factors(square, pieces, s, h0, 1.5);
  EXPECT_DOUBLE_EQ(g[0], 1.0);
  EXPECT_DOUBLE_EQ(g[1], 1.5);
  EXPECT_DOUBLE_EQ(g[2], 2.25);
  EXPECT_DOUBLE_EQ(g[6], 1.0);
  EXPECT_DOUBLE_EQ(g[5], 1.5);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_GE(g[i], 1.0);
    EXPECT_LE(g[i], 1.5 * g[(i + g.size() - 1) % g.size()] * (1 + 1e-12)) << i;
  }
  // An unmeasured loop keeps the case's height everywhere.
  const std::vector<double> none(4, inf);
  for (double f : hymesh::metric_first_height_factors(square, pieces, none, h0, 1.5)) EXPECT_EQ(f, 1.0);
  EXPECT_THROW(hymesh::metric_first_height_factors(square, pieces, s, 0.0, 1.5), InputError);
  EXPECT_THROW(hymesh::metric_first_height_factors(square, pieces, s, h0, 1.0), InputError);
  EXPECT_THROW(hymesh::metric_first_height_factors(square, std::vector<Index>{4, 1, 1}, s, h0, 1.5), InputError);
  EXPECT_THROW(hymesh::metric_first_height_factors(square, std::vector<Index>{4, 0, 1, 1}, s, h0, 1.5), InputError);
}

// On the sharp NACA 0012 meshed with the case's 1e-4 first height, a metric asking for 0.002
// everywhere splits the wall into pieces of 0.002 at most and starts every stack at the shorter
// of that and its pieces (up to 20 first heights): the layers lose most of their cells against
// the same split wall with the case's height, and the mesh stays valid; a metric finer than the
// case's height changes nothing.
TEST(SurfaceSpacing, MetricFirstHeightThinsTheLayers) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012_sharp");
  const Mesh m = run_pipeline(base, Stage::full).mesh;
  SurfaceSpacingOptions opt;
  opt.curve_corner_deg = kDefaultWallCornerDeg;
  opt.outer = false;
  opt.metric_first_height = true;
  const auto viscous_cells = [](const Mesh& mesh) {
    Index n = 0;
    for (Index c = 0; c < mesh.num_cells(); ++c) n += mesh.cell_region[c] == Region::viscous;
    return n;
  };
  SurfaceSpacingStats st;
  const Case coarse = surface_refined_case(base, m, std::vector<Metric>(m.num_cells(), isotropic_metric(0.002)),
                                           opt, &st);
  const std::vector<double>& g = coarse.bodies[0].first_height_scale;
  ASSERT_EQ(g.size(), body_loops(coarse.bodies[0]).loops.at(0).points.size());
  EXPECT_GT(st.median_first_height_factor, 10.0);
  EXPECT_GE(st.min_first_height_factor, 1.0);
  EXPECT_LE(st.max_first_height_factor, 20.0 * (1 + 1e-9));
  const Mesh thin = run_pipeline(coarse, Stage::full).mesh;
  const ValidityReport v = check_mesh(thin);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front());
  opt.metric_first_height = false;
  const Case kept = surface_refined_case(base, m, std::vector<Metric>(m.num_cells(), isotropic_metric(0.002)),
                                         opt);
  EXPECT_TRUE(kept.bodies[0].first_height_scale.empty());
  const Mesh layered = run_pipeline(kept, Stage::full).mesh;
  EXPECT_LT(viscous_cells(thin), viscous_cells(layered) / 3) << viscous_cells(thin) << " of " << viscous_cells(layered);
  opt.metric_first_height = true;

  const Case same = surface_refined_case(base, m, std::vector<Metric>(m.num_cells(), isotropic_metric(1e-5)),
                                         opt, &st);
  for (double f : same.bodies[0].first_height_scale) EXPECT_EQ(f, 1.0);
  EXPECT_EQ(st.max_first_height_factor, 1.0);
}

TEST(SurfaceSpacing, TurningLimitRemovesTheLeadingEdgeCorners) {
  const Case base = read_case(fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012_sharp");
  const Mesh m = run_pipeline(base, Stage::full).mesh;
  const std::vector<Metric> metric(m.num_cells(), isotropic_metric(10.0));
  SurfaceSpacingOptions opt;
  opt.curve_corner_deg = kDefaultWallCornerDeg;
  opt.outer = false;
  SurfaceSpacingStats plain, turned;
  surface_refined_case(base, m, metric, opt, &plain);
  EXPECT_EQ(plain.pieces, plain.segments);
  opt.max_turn_deg = 1.0;
  const Case refined = surface_refined_case(base, m, metric, opt, &turned);
  EXPECT_GT(turned.turn_segments, 20);
  EXPECT_EQ(turned.split_segments, 0);
  EXPECT_GT(turned.pieces, turned.segments + 50);
  EXPECT_LT(turned.pieces, 2 * turned.segments);  // the flat middle stays whole

  const RawLoop split = body_loops(refined.bodies[0]).loops.at(0);
  const std::vector<double> turn = loop_turning_deg(split.points);
  double largest = 0.0;
  int above = 0;
  for (double t : turn)
    if (t < kDefaultWallCornerDeg) {
      largest = std::max(largest, t);
      above += t > 1.0 * 1.25;
    }
  const std::vector<double> before = loop_turning_deg(body_loops(base.bodies[0]).loops.at(0).points);
  double largest_before = 0.0;
  for (double t : before)
    if (t < kDefaultWallCornerDeg) largest_before = std::max(largest_before, t);
  EXPECT_GT(largest_before, 7.0);
  EXPECT_LT(largest, 1.5);
  EXPECT_EQ(above, 0) << "largest smooth turn " << largest;

  const Mesh next = run_pipeline(refined, Stage::full).mesh;
  const ValidityReport v = check_mesh(next);
  EXPECT_TRUE(v.ok()) << (v.problems.empty() ? "" : v.problems.front());
  EXPECT_TRUE(refined.bodies[0].layer_scale.empty());  // the case's layers unless asked

  // With split layers the stacks on the split leading edge keep about the height of the unsplit
  // wall's, where the case's layers thin to unit aspect ratio against the finer pieces.
  auto leading_edge_height = [](const Mesh& mesh) {
    double top = 0.0;
    for (Index c = 0; c < mesh.num_cells(); ++c) {
      if (mesh.cell_region[c] != Region::viscous) continue;
      for (Index node : mesh.cell(c)) {
        const Vec2 q = mesh.points[node];
        if (q.x < 0.0 && std::abs(q.y) < 0.003) top = std::max(top, -q.x);
      }
    }
    return top;
  };
  opt.split_layers = true;
  const Case layered = surface_refined_case(base, m, metric, opt);
  ASSERT_EQ(layered.bodies[0].layer_scale.size(), split.points.size());
  const std::vector<double>& f = layered.bodies[0].layer_scale;
  EXPECT_LT(*std::min_element(f.begin(), f.end()), 0.2);
  for (std::size_t i = 0; i < f.size(); ++i)  // graded along the loop (grade_layer_factors)
    EXPECT_LE(f[i], opt.layer_factor_gradation * f[(i + f.size() - 1) % f.size()] * (1 + 1e-12)) << i;
  const Mesh with_layers = run_pipeline(layered, Stage::full).mesh;
  const ValidityReport vl = check_mesh(with_layers);
  EXPECT_TRUE(vl.ok()) << (vl.problems.empty() ? "" : vl.problems.front());
  const double h_base = leading_edge_height(m), h_thin = leading_edge_height(next),
               h_split = leading_edge_height(with_layers);
  EXPECT_LT(h_thin, 0.6 * h_base);
  EXPECT_GT(h_split, 0.7 * h_base) << h_thin << " " << h_base;

  opt.curve_corner_deg = 0.0;
  EXPECT_THROW(surface_refined_case(base, m, metric, opt), InputError);
}
