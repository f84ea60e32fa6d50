#pragma once
// Viscous layers (thesis chapter 5): stacks of thin quadrilaterals extruded from every body loop
// that has a first-layer height, with geometric growth to near unit aspect ratio, collision test
// vectors, orphan removal, removal of negative or over-skewed cells, and fans of normals at sharp
// convex corners (beyond the thesis: its sharp trailing edges end in skewed cells).
//
// Pipeline (one function, extrude_layers):
//  1. normals (viscous_normals.cpp): at each loop node the bisector of the two segment normals;
//     at a convex corner turning more than `fan_threshold_deg` a fan of normals rotating from the
//     incoming to the outgoing segment normal, at most `fan_max_angle_deg` apart, all from the
//     same node; near concave corners (turning more than `concave_threshold_deg`) normals are
//     blended with their neighbours so the convergence is spread over several stacks.
//  2. heights (viscous_stack.cpp): layer k has height h0 (1 + r)^k (eq. 5.1); a stack keeps
//     adding layers until its outermost cell's aspect ratio against the local surface spacing
//     (mean length of the node's two segments) is at most 1 + aspect_tolerance; these counts are
//     graded along the loop (a stack lower than both neighbours is raised to the lower of them,
//     then neighbours differ by at most `max_layer_step`), so the front has no deep notches;
//     with layer factors the grading compares heights, and a stack with factor f may stand
//     max_layer_step / f of its own layers above its neighbour's height;
//     where neighbouring normals converge, a stack is capped at half the distance to their
//     crossing.
//  3. collisions (viscous_collision.cpp): a test vector `test_vector_factor` (3) times the stack
//     height is tested against every geometry segment through a SegmentTree; on a hit the height
//     is divided by `reduction` until it passes (Figures 5.6-5.7). Then the outer fronts of all
//     stacks are checked against each other and against all geometry with exact predicates
//     (through SegmentTrees): any touching or crossing, or a stack whose extension by
//     `front_clearance` times its height reaches another front, divides the height of the taller
//     offender by `reduction` again (strip layers are also graded to `max_layer_step`), until
//     none is left. With every cell strictly convex, simple fronts that cross neither each other
//     nor any wall mean the layers of all bodies never overlap. (The thesis's 3x rule is kept for
//     geometry; against other stacks' fronts it would cut a symmetric gap twice, to 1/9 each.)
//  4. cells (viscous_cells.cpp): quads between neighbouring stacks up to the lower of the two
//     (the thesis's march along each pair of normals), triangles then quads inside fans. A cell
//     that is not strictly convex, has an angle under `min_cell_angle_deg` or over
//     `max_cell_angle_deg` ends its strip there (with the cells above it); a strip removed down
//     to the wall leaves its geometry segment exposed (Figure 5.10). A stack keeps only the
//     nodes its strips use, so no orphan node remains (Figure 5.8); node and cell lists are
//     compact.
//  5. skew splitting (optional, `skew_split`): the thesis removes over-skewed cells, Thompson and
//     Chalasani subdivide them past a tolerance (thesis section 5 and future work). Here a quad
//     whose Verdict skew exceeds `max_skew`, or whose largest angle exceeds `max_cell_angle_deg`
//     while it is still strictly convex, becomes the two triangles of the diagonal through its
//     largest angle when both triangles keep all angles within the angle bounds and their
//     largest angle is below the quad's. No node is added, so stacks, fronts and exposed
//     segments are those of the unsplit layers (except strips that now go higher).
//
// Per body (Loop): first_height h0 (0: no layers) and growth r, with an optional factor of both
// per loop point (Loop::layer_scale). Everything else is in ViscousOptions, shared by all bodies.
//
// Layer heights are measured along the stack's unit direction: node k of a stack sits at
// base + direction * h0 ((1 + r)^k - 1) / r. Layers are only ever truncated, never stretched:
// every stack, reduced or not, has first layer h0 and ratio 1 + r between consecutive layers (both
// times its point's layer factor).
#include <string>
#include <vector>

#include "hymesh/geometry.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

struct ViscousOptions {
  double reduction = 3.0;  // height divisor on a collision; > 1
  double aspect_tolerance =
      0.25;  // stop once outer cell aspect (spacing / height) <= 1 + this; >= 0
  double test_vector_factor = 3.0;  // test vector length / stack height against geometry; >= 1
  double front_clearance =
      0.5;                 // required free length beyond a stack's top, in stack heights; >= 0
  int max_layers = 60;     // hard cap on layers per stack; >= 1
  int max_layer_step = 2;  // most layers between neighbouring stacks' aspect-ratio
                           // heights (notches filled first); -1: no grading
  bool fans = true;        // fan normals at sharp convex corners
  double fan_threshold_deg = 30.0;      // convex turning angle above which a corner gets a fan
  double fan_max_angle_deg = 20.0;      // largest angle between neighbouring fan normals
  double concave_threshold_deg = 15.0;  // concave turning angle above which normals are blended
  int blend_passes = 4;                 // smoothing passes (and node radius) of the concave blend
  double min_cell_angle_deg = 5.0;      // cells with a smaller angle are removed
  double max_cell_angle_deg = 150.0;    // cells with a larger angle are removed (over-skewed: the
                                        // cells fanning over a sharp edge without fans have ~175)
  // Skew splitting (after Thompson and Chalasani, thesis ref. [10]; see the top of this file):
  // a quad whose skew exceeds max_skew is replaced by the two triangles of the diagonal through
  // its largest angle, where that lowers the largest angle and both triangles pass the angle
  // bounds; a quad refused only for an angle over max_cell_angle_deg is then also kept as two
  // triangles instead of ending its strip. Off by default: splitting cannot raise a cell's
  // smallest angle (each corner stays whole in one triangle) and lowers it for thin quads.
  bool skew_split = false;
  double max_skew = 0.5;  // Verdict quad skew (0 square, -> 1 flat), in (0, 1)
};

