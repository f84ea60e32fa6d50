#pragma once
// Stitching (thesis chapter 6, "Triangulation"): a constrained Delaunay triangulation of the gap
// between the fronts left by carving (the exposed voxel edges with their hanging nodes), the outer
// front of the viscous layers, and exposed geometry segments.
//
// The thesis triangulates the gap without adding points. Beyond it (its future-work item on the
// quality of the stitching layer), `StitchOptions::steiner` (on by default) refines the gap with
// interior Steiner points by Delaunay refinement (Ruppert's circumcentre insertion with Ungor's
// off-centres, "Off-centers: a new type of Steiner points for computing size-optimal
// quality-guaranteed Delaunay triangulations", LATIN 2004) under the rule that no front edge is
// ever split, so the stitch stays conforming with the voxels and the viscous layers:
//  - a candidate point that would see a front edge of its cavity under more than 120 degrees (a
//    diametral lens, after Shewchuk, "Delaunay refinement algorithms for triangular mesh
//    generation", 2002) or that lies beyond a front edge is not inserted;
//  - instead, where Ruppert would split that edge, the edge's own apex is inserted: the point on
//    its bisector that sees it under max(60 degrees, current apex angle + 5), giving the edge an
//    isosceles triangle with base angles above the target;
//  - no point goes nearer than half its intended spacing to a vertex it would join (which keeps
//    narrow places from cascading into ever smaller triangles).
// A size field interpolated linearly from the front spacing (each front node's mean adjacent
// front-edge length) also splits triangles much larger than the local spacing, which grades
// sizes smoothly from the fine viscous front to the coarser voxels across a wide gap.
// Each insertion above must improve the faces it touches (greedy, so narrow places cannot
// cascade), which leaves faces where a good mesh needs several points at once, typically at a
// step of a viscous front in a narrow passage (a short front edge between long ones). Three
// further steps, each kept only where it improves the mesh, take care of those:
//  - corner fans (front corners with very unequal edges) are seeded whole and taken out again
//    when they leave the wedge worse; a fan point may see the wedge's own edges badly on the way;
//  - repair transactions: a candidate of a face left bad is inserted whatever its fan, the faces
//    it makes are refined greedily, and the lot is kept only when it leaves fewer bad faces (or
//    a larger smallest angle) than it destroyed; otherwise its points are removed again;
//  - smoothing: Steiner vertices of the faces left bad, and their Steiner neighbours, move to
//    the best of their neighbours' centroid, the optimal-Delaunay point (Chen and Xu 2004) and a
//    compass search, or are removed, when that raises the smallest angle around them.
//
// What "the fronts allow": since no front edge may be split, StitchResult sorts every triangle
// left below the target by cause:
//  - forced by an input angle (front_angle_limited): it has a corner at a front node inside a
//    wedge (between the two front edges there) that no fan of triangles with all angles >= target
//    can fill: narrower than the target, or with its two front edges' lengths s <= l so unequal
//    that l / s > max over k of (sin(alpha / k + target) / sin(target))^k (alpha the wedge angle,
//    k the number of triangles of the fan; the law of sines bounds each one's ratio);
//  - forced by a front edge that cannot be split (encroach_limited): it has a front edge a-b
//    whose apex is a front node seeing a-b under more than 180 - 2 target degrees (in any
//    constrained Delaunay triangulation that node, visible from a-b, is the apex or nearer), or
//    another front edge reaches into the isosceles triangle on a-b with base angles equal to the
//    target, which every triangle on a-b with all angles >= target contains (a gap narrower than
//    about a fifth of the edge);
//  - anything else (unforced): the refinement's own shortfall.
// carve_and_stitch removes the second kind where voxels cause it, by widening the gap: it
// releases the voxels at such triangles and stitches again.
//
// Pipeline use: carve_background (or carve_and_stitch) with barriers = the viscous fronts'
// coordinates, the body loops without layers, and the outer loop when the background box extends
// beyond it; the gap loops = the voxel fronts (with front_boundary), the viscous fronts, and the
// loops without layers (GapFronts); then assemble_mesh({layers, kept, stitch}) with the Geometry,
// which marks the stitch's edges on exposed geometry segments.
//
// CGAL (Constrained_Delaunay_triangulation_2 over Exact_predicates_inexact_constructions_kernel)
// is used inside stitch_cdt.cpp only; no CGAL type crosses this interface.
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "hymesh/carve.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

struct StitchOptions {
  bool steiner = true;         // insert interior Steiner points (never on a front edge)
  double min_angle_deg = 20.0; // refinement target; must lie in (0, 30]: Delaunay refinement
                               // terminates for bounds up to about 20.7 degrees (off-centres and
                               // the encroachment rule keep it finite beyond, as does the cap)
  double size_ratio = 1.5;     // split triangles whose longest edge exceeds this times the
                               // interpolated front spacing; 0 disables the size criterion
  Index max_steiner = -1;      // cap on inserted points; -1: 10 * front nodes + 10000
};

