#pragma once
// Integer geometry of split-tree nodes in tree units, shared by the builder (split_tree.cpp) and
// the checker (check/split_tree_check.cpp), which must agree on it exactly.
#include <cstdint>
#include <span>

#include "hymesh/split_tree.hpp"

namespace hymesh::detail {

inline std::int64_t w_of(const SplitNode& n) { return std::int64_t{1} << (kTreeBits - n.lx); }
inline std::int64_t h_of(const SplitNode& n) { return std::int64_t{1} << (kTreeBits - n.ly); }

inline bool contains_units(const SplitNode& n, std::int64_t X, std::int64_t Y) {
  return X >= n.x0 && X < n.x0 + w_of(n) && Y >= n.y0 && Y < n.y0 + h_of(n);
}

// One step down toward (X, Y); kNoNode when the way is removed, or n itself for a leaf.
inline Index step_down(std::span<const SplitNode> nodes, Index n, std::int64_t X, std::int64_t Y) {
  const SplitNode& s = nodes[n];
  switch (s.split) {
    case SplitCode::none: return n;
    case SplitCode::x: return X >= s.x0 + w_of(s) / 2 ? s.child + 1 : s.child;
    case SplitCode::y: return Y >= s.y0 + h_of(s) / 2 ? s.child + 1 : s.child;
    case SplitCode::left_only:
    case SplitCode::right_only: {
      const bool upper = s.axis == 1 ? X >= s.x0 + w_of(s) / 2 : Y >= s.y0 + h_of(s) / 2;
      const bool kept_upper = s.split == SplitCode::right_only;
      if (upper != kept_upper) return kNoNode;
      return kept_upper ? s.child + 1 : s.child;
    }
    case SplitCode::childless: return kNoNode;
  }
  return kNoNode;
}

}  // namespace hymesh::detail
