#pragma once
// Exact-position keys for merging nodes that several mesh parts share (stitch fronts, assembly).
#include <cstdint>
#include <cstring>

#include "hymesh/vec2.hpp"

namespace hymesh::detail {

// Hash of the bit patterns of a coordinate pair, with -0 folded onto +0 so that equal values hash
// equally. Collisions are resolved by the caller comparing positions exactly.
inline std::uint64_t position_hash(Vec2 p) {
  auto bits = [](double v) {
    if (v == 0.0) v = 0.0;
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
  };
  const std::uint64_t hx = bits(p.x), hy = bits(p.y);
  return hx ^ (hy + 0x9e3779b97f4a7c15ULL + (hx << 6) + (hx >> 2));
}

// The splitmix64 finaliser: spreads a key's bits over the low bits that a power-of-two hash
// table's mask keeps (open-addressing tables in assembly and the background mesh).
inline std::uint64_t mix_bits(std::uint64_t h) {
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}

}  // namespace hymesh::detail
