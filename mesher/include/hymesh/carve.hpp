#pragma once
// Removal of background voxels (thesis chapter 6, "Removal of Background Mesh Elements").
//
// Stages:
//  1. Cut: every background cell that a barrier segment touches, or comes within a tolerance of,
//     is removed. Barriers are closed curves: the body loops and the viscous layers' outer fronts.
//     The cut partitions the remaining cells into blocks that lie wholly on one side of every
//     barrier.
//  2. Flood fill (Figure 6.1, with a queue instead of recursion so 10^6 cells cannot overflow the
//     call stack): unmarked cells are grown into blocks across shared edges; each block is then
//     classified once, by an exact point-in-loop test of one of its cells against the barriers,
//     and the blocks enclosed by a barrier are removed.
//  3. Optionally (CarveOptions::min_neighbours, min_island), voxels left standing alone in the
//     gap are pruned.
// What is left is compacted into a new Mesh, and its exposed edges facing the removed cells are
// chained into the voxel front: closed polylines with the gap to be stitched on their left.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh {

struct CarveOptions {
  // A cell is cut when a barrier segment touches the cell's bounding box grown by `tolerance`
  // times the box's own width in x and height in y (so anisotropic voxels keep their shape of
  // clearance). 0 removes only the cells a segment actually touches (closed cells, exact test).
  double tolerance = 0.5;
  // Beyond the thesis: a cell is also cut when a segment of a clockwise barrier (a body loop or
  // a viscous front) comes within `segment_tolerance` times the segment's length of the cell's
  // box. Voxels much finer than the front beside them (refined by a short front edge, e.g. where
  // a trailing-edge fan meets the surface stacks) then leave the gap instead of standing in it as
  // islands that only slivers can bridge, and the gap is at least about this fraction of a front
  // edge wide, which leaves room for a triangle with angles of 20 degrees on every front edge (its
  // apex stands at least a fifth of the edge away). 0: the voxel-relative tolerance alone.
  double segment_tolerance = 0.0;
  // The same for the segments of a counter-clockwise barrier (an outer loop, e.g. a far-field
  // circle of long segments beside finer voxels), but capped at the cell's own larger side, so
  // an outer loop of a few long sides (a box) cuts no deeper than about one cell. 0.5 gives the
  // far field's stitch room for 20-degree triangles without widening rounds.
  double outer_segment_tolerance = 0.0;
  // Beyond the thesis, stage 3 (pruning): after the flood fill, a kept cell with fewer than
  // `min_neighbours` kept cells across its edges is removed, repeatedly (so a strip one voxel
  // wide hanging into the gap goes back to where it meets a thicker block), and then every kept
  // island (cells connected across edges) of fewer than `min_island` cells. Such voxels stand
  // alone in the gap, enclosed by stitch triangles, or squeeze a narrow passage into slivers;
  // the stitch fills their space instead. 0 and 0: no pruning.
  int min_neighbours = 0;
  Index min_island = 0;
};

// Per input cell, what carving decided.
enum class CarveState : std::uint8_t {
  kept = 0,      // in the domain and clear of every barrier
  cut = 1,       // touched by, or within the tolerance of, a barrier segment
  enclosed = 2,  // in a block enclosed by a barrier (inside a body or a viscous front)
  released = 3,  // kept by the carve, then given to the gap to widen it (carve_and_stitch)
  pruned = 4,    // kept by the cut and the fill, removed by pruning (CarveOptions::min_neighbours)
};

struct CarveResult {
  Mesh kept;                          // the kept cells, compacted: only points used by kept
                                      // cells or by the fronts remain
  std::vector<Index> kept_from_cell;  // kept cell -> background cell
  std::vector<Index> point_from;      // kept point -> background point
  std::vector<CarveState> state;      // background cell -> decision
  // The voxel front: the boundary of the removed cells, as closed polylines of node ids in `kept`
  // (first node not repeated at the end), hanging nodes included, oriented with the removed
  // region (the gap) on their left. Where cut cells reach the background's outer boundary, those
  // outer edges are part of the front (and of front_boundary), so every front is closed; box
  // edges of enclosed cells (outside an outer barrier loop lying inside the root box) are not.
  std::vector<std::vector<Index>> fronts;
  // Front edges a -> b that lie on the background's outer boundary, with the background's marker
  // (an index into kept.markers; kNoMarker when the background did not mark the edge).
  std::vector<BoundaryEdge> front_boundary;
  Index num_blocks = 0;  // contiguous blocks the flood fill found after the cut
};

// Carves `background` (cells: simple CCW polygons sharing nodes along common edges, hanging
// nodes listed by both sides) against `barriers`: closed curves, each a list of points whose
// closing segment is implied, oriented with the domain on their left (body loops clockwise,
// viscous fronts clockwise around their body; an outer loop counter-clockwise when the background
// box extends beyond it, never when the outer loop is the box itself, whose cells it would all
// cut). A
// point is in the domain when it is on the domain side of every barrier (winding number 0 for a
// clockwise barrier, 1 for a counter-clockwise one). Boundary edges of `background` whose cells
// are kept carry over to `kept`.
// Throws InputError for a barrier with fewer than 3 points or a non-finite coordinate, a negative
// tolerance, a background cell node out of range, or a background edge used by more than two cells.
CarveResult carve_background(const Mesh& background,
                             std::span<const std::vector<Vec2>> barriers,
                             const CarveOptions& options = {});

// The compaction and fronts of carve_background for decisions made elsewhere (e.g. cells released
// into the gap afterwards); num_blocks is 0. Throws InputError when `state` has the wrong size.
CarveResult carve_with_state(const Mesh& background, std::vector<CarveState> state);

// Exact winding number of the closed polyline `loop` around `p`, for p not on the loop (a point on
// the loop gets the number of one side or the other).
int winding_number(std::span<const Vec2> loop, Vec2 p);

// Chains directed edges (each node's in-degree equal to its out-degree) into closed polylines.
// Where several chains meet at a node (cells touching at a corner only) the chain takes the
// sharpest left turn, so each polyline hugs the region on its left as tightly as possible.
// Throws InputError naming a node whose in- and out-degree differ.
std::vector<std::vector<Index>> chain_loops(std::span<const Vec2> points,
                                            std::span<const std::array<Index, 2>> edges);

}  // namespace hymesh
