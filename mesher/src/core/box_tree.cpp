#include "hymesh/box_tree.hpp"

#include <algorithm>

namespace hymesh {

namespace {
constexpr Index kLeafSize = 4;
}

BoxTree::BoxTree(std::span<const Box> boxes) : boxes_(boxes.begin(), boxes.end()) {
  const Index n = static_cast<Index>(boxes_.size());
  items_.resize(n);
  for (Index k = 0; k < n; ++k) items_[k] = k;
  if (n == 0) return;
  nodes_.reserve(2 * static_cast<std::size_t>(n / kLeafSize + 1));
  nodes_.push_back({});
  // Explicit stack of (node, first, count); children are allocated as pairs so that the
  // right child is always left + 1.
  struct Task { Index node, first, count; };
  std::vector<Task> tasks{{0, 0, n}};
  while (!tasks.empty()) {
    const Task t = tasks.back();
    tasks.pop_back();
    Box box;
    Box centres;
    for (Index k = t.first; k < t.first + t.count; ++k) {
      box.include(boxes_[items_[k]]);
      centres.include(boxes_[items_[k]].center());
    }
    nodes_[t.node].box = box;
    nodes_[t.node].first = t.first;
    nodes_[t.node].count = t.count;
    if (t.count <= kLeafSize) continue;
    const bool along_x = centres.width() >= centres.height();
    const Index half = t.count / 2;
    auto* begin = items_.data() + t.first;
    std::nth_element(begin, begin + half, begin + t.count, [&](Index a, Index b) {
      const Vec2 ca = boxes_[a].center(), cb = boxes_[b].center();
      return along_x ? ca.x < cb.x : ca.y < cb.y;
    });
    const Index left = static_cast<Index>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[t.node].left = left;
    tasks.push_back({left, t.first, half});
    tasks.push_back({left + 1, t.first + half, t.count - half});
  }
}

}  // namespace hymesh
