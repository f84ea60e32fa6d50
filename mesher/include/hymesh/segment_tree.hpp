#pragma once
// Segments in the mesher's spatial index (BoxTree over their boxes), for "which segments could
// touch this one" queries (collision test vectors, front crossing checks, crossing-edge counts).
//
// Built once from a list of segments; items keep their input index, so callers attach their own
// data (owner, loop, node ids) in parallel arrays. The tree only prunes by boxes: the caller
// decides touching or crossing with the exact predicates of predicates.hpp.
#include <algorithm>
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "hymesh/box.hpp"
#include "hymesh/box_tree.hpp"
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

  // Calls visit(item) for every segment whose box overlaps `box`, in BoxTree's order. visit
  // returns true to continue, false to stop; returns false when stopped early.
  template <class Visit>
  bool visit_overlapping(const Box& box, Visit&& visit) const {
    return tree_.visit_overlapping(box, std::forward<Visit>(visit));
  }

  // The same for the box of segment s.
  template <class Visit>
  bool visit_near(Segment s, Visit&& visit) const {
    return tree_.visit_overlapping(box_of(s), std::forward<Visit>(visit));
  }

 private:
  std::vector<Segment> segments_;
  BoxTree tree_;
};

}  // namespace hymesh
