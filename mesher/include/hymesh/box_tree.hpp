#pragma once
// The mesher's one spatial index: a static bounding-volume hierarchy over boxes, "which items'
// boxes touch this box" in O(log n + k). Built once by median splits along the longer side of the
// box centres (n log n), with the item boxes stored in leaf order so that a query streams through
// contiguous memory. Used for metric sources (the conformity checker), geometry segments
// (validation) and, through SegmentTree, every segment search.
#include <array>
#include <span>
#include <vector>

#include "hymesh/box.hpp"

namespace hymesh {

class BoxTree {
public:
  BoxTree() = default;
  explicit BoxTree(std::span<const Box> boxes) { build(boxes); }

  // Rebuilds the tree over `boxes`; items are their indices. O(n log n).
  void build(std::span<const Box> boxes);

  Index size() const { return static_cast<Index>(items_.size()); }

  // Calls visit(item) for every item whose (closed) box overlaps the closed box `box`, in a fixed
  // order (the same for the same input). visit returns true to continue, false to stop; returns
  // false when stopped early.
  template <class Visit>
  bool visit_overlapping(const Box& box, Visit&& visit) const {
    if (nodes_.empty()) return true;
    // Depth is bounded by ~2 log2(n / leaf size) for a median split; 128 covers any input. Not
    // zeroed: clearing it cost more than a small query.
    std::array<Index, 128> stack;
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

  // Calls visit(item) for every item whose box overlaps `query`, in the same order.
  template <class Visit>
  void query(const Box& query, Visit&& visit) const {
    visit_overlapping(query, [&](Index item) {
      visit(item);
      return true;
    });
  }

private:
  // Inner node: count == 0, children at first and first + 1. Leaf: items [first, first + count).
  struct Node {
    Box box;
    Index first = 0;
    Index count = 0;
  };
  std::vector<Index> items_;     // input indices, permuted into leaf order
  std::vector<Box> item_boxes_;  // boxes in leaf order
  std::vector<Node> nodes_;
};

}  // namespace hymesh
