#include "hymesh/box_tree.hpp"

#include <algorithm>

namespace hymesh {

namespace {
constexpr Index kLeafSize = 4;
}

void BoxTree::build(std::span<const Box> boxes) {
  const Index n = static_cast<Index>(boxes.size());
  nodes_.clear();
  items_.clear();
  item_boxes_.clear();
  if (n == 0) return;
  nodes_.reserve(2 * static_cast<std::size_t>(n / kLeafSize + 1));

  // One record per item, partitioned in place: every pass over a node's range streams through
  // contiguous memory instead of gathering boxes and centres through an index array.
  struct Entry {
    Box box;
    Vec2 centre;
    Index item;
  };
  std::vector<Entry> entries(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) entries[i] = {boxes[i], boxes[i].center(), i};

  // Top-down median split on the longer side of the centres' box: balanced depth whatever the
  // distribution (airfoil points cluster at leading and trailing edges). The centres' box is
  // taken exactly per node (a parent's box cut at the median keeps the full extent across the
  // cut and picks poor axes on clustered input such as rod arrays); the node boxes are made
  // bottom-up afterwards.
  struct Work {
    Index node, begin, end;
  };
  std::vector<Work> work;
  nodes_.push_back({});
  work.push_back({0, 0, n});
  while (!work.empty()) {
    const Work w = work.back();
    work.pop_back();
    if (w.end - w.begin <= kLeafSize) {
      nodes_[w.node].first = w.begin;
      nodes_[w.node].count = w.end - w.begin;
      continue;
    }
    Box centres;
    for (Index k = w.begin; k < w.end; ++k) centres.include(entries[k].centre);
    const bool split_x = centres.hi.x - centres.lo.x >= centres.hi.y - centres.lo.y;
    const Index mid = w.begin + (w.end - w.begin) / 2;
    const auto first = entries.begin() + w.begin;
    const auto median = entries.begin() + mid;
    const auto last = entries.begin() + w.end;
    if (split_x)
      std::nth_element(first, median, last,
                       [](const Entry& a, const Entry& b) { return a.centre.x < b.centre.x; });
    else
      std::nth_element(first, median, last,
                       [](const Entry& a, const Entry& b) { return a.centre.y < b.centre.y; });
    const Index child = static_cast<Index>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[w.node].first = child;
    nodes_[w.node].count = 0;
    work.push_back({child, w.begin, mid});
    work.push_back({child + 1, mid, w.end});
  }
  // Children always come after their parent in nodes_.
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& node = nodes_[i];
    Box box;
    if (node.count > 0) {
      for (Index k = node.first; k < node.first + node.count; ++k) box.include(entries[k].box);
    } else {
      box = nodes_[node.first].box;
      box.include(nodes_[node.first + 1].box);
    }
    node.box = box;
  }
  items_.resize(static_cast<std::size_t>(n));
  item_boxes_.resize(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) {
    items_[k] = entries[k].item;
    item_boxes_[k] = entries[k].box;
  }
}

}  // namespace hymesh
