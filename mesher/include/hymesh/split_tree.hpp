#pragma once
// The anisotropic split-tree of the background mesh (thesis chapter 4).
//
// Every voxel splits into two halves, along x or along y, so cells of aspect ratio 2^k appear
// (Figures 4.6, 4.7, 4.15); with aspect-ratio limit 1 every leaf is square and the tree
// reproduces a quad-tree. The tree is a node pool with integer parent and child indices; the two
// children of a node are stored next to each other (child, child + 1).
//
// Coordinates are integers ("tree units"): the root is the square [0, 2^kTreeBits)^2, and a node
// at levels (lx, ly) has width 2^(kTreeBits - lx) and height 2^(kTreeBits - ly). Point location,
// neighbour search and node identity are therefore exact. A point on the side shared by two
// cells belongs to the upper / right one.
//
// Neighbour ordering (thesis Figure 4.8): the twelve places around a voxel, counter-clockwise from
// the upper half of the right face. Each is found by point location at a point just outside the
// voxel: the face quarter points and the diagonal corners.
//
//        4 | 3   2 | 1
//        --+-------+--
//        5 |       | 0
//        6 |       | 11
//        --+-------+--
//        7 | 8   9 | 10
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "hymesh/box.hpp"
#include "hymesh/memory.hpp"
#include "hymesh/metric.hpp"

namespace hymesh {

inline constexpr Index kNoNode = -1;
inline constexpr int kTreeBits = 30;
inline constexpr int kMaxTreeLevel = 28;  // per axis; keeps quarter points on integer units

// Table 4.2. During refinement only none, x and y occur; removal of voxels (chapter 6) uses the
// others.
enum class SplitCode : std::uint8_t {
  none = 0,        // a leaf
  x = 1,           // split on the x-axis: the x-range is halved; child = left, child + 1 = right
  y = 2,           // split on the y-axis: the y-range is halved; child = bottom, child + 1 = top
  left_only = 3,   // the right (or top) child was removed; child is the only child
  right_only = 4,  // the left (or bottom) child was removed; child + 1 is the only child
  childless = 5,   // both children were removed
};

struct SplitNode {
  Index parent = kNoNode;
  Index child = kNoNode;      // first child; the second is child + 1
  std::uint32_t x0 = 0, y0 = 0;  // lower-left corner, tree units
  std::uint8_t lx = 0, ly = 0;   // refinement levels in x and y
  SplitCode split = SplitCode::none;
  std::uint8_t axis = 0;      // for left_only / right_only / childless: 1 x-split, 2 y-split
};

static_assert(sizeof(SplitNode) == 20, "the node pool stores 20 bytes per voxel");

struct SplitTreeOptions {
  // Largest allowed width/height (or height/width) of a leaf. The tree makes powers of two, so the
  // effective limit is 2^floor(log2(limit)); 1 gives a quad-tree. From 1 to
  // kMaxAspectRatioLimit (check_aspect_ratio_limit).
  double aspect_ratio_limit = 4.0;
  // Refinement toward the metric stops at this spacing (it does not stop the required
  // constraints). 0: none.
  double min_spacing = 0.0;
  // Leaves larger than this are split even where no metric source reaches.
  double max_spacing = std::numeric_limits<double>::infinity();
  // Desired constraints (Figures 4.12-4.14); the required ones (aspect ratio, two neighbours
  // per face) always hold.
  bool corner_gradation = true;
  bool anisotropic_gradation = true;
  bool cross_cell_gradation = true;
};

// log2 of the effective aspect-ratio limit (the largest allowed |lx - ly|).
int max_level_difference(const SplitTreeOptions& options);

// The leaves' level difference is stored in 3 bits: at most 7, an aspect ratio of 2^7.
inline constexpr double kMaxAspectRatioLimit = 128.0;
// InputError at `where` unless 1 <= limit <= kMaxAspectRatioLimit: the one check of the limit,
// for the case reader (where: file:line) and the tree (where: "mesh options").
void check_aspect_ratio_limit(double limit, const std::string& where);

class SplitTree {
public:
  // The root is the square of side max(width, height) with the box's lower-left corner and
  // covering it.
  explicit SplitTree(const Box& domain);

  Index num_nodes() const { return static_cast<Index>(nodes_.size()); }
  Index num_leaves() const { return num_leaves_; }
  const SplitNode& node(Index n) const { return nodes_[n]; }
  std::span<const SplitNode> nodes() const { return nodes_; }
  bool is_leaf(Index n) const { return nodes_[n].split == SplitCode::none; }

  const Box& root_box() const { return root_; }
  double unit() const { return unit_; }  // length of one tree unit
  static std::uint32_t width_units(const SplitNode& n) { return 1u << (kTreeBits - n.lx); }
  static std::uint32_t height_units(const SplitNode& n) { return 1u << (kTreeBits - n.ly); }
  double width(Index n) const { return unit_ * width_units(nodes_[n]); }
  double height(Index n) const { return unit_ * height_units(nodes_[n]); }
  Box box(Index n) const;
  Vec2 to_world(double X, double Y) const { return {root_.lo.x + X * unit_, root_.lo.y + Y * unit_}; }
  Vec2 to_units(Vec2 p) const { return {(p.x - root_.lo.x) / unit_, (p.y - root_.lo.y) / unit_}; }

