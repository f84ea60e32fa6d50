#include "hymesh/segment_tree.hpp"

namespace hymesh {

void SegmentTree::build(std::span<const Segment> segments) {
  segments_.assign(segments.begin(), segments.end());
  std::vector<Box> boxes;
  boxes.reserve(segments_.size());
  for (const Segment& s : segments_) boxes.push_back(box_of(s));
  tree_.build(boxes);
}

}  // namespace hymesh
