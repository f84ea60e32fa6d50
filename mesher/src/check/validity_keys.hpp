#pragma once
// Edge keys and the radix sort shared by the validity checks (validity.cpp) and the crossing-edge
// search (crossing_edges.cpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hymesh/index.hpp"

namespace hymesh::detail {

// The edge between a and b either way, the lower node in the high bits: sorted keys list the
// edges by their lower node first.
inline std::uint64_t edge_key(Index a, Index b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

inline int bits_for(std::uint64_t max_value) {
  int b = 0;
  while (b < 64 && (max_value >> b) != 0) ++b;
  return b;
}

// Stable sort of items by key(item), whose set bits all lie below bit `bits`:
// least-significant-digit radix sort, 11 bits per pass (a comparison sort of the 4e6 edges of a
// 10^6-cell mesh costs several times more).
template <class T, class Key>
void radix_sort(std::vector<T>& items, int bits, Key&& key) {
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  std::vector<T> tmp(items.size());
  std::vector<std::size_t> start(kBuckets + 1);
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::fill(start.begin(), start.end(), 0);
    for (const T& t : items) ++start[((key(t) >> shift) & (kBuckets - 1)) + 1];
    for (std::size_t d = 0; d < kBuckets; ++d) start[d + 1] += start[d];
    for (const T& t : items) tmp[start[(key(t) >> shift) & (kBuckets - 1)]++] = t;
    items.swap(tmp);
  }
}

inline void radix_sort(std::vector<std::uint64_t>& keys, int bits) {
  radix_sort(keys, bits, [](std::uint64_t k) { return k; });
}

}  // namespace hymesh::detail
