#pragma once
// Uniform refinement of a case's hybrid mesh: the reference sequence that an adapted sequence is
// judged against (issue 8: "uniformly refined meshes of the same kind"). Level m is the case
// meshed by the same pipeline with every spacing divided by m:
//
//  - every geometry segment split into m equal pieces (the loops held in memory), the new
//    points on the polygon or, with corner_deg > 0, on a curve through its vertices
//    (loop_curve.hpp; the adapted cycles' wall splits take the same choice, so both sequences
//    converge to one geometry: on the polygon that is the polygon's, corners and all), the
//    generated outer circle or box with m times the segments;
//  - viscous layers: first height h0 / m and growth rate r / m. Along a stack the spacing grows
//    as h(d) ~ h0 + r d (thesis eq. 5.1 for small r), so both together divide the spacing at
//    every wall distance by m; the layer cap grows by m to leave the stacks their height;
//  - the split-tree's minimum and maximum spacing and the spacing boxes divided by m;
//  - the background away from the geometry: the base mesh's (level 1) non-viscous cells as
//    metric sources, each its implied metric with the spacing divided by m over the cell's box.
//    Without them the tree's 2:1 gradation would leave the far field as coarse as level 1, so
//    only the wall region would refine.
// Cells then grow about as m^2. Meshes to mimic ([[spacing_mesh]]) cannot be scaled and are
// refused.
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/geometry_io.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/metric.hpp"

namespace hymesh {

// The case at level m, a power of two (the split-tree only halves: another factor would round
// the background to the next power of two below while the surface took the exact factor);
// InputError otherwise, or for a case with [[spacing_mesh]] entries.
// The split body and outer loops are held in memory (CaseBody::loop, OuterBoundary::loop); the
// base case is unchanged. corner_deg > 0: the new wall points lie on the loop's curve
// (loop_curve.hpp) with corners above that turning angle kept; 0: on the polygon.
Case uniformly_refined_case(const Case& base, int m, double corner_deg = 0.0);

// Each segment of a closed loop split into m equal pieces, in loop order (the closing segment
// too): m times the points, the originals at every m-th position.
std::vector<Vec2> split_loop_segments(const std::vector<Vec2>& points, int m);
// The same with pieces[i] (>= 1) equal pieces for segment i, which starts at points[i].
std::vector<Vec2> split_loop_segments(const std::vector<Vec2>& points, std::span<const Index> pieces);

// The single loop of `source` (a body's or outer boundary's loops, body_loops / outer_loops)
// with segment i split into pieces[i] equal pieces. Every piece keeps its segment's boundary
// name and source line, so markers and messages are those of the original segment.
// InputError if `source` holds more than one loop or `pieces` does not match it.
// corner_deg as for uniformly_refined_case.
RawLoop split_loop(const LoopFile& source, std::span<const Index> pieces, double corner_deg = 0.0);

// Writes `loop` as a loop file (`x y [boundary]` lines) with `how` in the header comment: the
// geometry an adapted cycle was meshed from, for a look or a rerun. Read back it is the same loop,
// but for an unnamed segment after a named one, which the reader gives the name before it.
void write_loop_file(const std::filesystem::path& out, const RawLoop& loop, std::string_view how);

// The implied metric (metric.hpp) of every non-viscous cell of `base` with all spacings
// multiplied by `factor` (> 0), each over the cell's bounding box. Cells whose implied metric is
// not positive definite give none.
std::vector<MetricSource> scaled_mesh_sources(const Mesh& base, double factor);

}  // namespace hymesh
