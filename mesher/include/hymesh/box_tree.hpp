#pragma once
// A static bounding-volume hierarchy over boxes: "which items' boxes touch this box" in
// O(log n + k). Built once by median splits along the longer side (n log n); used for metric
// sources (the conformity checker) and geometry segments (validation).
#include <span>
#include <vector>

#include "hymesh/box.hpp"

namespace hymesh {

class BoxTree {
public:
  BoxTree() = default;
  explicit BoxTree(std::span<const Box> boxes);

  // Calls visit(item) for every item whose (closed) box overlaps the closed box `query`.
  template <class Visit>
  void query(const Box& query, Visit&& visit) const {
    if (nodes_.empty()) return;
    Index stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!overlaps(n.box, query)) continue;
      if (n.left < 0) {
        for (Index k = n.first; k < n.first + n.count; ++k)
          if (overlaps(boxes_[items_[k]], query)) visit(items_[k]);
        continue;
      }
      stack[top++] = n.left;
      stack[top++] = n.left + 1;
    }
  }

  Index size() const { return static_cast<Index>(items_.size()); }

private:
  struct Node {
    Box box;
    Index first = 0, count = 0;  // leaf: items_[first .. first + count)
    Index left = -1;             // inner node: children left and left + 1
  };
  std::vector<Box> boxes_;
  std::vector<Index> items_;
  std::vector<Node> nodes_;
};

}  // namespace hymesh
