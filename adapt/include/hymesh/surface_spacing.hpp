#pragma once
// Metric-driven surface spacing: the adaptation loop's way to reach the wall.
//
// The split-tree follows the solution's metric, but the body's segments and the viscous layers
// extruded from them follow the geometry whatever the metric asks (docs/adaptation.md: the
// adapted drag sequence stalled because the shock feet and the trailing edge, where the pressure
// is integrated, kept the geometry's 0.01-chord wall cells). So each adapted cycle meshes a body
// whose polygon is the case's own with its segments split where the metric asks:
//
//  1. Each segment's length in the previous solution's metric, integrated along the wall: the
//     previous mesh's wall edges lying on the segment, each measured in the metric of the cell
//     it bounds (thesis eq. 3.4). The field is cell-wise, so this is its exact length along the
//     wall; the wall cells are the viscous first layer, whose metric comes from the same Lp
//     normalisation as the rest (metric_field.hpp), only not graded.
//  2. ceil(metric length) equal pieces, at least one: never coarser than the original polygon, so
//     the adapted and the uniform sequences keep the same discrete geometry (every original point
//     stays, the new ones lie on the original segments).
//  3. Gradation along the loop: the spacing each segment asks for (its length over its metric
//     length) is limited so that neighbours' spacings differ by at most `gradation`, or by the
//     original polygon's own ratio where that is larger (a fixed geometry's ratio cannot be
//     repaired by splitting without refining it everywhere); then each segment takes the whole
//     number of pieces that meets its graded spacing. Whole pieces add at most a factor
//     n / (n - 1) to a neighbour ratio (n >= 2 pieces; 2 between one and two pieces, which no
//     limit below 2 could avoid without splitting the whole loop). The viscous stacks take their
//     height from the local surface spacing (viscous.hpp), so this keeps the layer front smooth.
//
// The viscous layers keep the case's growth and, unless metric_first_height, its first height:
// the layer then stops where its cells reach unit aspect ratio against the finer surface. The
// metric's own normal spacing at the wall is recorded (SurfaceSpacingStats). It is coarser than
// the case's first height along most of an Euler wall (a median of 18 first heights on the
// sharp NACA 0012 at complexity 2000), so layers grown from that height spend ~16 of their ~20
// levels on a wall-normal resolution no error estimate asked for; metric_first_height starts
// each stack at the metric's normal spacing instead (never below the case's height, never above
// a unit-aspect first cell).
#include <filesystem>
#include <span>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/metric.hpp"

