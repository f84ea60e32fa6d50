#pragma once
// 64-bit keys of mesh edges for hash sets and maps: the directed edge a -> b, or the edge between
// a and b either way.
#include <algorithm>
#include <cstdint>

#include "hymesh/index.hpp"

namespace hymesh::detail {

inline std::uint64_t directed_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

inline std::uint64_t undirected_key(Index a, Index b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(hi) << 32) | lo;
}

}  // namespace hymesh::detail