  // Splits leaf n along `axis` (SplitCode::x or ::y); returns the first child. Levels past
  // kMaxTreeLevel are refused (returns kNoNode).
  Index split(Index n, SplitCode axis);

  // The leaf containing the tree-unit point (X, Y), searching up from `start` and then down
  // (Figure 4.9). kNoNode outside the root or in a removed part.
  Index locate_units(std::int64_t X, std::int64_t Y, Index start = 0) const;
  Index locate(Vec2 p) const;
  // Figure 4.8: the leaf at each of the twelve neighbour places of leaf n (kNoNode outside the
  // root). The same leaf may appear at several places.
  std::array<Index, 12> neighbours(Index n) const;

  std::vector<Index> leaves() const;
  int max_depth() const;
  std::size_t memory_bytes() const { return nodes_.capacity() * sizeof(SplitNode); }
  void reserve(std::size_t nodes) { nodes_.reserve(nodes); }

private:
  Box root_;
  double unit_ = 1.0;
  std::vector<SplitNode, NodePoolAllocator<SplitNode>> nodes_;
  Index num_leaves_ = 1;
};

// Tree units of the query points of Figure 4.8 for node n (index k of the ordering).
std::array<std::int64_t, 2> neighbour_point(const SplitNode& n, int k);

struct SplitTreeStats {
  Index leaves = 0, nodes = 0;
  int max_depth = 0;
  int max_level_x = 0, max_level_y = 0;
  double min_leaf_size = 0.0;      // smallest leaf side
  Index metric_splits = 0;         // splits asked for by the metric
  Index constraint_splits = 0;     // splits asked for by the constraints
  int constraint_rounds = 0;       // verification sweeps of the constraint pass
  double metric_seconds = 0.0, constraint_seconds = 0.0;
  std::array<Index, 8> leaves_by_aspect{};  // leaves with aspect ratio 2^k, k = |lx - ly|
  std::size_t memory_bytes = 0;
};

// Refines every leaf while one of its edges has metric length above 1 in a source whose extent
// the leaf touches (closed boxes), down to options.min_spacing; also splits leaves larger than
// max_spacing. The sources are distributed top-down: each node passes its children only the
// sources that touch them, so the tree is its own spatial index (cost ~ sources x depth +
// leaves). Existing splits are kept, so a tree can be refined again by new sources.
Index refine_to_metric(SplitTree& tree, std::span<const MetricSource> sources,
                       const SplitTreeOptions& options);

// Enforces the required constraints (aspect-ratio limit, at most two neighbours per face) and the
// desired ones selected in options (corner, anisotropic and cross-cell gradation) by splitting
// the larger voxel, until check_split_tree finds nothing. Returns the number of splits. A split
// re-queues its new leaves and its twelve neighbours; checks that no split can have changed are
// skipped and new leaves inherit most neighbour places from their parent (split_tree.cpp), so
// the tree is the one of re-checking all of them at a fraction of the point-location searches.
Index enforce_constraints(SplitTree& tree, const SplitTreeOptions& options,
                          int* rounds = nullptr);

// Both, with timings and statistics.
SplitTree build_split_tree(const Box& domain, std::span<const MetricSource> sources,
                           const SplitTreeOptions& options, SplitTreeStats* stats = nullptr);
SplitTreeStats tree_stats(const SplitTree& tree);

enum class TreeViolationKind {
  structure,        // parent / child indices, levels or corners inconsistent
  aspect_ratio,     // a leaf beyond the aspect-ratio limit
  face_neighbours,  // more than two leaves across one face
  anisotropic_gradation,
  corner_gradation,
  cross_cell_gradation,
  min_spacing,      // a leaf side below options.min_spacing / 2 (refinement overshot)
  metric,           // an edge longer than 1 in the metric of a source the leaf touches
};
std::string_view violation_name(TreeViolationKind k);

struct TreeViolation {
  TreeViolationKind kind;
  Index leaf = kNoNode;
  Index other = kNoNode;  // the neighbour leaf or source involved
  double value = 0.0;     // ratio or metric length
  std::string describe() const;
};

// The invariant checker tests call on a finished tree: structure, the required constraints and
// the desired ones selected in options, and that no leaf is smaller than min_spacing / 2. It
// counts face neighbours by a range search (which also gives the face places of Figure 4.8) and
// finds the diagonal places by its own descent, independently of the builder's search; the
// descents start at the smallest ancestor holding the query once the parent links are verified
// (the same leaves as from the root), else at the root. Leaves are checked on the OpenMP
// threads; the list is in leaf order for any thread count. Returns every violation found.
std::vector<TreeViolation> check_split_tree(const SplitTree& tree, const SplitTreeOptions& options);

// Metric conformity: every leaf's x-edge (w, 0) and y-edge (0, h) has metric length <= 1 + tol in
// every source whose extent the leaf touches, unless halving that edge would go below
// options.min_spacing. Sources are found through a bounding-volume tree (BoxTree).
std::vector<TreeViolation> check_metric_conformity(const SplitTree& tree,
                                                   std::span<const MetricSource> sources,
                                                   const SplitTreeOptions& options,
                                                   double tol = 1e-9);

}  // namespace hymesh
