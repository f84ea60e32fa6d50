#pragma once
// The mesher's one spatial index: "which items' boxes touch this box", over a static set of
// boxes. Boost.Geometry's R-tree, bulk-loaded by its packing constructor (STR-like, n log n) and
// queried through a callback that may stop the search. Used for metric sources (the conformity
// checker), geometry segments (validation) and, through SegmentTree, every segment search.
// A kept library rather than a tree of our own: Boost's took 1.3-1.4x less time than a
// median-split bounding-volume tree on the same builds and queries
// (tests/bench/baselines/spatial_index.json). Boost.Geometry stays inside box_tree.cpp.
#include <memory>
#include <type_traits>
#include <span>
#include <utility>

#include "hymesh/box.hpp"

namespace hymesh {

class BoxTree {
public:
  BoxTree();
  explicit BoxTree(std::span<const Box> boxes);
  ~BoxTree();
  BoxTree(BoxTree&&) noexcept;
  BoxTree& operator=(BoxTree&&) noexcept;

  // Rebuilds the tree over `boxes`; items are their indices. O(n log n).
  void build(std::span<const Box> boxes);

  Index size() const;

  // Calls visit(item) for every item whose (closed) box overlaps the closed box `box`, in a fixed
  // order (the same for the same input). visit returns true to continue, false to stop; returns
  // false when stopped early.
  template <class Visit>
  bool visit_overlapping(const Box& box, Visit&& visit) const {
    auto call = [](void* f, Index item) { return (*static_cast<std::remove_reference_t<Visit>*>(f))(item); };
    return visit_overlapping_impl(box, call, static_cast<void*>(&visit));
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
  bool visit_overlapping_impl(const Box& box, bool (*call)(void*, Index), void* visit) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hymesh