namespace hymesh {

// Turning angle above which a wall vertex is a corner of its curve (wall_corner_deg): the sharp
// NACA 0012's trailing edge turns by 164 degrees, its leading-edge vertices by 8 at most.
inline constexpr double kDefaultWallCornerDeg = 30.0;
// Turning angle above which an outer-loop vertex is kept when far-field segments merge: a
// 128-segment circle turns by 2.8 degrees per vertex and merges, a box's or a ramp's corner stays.
inline constexpr double kMergeCornerDeg = 15.0;

struct SurfaceSpacingOptions {
  double gradation = 1.5;     // > 1: largest ratio of neighbouring piece lengths along a loop
  Index max_pieces = 100000;  // per segment; more is an error (a metric gone wrong), not clamped
  bool outer = true;          // split the outer boundary's segments too (surface_refined_case)
  // > 0: the bodies' new points lie on their loop's curve (loop_curve.hpp), corners above this
  // turning angle kept; 0: on the polygon. The outer loop always splits on its polygon.
  double curve_corner_deg = 0.0;
  // > 0 (needs curve_corner_deg > 0): the bodies' segments are also split until the curve turns
  // by about this many degrees at most from one piece to the next, so a wall that the metric
  // leaves alone still loses its polygon's corners (turn_pieces). 0: the metric alone.
  double max_turn_deg = 0.0;
  // The bodies' viscous stacks on a segment split into m pieces take the first height and growth
  // rate divided by m (CaseBody::layer_scale; an original vertex the larger m of its two
  // segments), as uniform level m has them: the stacks keep the height the unsplit wall gave
  // instead of thinning to unit aspect ratio against the finer pieces, and their normal spacing
  // at every wall distance is divided by m. Off: the case's layers on every piece.
  bool split_layers = false;
  // > 1: largest ratio of the layer factors of neighbouring wall points (grade_layer_factors).
  double layer_factor_gradation = 1.04;
  // The bodies' stacks start at the metric's normal spacing where it is coarser than the case's
  // first height h0 (CaseBody::first_height_scale, growth unchanged): at a wall point the factor
  // g = s / h0, s the smallest normal spacing of the segments it lies on, at least 1 and at
  // most the shorter neighbouring piece over h0 (a first cell no taller than the wall is long:
  // the stack then is that one cell), graded along the loop by first_height_gradation
  // (grade_layer_factors, the finer spreading). Unmeasured segments keep g = 1.
  bool metric_first_height = false;
  double first_height_gradation = 1.1;  // > 1: largest ratio of neighbouring points' factors
  // Outer-boundary segments with these markers (the far field's) also merge where the metric
  // asks for a coarser spacing than the case's polygon (merged_outer_points). Splitting alone
  // never coarsens, and a 100-chord circle of 128 segments holds the voxels beside it at half a
  // segment (2.4 chords) where the drag goal's metric asks for 14-20: a fifth of a 22k-cell
  // adapted mesh. Empty: the outer loop is only split.
  std::vector<std::string> merge_markers;
};

// Neighbouring viscous stacks pair their levels one to one in a strip, so a factor jumping from
// 1 to 1/4 between two points puts the finer stack's level k at a fraction of the coarser one's
// height: a slanted strip top and a deep step in the front, which the stitch fills with slivers.
// Lowers factors until neighbours along the closed loop differ by at most `ratio`, the smaller
// spreading: the unsplit side gets finer layers, the split side keeps the ones its pieces ask
// for. Throws InputError unless ratio > 1.
void grade_layer_factors(std::vector<double>& factors, double ratio);

// The first-height factors of metric_first_height for a loop whose segment i (loop[i] ->
// loop[i + 1]) splits into pieces[i] equal pieces and asks for normal_spacing[i] (infinite:
// unmeasured): one per point of the split loop, in its order (segment i's original point, then
// its pieces[i] - 1 new ones), graded by `ratio`. InputError on mismatched sizes, a segment of
// fewer than one piece, a first height <= 0 or ratio <= 1.
std::vector<double> metric_first_height_factors(std::span<const Vec2> loop, std::span<const Index> pieces,
                                                std::span<const double> normal_spacing,
                                                double first_height, double ratio);

// The points of a closed loop kept when consecutive segments merge where the metric allows it
// (indices into loop, increasing). Segment i (loop[i] -> loop[i + 1]) may merge when
// mergeable[i]; a point stays when a segment beside it may not, or when the loop turns there by
// more than corner_deg (a box's corners: merging would cut the domain). Between kept points the
// walk takes groups of consecutive segments whose summed metric length stays at most 1 (the
// merged segment is no longer than the metric asks; NaN: the segment stays alone), each group at
// most `gradation` times as many segments as the one before it (rounded up), so the merged
// spacing grows gradually away from the kept points. Point 0 always stays. InputError on sizes
// that do not match, gradation <= 1, or a negative metric length.
std::vector<Index> merged_outer_points(std::span<const Vec2> loop, std::span<const double> metric_length,
                                       std::span<const char> mergeable, double corner_deg, double gradation);

// The metric seen along one closed loop's segments.
struct SegmentMetric {
  std::vector<double> metric_length;   // per segment; NaN where no wall edge of the mesh lies on it
  std::vector<double> normal_spacing;  // smallest spacing the metric asks normal to the segment
};

// Segment i joins loop[i] -> loop[(i + 1) % n]. `metric` holds one tensor per cell of `mesh`. A
// boundary edge of the mesh belongs to a segment when both its ends lie on it (to 1e-9 of the
// segment's length; the mesher's points on a segment are computed, not exact).
// With corner_deg > 0 the edges may lie on the loop's curve instead (a previous cycle split on
// it): the tolerance grows to 1.5 times the curve's largest distance from each chord.
// With chords, a boundary edge joining two loop vertices across several segments (merged by
// a previous cycle, merged_outer_points) measures each segment it spans, along that segment,
// in the metric of the cell beside it; without, such edges are not on any segment.
SegmentMetric measure_segments(const Mesh& mesh, std::span<const Metric> metric,
                               std::span<const Vec2> loop, double corner_deg = 0.0, bool chords = false);

// Pieces per segment (step 2 and 3 above; a NaN metric length keeps the segment whole). For
// neighbours i, j with pieces of length h = L / n and r = max(gradation, L_j / L_i):
// h_j <= r h_i n_i / (n_i - 1) when n_i >= 2, h_j <= r h_i when n_i = 1, and n_i >= the ceil of
// segment i's metric length. InputError if gradation <= 1, a metric length is negative or
// infinite, or a segment would need more than max_pieces.
std::vector<Index> segment_pieces(std::span<const Vec2> loop, std::span<const double> metric_length,
                                  const SurfaceSpacingOptions& options);

// The metric length a curve-split segment needs for its pieces to turn by at most max_turn_deg:
// (tau_i + tau_{i+1}) / (2 max_turn_deg), tau the polygon's turning at the segment's ends (0 at
// corners, which the curve keeps). Split into n pieces on the curve, a segment turns by about
// (tau_i + tau_{i+1}) / 2 along its length, so its new vertices turn by about that over n, and an
// original vertex by tau / 2 over each neighbour's n. InputError if max_turn_deg <= 0.
std::vector<double> turn_pieces(std::span<const Vec2> loop, double corner_deg, double max_turn_deg);

struct SurfaceSpacingStats {
  Index segments = 0;            // of all bodies
  Index pieces = 0;              // segments after splitting
  Index split_segments = 0;      // segments the metric split
  Index graded_segments = 0;     // segments split further only by the gradation
  Index unmeasured_segments = 0; // no wall edge of the previous mesh on them (kept whole)
  Index turn_segments = 0;       // segments the turning limit split further than the metric
  double max_pieces_per_segment = 0.0;
  // The metric's normal spacing at the wall: smallest and median over segments, and the smallest
  // first-layer height of the bodies, to compare (layers finer than the metric there already).
  double min_normal_spacing = 0.0, median_normal_spacing = 0.0, first_height = 0.0;
  // metric_first_height: the factors g of the first height over all bodies' wall points.
  double min_first_height_factor = 1.0, median_first_height_factor = 1.0, max_first_height_factor = 1.0;
  Index outer_segments = 0, outer_pieces = 0;  // the outer loop before and after splitting
  Index outer_merged = 0;  // outer segments that merge_markers merged away
};

// The case with every body's loop held in memory (CaseBody::loop) with its segments split by
// segment_pieces on the metric `metric` of `mesh` (the previous cycle's mesh and the metric its
// solution asks for), each body segment's metric length raised to turn_pieces when
// options.max_turn_deg > 0, each body's layer_scale set when options.split_layers and its
// first_height_scale when options.metric_first_height. Bodies without a loop on the mesh's
// boundary, or with no wall edges matched, keep their segments. With options.outer the outer
// boundary's segments are split the same way (and, with merge_markers, merged by
// merged_outer_points, measured across the previous cycle's chords), its loop (generated or read)
// held in memory with its boundary names as an outer of kind file (kept as it is when nothing
// splits or merges); after a merge the case's mesh.outer_margin grows the root box so that the
// free band outside the loop is four of its longest segments wide. A body's loops must be one
// (InputError otherwise).
Case surface_refined_case(const Case& base, const Mesh& mesh, std::span<const Metric> metric,
                          const SurfaceSpacingOptions& options, SurfaceSpacingStats* stats = nullptr);

}  // namespace hymesh
