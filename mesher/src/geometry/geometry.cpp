#include "hymesh/geometry.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace hymesh {

Box bounding_box(const Loop& loop) {
  Box b;
  for (const Vec2 p : loop.points) b.include(p);
  return b;
}

Box bounding_box(const Geometry& geometry) {
  Box b;
  for (const Loop& l : geometry.loops) b.include(bounding_box(l));
  return b;
}

std::string point_location(const Loop& loop, Index i) {
  const std::string what = fmt::format("{} point {}", loop.name, i);
  if (loop.source.empty()) return what;
  if (static_cast<std::size_t>(i) < loop.source_line.size())
    return fmt::format("{}:{}: {}", loop.source, loop.source_line[i], what);
  return fmt::format("{}: {}", loop.source, what);
}

void reverse_loop(Loop& loop) {
  const std::size_t n = loop.points.size();
  std::reverse(loop.points.begin(), loop.points.end());
  if (loop.source_line.size() == n) std::reverse(loop.source_line.begin(), loop.source_line.end());
  if (loop.layer_scale.size() == n) std::reverse(loop.layer_scale.begin(), loop.layer_scale.end());
  if (loop.first_height_scale.size() == n)
    std::reverse(loop.first_height_scale.begin(), loop.first_height_scale.end());
  if (loop.segment_marker.size() == n && n > 0) {
    // New segment k runs old point n-1-k -> n-2-k: old segment n-2-k, reversed.
    std::vector<int> m(n);
    for (std::size_t k = 0; k < n; ++k) m[k] = loop.segment_marker[(2 * n - 2 - k) % n];
    loop.segment_marker = std::move(m);
  }
  loop.reversed = !loop.reversed;
}

}  // namespace hymesh