// Where stitching must close the mesh against bare geometry: a segment of a layered body that no
// viscous cell covers. Its nodes are layers.points ids; the domain is on the left of a -> b.
struct ExposedSegment {
  Index loop = 0;     // index into Geometry::loops
  Index segment = 0;  // segment index within the loop (points[segment] -> points[segment + 1])
  Index a = 0;
  Index b = 0;
  int marker = kNoMarker;
};

struct ViscousStats {
  Index bodies = 0;               // loops that received layers
  Index stacks = 0;               // stacks built (fans count each normal)
  Index fan_corners = 0;          // convex corners that received a fan
  Index blended_nodes = 0;        // nodes whose normal was blended near a concave corner
  Index reduced_by_geometry = 0;  // stacks shortened by a test-vector hit on geometry
  Index reduced_by_fronts = 0;    // stack/strip reductions from the front checks
  Index strips_truncated = 0;     // strips ended early by a negative or over-skewed cell
  Index skew_splits = 0;          // quads split into two triangles (skew_split)
  Index exposed_segments = 0;     // geometry segments left bare
  Index front_iterations = 0;     // rounds of the front check until clean
  Index quads = 0;
  Index triangles = 0;
  Index max_layers = 0;  // tallest stack, in layers
};

struct ViscousResult {
  // Region viscous only. Points: first the nodes of every layered body loop, in loop order (loop
  // by loop, as in Geometry::loops), then the stack nodes. Cells are counter-clockwise. Boundary
  // edges: every wall segment under a viscous cell, a -> b with the domain on the left, marked
  // with the loop's segment marker; `markers` is a copy of Geometry::markers, so ids match.
  // Front edges are NOT boundary edges here: stitching meshes against them.
  Mesh layers;

  // The outer fronts, one per layered body (front_loop[f] is its index in Geometry::loops).
  // Each is a CLOSED polyline of node ids into layers.points: the closing edge runs from the last
  // id back to the first, and the first id is not repeated at the end. No two consecutive ids are
  // equal, and no id appears twice in one front. It runs in the same direction as its body loop
  // (clockwise around the body) with the UNMESHED GAP ON ITS LEFT and the viscous cells (or the
  // body, along exposed segments) on its right. It consists of cell edges of `layers` (tops of
  // strips and exposed sides of taller stacks) and of exposed geometry segments; where a body has
  // no cell at all, its front is the body loop itself. Checked with exact predicates: fronts do
  // not touch or cross each other or themselves (each is a simple polygon), nor any geometry
  // segment of any loop, except that a front contains its body's exposed segments and passes
  // through its body's wall nodes at their ends (where a stack side comes down to the wall).
  // Node ids of different fronts are disjoint. Stitching meshes the region left of all fronts
  // (and of the loops without layers) and adds the exposed segments' markers as boundary edges.
  std::vector<std::vector<Index>> fronts;
  std::vector<Index> front_loop;
  std::vector<ExposedSegment> exposed;

  // Stacks (for tests and diagnostics), CSR: stack s has nodes
  // stack_nodes[stack_offsets[s] .. stack_offsets[s + 1]), wall node first; stack_loop[s] is its
  // loop; stack_adjusted[s] is 1 when its height is not that of the aspect-ratio rule alone
  // (grading, collisions, caps or removals changed it). Several stacks share a wall node at a fan.
  std::vector<Index> stack_offsets{0};
  std::vector<Index> stack_nodes;
  std::vector<Index> stack_loop;
  std::vector<std::uint8_t> stack_adjusted;
  std::vector<std::uint8_t> stack_in_fan;  // 1 for the normals of a fan at a sharp convex corner

  ViscousStats stats;
};

// Checks `options` and the first heights of `geometry`'s loops, then extrudes the layers.
// Throws InputError before any work for: a growth rate or first height that is negative, zero
// where required, NaN or Inf; a reduction factor not above 1; a first height not smaller than
// its body (the larger side of the loop's bounding box); an outer loop with a first height; a
// layered loop with fewer than three points or a zero-length segment. A loop's first_height of 0
// means "no layers" (geometry.hpp); a Geometry with no layered loop gives an empty result.
// Loops must already be validated and oriented (domain on the left, no crossings).
ViscousResult extrude_layers(const Geometry& geometry, const ViscousOptions& options);

}  // namespace hymesh