struct StitchResult {
  // points: the input points (same ids) followed by the Steiner points; cells: the gap's
  // triangles, counter-clockwise, tagged Region::stitch; boundary: the `boundary` edges passed in
  // (with `markers`).
  Mesh mesh;
  Index num_input_points = 0;
  Index num_steiner = 0;
  double min_angle_deg = 0.0;       // over the stitch triangles
  Index below_target = 0;           // triangles with an angle below options.min_angle_deg
  // Of those (see the top of this file): forced by an input angle between front edges, forced
  // by a front edge that cannot be split, and not forced by the fronts.
  Index front_angle_limited = 0;
  Index encroach_limited = 0;
  Index unforced = 0;
  bool hit_cap = false;             // refinement stopped at max_steiner
  std::vector<Index> limited_cells; // the triangles below target not forced by an input angle
};

// Triangulates the region between the closed `loops` (node ids into `points`; the closing edge is
// implied; every loop oriented with the gap on its left: the voxel front around the gap, viscous
// fronts and body loops clockwise around their body). Points not used by a loop are carried along
// but not triangulated. `boundary` lists front edges that are also outer boundary edges (as
// CarveResult::front_boundary), copied into the result with `markers`.
// Throws InputError when a loop has fewer than 3 nodes or an id out of range, two ids share a
// position, fronts cross or touch (a front node on another front edge, an edge used twice), or
// the loops are not consistently oriented with a bounded gap on their left.
StitchResult stitch_gap(std::span<const Vec2> points, std::span<const std::vector<Index>> loops,
                        const StitchOptions& options = {},
                        std::span<const BoundaryEdge> boundary = {},
                        std::span<const std::string> markers = {});

// Delaunay triangulation of a point set (its convex hull), for meshes built in code such as
// jittered-triangle meshes. Triangles are counter-clockwise, tagged Region::stitch, over the given
// point ids; no boundary edges are marked (use mark_open_edges). Throws InputError for fewer than
// 3 points, a non-finite coordinate, a duplicate point, or all points collinear.
Mesh delaunay_of_points(std::span<const Vec2> points);

// Gathers the fronts of several parts into one point array for stitch_gap, merging nodes with
// identical coordinates (so a node shared by two parts becomes one id).
class GapBuilder {
public:
  // Adds `loops` (node ids into mesh.points) and `boundary` edges (same numbering, markers into
  // mesh.markers).
  void add(const Mesh& mesh, std::span<const std::vector<Index>> loops,
           std::span<const BoundaryEdge> boundary = {});
  // Adds loops given by coordinates (e.g. body loops without viscous layers: exposed geometry).
  void add(std::span<const std::vector<Vec2>> loops);

  const std::vector<Vec2>& points() const { return points_; }
  const std::vector<std::vector<Index>>& loops() const { return loops_; }
  const std::vector<BoundaryEdge>& boundary() const { return boundary_; }
  const std::vector<std::string>& markers() const { return markers_; }

  StitchResult stitch(const StitchOptions& options = {}) const {
    return stitch_gap(points_, loops_, options, boundary_, markers_);
  }

private:
  Index point_id(Vec2 p);
  std::vector<Vec2> points_;
  std::vector<std::vector<Index>> loops_;
  std::vector<BoundaryEdge> boundary_;
  std::vector<std::string> markers_;
  std::unordered_map<std::uint64_t, std::vector<Index>> by_position_;
};

// Carving and stitching together, widening the gap where the fronts forbid the target angle (the
// thesis's future-work remedy, "increasing the size of the gap region"): after each stitch, the
// kept voxels touching a voxel-front node of a triangle left below the target (other than at an
// angle between two front edges) are released into the gap (CarveState::released), and the gap
// is stitched again, up to `max_rounds` times. The stitch with the fewest such triangles wins
// (ties: the larger minimum angle).
struct GapFronts {
  const Mesh* viscous = nullptr;                       // viscous layers, or null
  std::vector<std::vector<Index>> viscous_fronts;      // their outer fronts (ids into viscous)
  std::vector<std::vector<Vec2>> exposed_loops;        // geometry bounding the gap directly
};
struct CarvedStitch {
  CarveResult carved;
  StitchResult stitch;  // over GapBuilder's points: ids match nothing else; assemble merges them
  int rounds = 0;       // widening rounds that released cells
  Index released = 0;   // cells released into the gap in all
};
CarvedStitch carve_and_stitch(const Mesh& background, std::span<const std::vector<Vec2>> barriers,
                              const GapFronts& fronts, const CarveOptions& carve = {},
                              const StitchOptions& stitch = {}, int max_rounds = 3);

}  // namespace hymesh
