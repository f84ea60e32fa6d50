#pragma once
// A static bounding-box tree over line segments, for "which segments could touch this one"
// queries (collision test vectors, front crossing checks, crossing-edge counts).
//
// Built once from a list of segments; items keep their input index, so callers attach their own
// data (owner, loop, node ids) in parallel arrays. Nodes live in one flat array with integer child
// indices; queries walk it with an explicit stack (no recursion, no allocation per query beyond a
// small fixed stack). The tree only prunes by boxes: the caller decides touching or crossing with
// the exact predicates of predicates.hpp.
#include <algorithm>
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "hymesh/box.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/vec2.hpp"

namespace hymesh {

struct Segment {
  Vec2 a;
  Vec2 b;
};

inline Box box_of(Segment s) { return box_of(s.a, s.b); }

class SegmentTree {
 public:
  SegmentTree() = default;
  explicit SegmentTree(std::span<const Segment> segments) { build(segments); }

  // Rebuilds the tree over `segments` (copied). O(n log n).
  void build(std::span<const Segment> segments);

  Index size() const { return static_cast<Index>(segments_.size()); }
  const Segment& segment(Index item) const { return segments_[item]; }

  // Calls visit(item) for every segment whose box overlaps `box`, in no particular order.
  // visit returns true to continue, false to stop; returns false when stopped early.
  template <class Visit>
  bool visit_overlapping(const Box& box, Visit&& visit) const {
    if (nodes_.empty()) return true;
    // Depth is bounded by ~2 log2(n / leaf size) for a median split; 128 covers any input.
    std::array<Index, 128> stack{};
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!overlaps(node.box, box)) continue;
      if (node.count > 0) {
        for (Index k = node.first; k < node.first + node.count; ++k)
          if (overlaps(item_boxes_[k], box) && !visit(items_[k])) return false;
      } else {
        stack[top++] = node.first;
        stack[top++] = node.first + 1;
      }
    }
    return true;
  }

  // The same for the box of segment s.
  template <class Visit>
  bool visit_near(Segment s, Visit&& visit) const {
    return visit_overlapping(box_of(s), std::forward<Visit>(visit));
  }

 private:
  // Inner node: count == 0, children at first and first + 1. Leaf: items [first, first + count).
  struct Node {
    Box box;
    Index first = 0;
    Index count = 0;
  };
  std::vector<Segment> segments_;
  std::vector<Index> items_;     // input indices, permuted into leaf order
  std::vector<Box> item_boxes_;  // boxes in leaf order
  std::vector<Node> nodes_;
};

}  // namespace hymesh
