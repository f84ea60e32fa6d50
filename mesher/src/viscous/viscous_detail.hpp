#pragma once
// Internal to the viscous*.cpp files: the stack plan that normals, heights, collisions and cells
// fill in turn before any mesh node exists.
//
// Stacks of one body are stored consecutively in loop order ([first_stack, first_stack + count)),
// a fan contributing several stacks at one wall node. Strip t of a body joins stack t to the next
// stack of the same body (cyclically): a wall strip when the two stacks stand on different nodes
// (its base is geometry segment `strip_segment`), a fan strip when they share the node.
//
// Node ids are assigned before the mesh exists and are the final ids of ViscousResult::layers:
// the wall nodes of all layered loops get ids 0 .. num_wall_nodes - 1 in loop order, and level
// k >= 1 of stack s gets level_bases(plan)[s] + k - 1 (bases follow the current stack_layers).
#include <cstdint>
#include <span>
#include <vector>

#include "hymesh/geometry.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/segment_tree.hpp"
#include "hymesh/viscous.hpp"

namespace hymesh::viscous_detail {

struct Body {
  Index loop = 0;
  Index first_stack = 0;
  Index num_stacks = 0;
  Index first_node = 0;  // id of the loop's point 0
  double h0 = 0.0;
};

struct Plan {
  std::vector<Body> bodies;
  // Per stack.
  std::vector<Index> body;
  std::vector<Index> wall_node;   // node id of the base
  std::vector<Index> loop_point;  // point index within the loop
  std::vector<Vec2> base;
  std::vector<Vec2> dir;        // unit
  std::vector<double> spacing;  // local surface spacing at the base
  // Node offsets along each stack, levels() per stack: offsets[s * levels() + k] =
  // h0 ((1 + r)^k - 1) / r, k = 0 .. max_layers, h0 and r those of the stack's loop point.
  std::vector<double> offsets;
  std::vector<double> layer_factor;  // the stack's loop point's factor f of h0 and r (1: none)
  std::vector<int> layer_cap;  // most layers of the stack: options.max_layers / its layer factor
  int max_layers = 0;          // the largest layer_cap
  std::vector<std::uint8_t> in_fan;
  std::vector<int> raw_aspect_layers;  // layers wanted by the aspect-ratio rule alone
  std::vector<int> aspect_layers;      // the same after grading along the loop
  std::vector<int> wanted;             // after caps and reductions
  // Per strip (same index as its first stack).
  std::vector<std::uint8_t> fan_strip;
  std::vector<Index> strip_segment;  // segment index within the loop, or -1 for fan strips
  std::vector<int> strip_cap;        // layers the cells allow (convexity, angles)
  // Derived by settle(): layers per strip and per stack.
  std::vector<int> strip_layers;
  std::vector<int> stack_layers;

  int max_layer_step = -1;  // grading of strip layers in settle(); -1: none
  Index num_wall_nodes = 0;
  ViscousStats stats;

  Index num_stacks() const { return static_cast<Index>(base.size()); }
  Index next_stack(Index s) const {
    const Body& b = bodies[body[s]];
    return s + 1 < b.first_stack + b.num_stacks ? s + 1 : b.first_stack;
  }
  Index prev_stack(Index s) const {
    const Body& b = bodies[body[s]];
    return s > b.first_stack ? s - 1 : b.first_stack + b.num_stacks - 1;
  }
  int levels() const { return max_layers + 1; }
  double height(Index s, int k) const {
    return offsets[static_cast<std::size_t>(s) * static_cast<std::size_t>(levels()) + static_cast<std::size_t>(k)];
  }
  Vec2 node_at(Index s, int k) const { return base[s] + height(s, k) * dir[s]; }
  // Largest layer count whose total height is at most `h` on stack s.
  int layers_within(Index s, double h) const;
  // The grading step `step` (layers at factor 1) in stack s's own layers: step / f, whole. A
  // stack whose layers are f times as thin moves by as much height with 1 / f times the layers.
  int layer_step(Index s, int step) const;
};

// Stage 1: stacks, normals, fans and blends for every layered loop (viscous_normals.cpp).
Plan plan_stacks(const Geometry& geometry, const ViscousOptions& options);
// Stage 2: aspect-ratio heights and caps where neighbouring normals converge (viscous_stack.cpp).
void choose_heights(Plan& plan, const ViscousOptions& options);
// The segments of all loops of `geometry`, loop by loop, segment i of a loop running from point i
// to point i + 1: one tree for the test vectors and the front checks (viscous_collision.cpp).
SegmentTree geometry_segment_tree(const Geometry& geometry);
// Stage 3a: test vectors against all geometry segments (viscous_collision.cpp).
void reduce_by_test_vectors(Plan& plan, const Geometry& geometry, const SegmentTree& geometry_tree,
                            const ViscousOptions& options);
// Stage 4a: per strip, how many layers of cells are valid (viscous_cells.cpp).
void cap_strips_by_cells(Plan& plan, const ViscousOptions& options);
// Strip and stack layer counts from wanted heights and caps; no orphan nodes (viscous_cells.cpp).
void settle(Plan& plan);
// Stage 3b: front checks until no front touches another (viscous_collision.cpp).
void resolve_front_conflicts(Plan& plan, const Geometry& geometry, const SegmentTree& geometry_tree,
                             const ViscousOptions& options);

// One step along a body's outer front: the node (stack, level) and what the edge leaving it is.
// The edge arriving at this node from the previous one is either a side of `edge_stack` (the part
// of a taller stack above its lower neighbour strip) or the top of strip `edge_strip` (at level 0
// of a wall strip: the exposed geometry segment).
struct FrontNode {
  Index stack = 0;
  int level = 0;
  Index edge_stack = -1;
  Index edge_strip = -1;
};
// The closed front of body b as (stack, level) pairs, consecutive duplicates of one node removed.
std::vector<FrontNode> walk_front(const Plan& plan, Index b);
// Node id of (stack, level) given per-stack level bases.
inline Index node_id(const Plan& plan, const std::vector<Index>& level_base, FrontNode f) {
  return f.level == 0 ? plan.wall_node[f.stack] : level_base[f.stack] + f.level - 1;
}
std::vector<Index> level_bases(const Plan& plan);

// Skew splitting of quad q (counter-clockwise corners): the corner i whose diagonal to corner
// i + 2 splits it into two acceptable triangles, or -1 to keep the quad (viscous.hpp, stage 5).
int skew_split_corner(std::span<const Vec2> q, const ViscousOptions& options);

// Stage 5: the mesh, fronts and stacks (viscous_cells.cpp).
ViscousResult build_result(const Plan& plan, const Geometry& geometry,
                           const ViscousOptions& options);

}  // namespace hymesh::viscous_detail
