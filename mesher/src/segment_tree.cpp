#include "hymesh/segment_tree.hpp"

#include <algorithm>
#include <numeric>

namespace hymesh {

namespace {
constexpr Index kLeafSize = 4;
}

void SegmentTree::build(std::span<const Segment> segments) {
  segments_.assign(segments.begin(), segments.end());
  const Index n = static_cast<Index>(segments_.size());
  items_.resize(n);
  std::iota(items_.begin(), items_.end(), Index{0});
  std::vector<Box> boxes(n);
  std::vector<Vec2> centre(n);
  for (Index i = 0; i < n; ++i) {
    boxes[i] = box_of(segments_[i]);
    centre[i] = 0.5 * (boxes[i].lo + boxes[i].hi);
  }
  nodes_.clear();
  item_boxes_.clear();
  if (n == 0) return;
  nodes_.reserve(2 * static_cast<std::size_t>(n / kLeafSize + 1));

  // Top-down median split on the longer side of the centres' box: balanced depth whatever the
  // distribution (airfoil points cluster at leading and trailing edges).
  struct Work {
    Index node, begin, end;
  };
  std::vector<Work> work;
  struct Keyed {
    double key;
    Index item;
  };
  std::vector<Keyed> keyed;
  nodes_.push_back({});
  work.push_back({0, 0, n});
  while (!work.empty()) {
    const Work w = work.back();
    work.pop_back();
    Box box;
    Box centres;
    for (Index k = w.begin; k < w.end; ++k) {
      box.include(boxes[items_[k]]);
      const Vec2 c = centre[items_[k]];
      centres.include(c);
    }
    nodes_[w.node].box = box;
    if (w.end - w.begin <= kLeafSize) {
      nodes_[w.node].first = w.begin;
      nodes_[w.node].count = w.end - w.begin;
      continue;
    }
    const bool split_x = centres.hi.x - centres.lo.x >= centres.hi.y - centres.lo.y;
    const Index mid = w.begin + (w.end - w.begin) / 2;
    // Partition (key, item) pairs rather than items through an indirect comparison: the keys sit
    // next to each other in memory.
    keyed.resize(static_cast<std::size_t>(w.end - w.begin));
    for (Index k = w.begin; k < w.end; ++k) {
      const Vec2 c = centre[items_[k]];
      keyed[k - w.begin] = {split_x ? c.x : c.y, items_[k]};
    }
    std::nth_element(keyed.begin(), keyed.begin() + (mid - w.begin), keyed.end(),
                     [](const Keyed& a, const Keyed& b) { return a.key < b.key; });
    for (Index k = w.begin; k < w.end; ++k) items_[k] = keyed[k - w.begin].item;
    const Index child = static_cast<Index>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[w.node].first = child;
    nodes_[w.node].count = 0;
    work.push_back({child, w.begin, mid});
    work.push_back({child + 1, mid, w.end});
  }
  item_boxes_.resize(n);
  for (Index k = 0; k < n; ++k) item_boxes_[k] = boxes[items_[k]];
}

}  // namespace hymesh
