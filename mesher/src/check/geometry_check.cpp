#include "hymesh/geometry_check.hpp"

#include <cmath>
#include <fmt/format.h>
#include <utility>

#include "hymesh/box_tree.hpp"
#include "hymesh/error.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/predicates.hpp"

namespace hymesh {

namespace {

// Coordinates beyond this are refused: orient2d's products of coordinate differences overflow
// past about 1e154 (test_predicates_cgal.cpp), and a metric tensor 1/h^2 of a spacing near the
// geometry's size reaches the denormals there; 1e100 keeps both far inside double's range.
constexpr double kMaxCoordinate = 1e100;

int sign_of_difference(double a, double b) { return (a > b) - (a < b); }

// True when, at vertex b of a -> b -> c (collinear), c turns back onto the segment a -> b.
bool folds_back(Vec2 a, Vec2 b, Vec2 c) {
  return sign_of_difference(a.x, b.x) * sign_of_difference(c.x, b.x) > 0 ||
         sign_of_difference(a.y, b.y) * sign_of_difference(c.y, b.y) > 0;
}

void check_points(const Loop& loop) {
  const Index n = num_segments(loop);
  if (n < 3)
    throw InputError(loop.source.empty() ? loop.name : loop.source + ": " + loop.name,
                     fmt::format("a loop needs at least three points, this one has {}", n));
  for (Index i = 0; i < n; ++i) {
    const Vec2 p = loop.points[i];
    for (const auto& [name, v] : {std::pair{"x", p.x}, std::pair{"y", p.y}}) {
      if (!std::isfinite(v))
        throw InputError(point_location(loop, i),
                         fmt::format("{} = {} is not a finite number (the point is ({}, {}))", name, v, p.x, p.y));
      if (std::abs(v) > kMaxCoordinate)
        throw InputError(point_location(loop, i),
                         fmt::format("{} = {:g} lies beyond +-{:g}: the mesher's exact orientation tests and its "
                                     "metric tensors (1/h^2) lose their exactness and range in double precision "
                                     "out there; scale the geometry down (a [[body]]'s scale key)",
                                     name, v, kMaxCoordinate));
    }
  }
  for (Index i = 0; i < n; ++i)
    if (loop.points[i] == loop.points[(i + 1) % n])
      throw InputError(point_location(loop, i),
                       fmt::format("zero-length segment {}: point {} repeats point {} ({}, {})", i,
                                   (i + 1) % n, i, loop.points[i].x, loop.points[i].y));
}

}  // namespace

int loop_orientation(const Loop& loop) {
  const Index n = num_segments(loop);
  Index k = 0;
  for (Index i = 1; i < n; ++i) {
    const Vec2 p = loop.points[i], q = loop.points[k];
    if (p.x < q.x || (p.x == q.x && p.y < q.y)) k = i;
  }
  return orient2d(loop.points[(k + n - 1) % n], loop.points[k], loop.points[(k + 1) % n]);
}

bool point_in_loop(const Loop& loop, Vec2 p) {
  const Index n = num_segments(loop);
  bool inside = false;
  for (Index i = 0; i < n; ++i) {
    const Vec2 a = loop.points[i], b = loop.points[(i + 1) % n];
    if ((a.y > p.y) != (b.y > p.y)) {
      // The edge straddles the horizontal line through p; it is right of p when p is on the
      // left of the upward-directed edge.
      const int o = b.y > a.y ? orient2d(a, b, p) : orient2d(b, a, p);
      if (o > 0) inside = !inside;
    }
  }
  return inside;
}

GeometryReport validate_geometry(Geometry& geometry) {
  GeometryReport report;
  Index outer = -1;
  // The bodies' points first: an outer boundary placed around the bodies (a circle so many
  // chords out) inherits their coordinates' trouble, and the message should name its cause.
  for (const Loop& loop : geometry.loops)
    if (!loop.is_outer) check_points(loop);
  for (std::size_t l = 0; l < geometry.loops.size(); ++l) {
    Loop& loop = geometry.loops[l];
    if (loop.is_outer) check_points(loop);
    if (loop.segment_marker.size() != loop.points.size())
      loop.segment_marker.resize(loop.points.size(), kNoMarker);
    if (loop.is_outer) {
      if (outer >= 0)
        throw InputError(loop.name, fmt::format("a second outer boundary (the first is {})",
                                                geometry.loops[outer].name));
      outer = static_cast<Index>(l);
    }
    report.segments += num_segments(loop);
  }
  report.loops = static_cast<Index>(geometry.loops.size());

  // Every segment with its bounding box; candidates for touching come from the box tree.
  struct SegRef { Index loop, seg; };
  std::vector<SegRef> refs;
  std::vector<Box> boxes;
  refs.reserve(report.segments);
  boxes.reserve(report.segments);
  for (std::size_t l = 0; l < geometry.loops.size(); ++l) {
    const Loop& loop = geometry.loops[l];
    const Index n = num_segments(loop);
    for (Index i = 0; i < n; ++i) {
      refs.push_back({static_cast<Index>(l), i});
      boxes.push_back(box_of(loop.points[i], loop.points[(i + 1) % n]));
    }
  }
  // Consecutive segments share their middle point; they self-intersect only by folding back.
  for (const Loop& loop : geometry.loops) {
    const Index n = num_segments(loop);
    for (Index i = 0; i < n; ++i) {
      const Vec2 a = loop.points[(i + n - 1) % n], b = loop.points[i], c = loop.points[(i + 1) % n];
      if (orient2d(a, b, c) == 0 && folds_back(a, b, c))
        throw InputError(point_location(loop, i),
                         fmt::format("self-intersecting loop: segment {} folds back onto segment {}",
                                     i, (i + n - 1) % n));
    }
  }
  const BoxTree tree(boxes);
  for (std::size_t s = 0; s < refs.size(); ++s) {
    const Loop& la = geometry.loops[refs[s].loop];
    const Index na = num_segments(la), i = refs[s].seg;
    const Vec2 p0 = la.points[i], p1 = la.points[(i + 1) % na];
    tree.query(boxes[s], [&](Index t) {
      if (static_cast<std::size_t>(t) <= s) return;
      const Loop& lb = geometry.loops[refs[t].loop];
      const Index nb = num_segments(lb), j = refs[t].seg;
      if (refs[t].loop == refs[s].loop && ((j + 1) % nb == i || (i + 1) % na == j)) return;
      const Vec2 q0 = lb.points[j], q1 = lb.points[(j + 1) % nb];
      if (!segments_intersect(p0, p1, q0, q1)) return;
      if (refs[t].loop == refs[s].loop)
        throw InputError(point_location(la, i),
                         fmt::format("self-intersecting loop: segment {} touches segment {}", i, j));
      throw InputError(point_location(la, i),
                       fmt::format("loops cross: segment {} of {} touches segment {} of {} ({})", i,
                                   la.name, j, lb.name, point_location(lb, j)));
    });
  }

  for (std::size_t l = 0; l < geometry.loops.size(); ++l) {
    Loop& loop = geometry.loops[l];
    const int o = loop_orientation(loop);
    const int want = loop.is_outer ? +1 : -1;
    if (o != want) {
      reverse_loop(loop);
      report.notes.push_back(fmt::format(
          "{} ran {}; reversed so that the domain is on its left", loop.name,
          o > 0 ? "counter-clockwise" : "clockwise"));
    }
  }
  // No loops touch, so one point of a body decides where the whole body lies.
  for (std::size_t l = 0; l < geometry.loops.size(); ++l) {
    const Loop& body = geometry.loops[l];
    if (body.is_outer) continue;
    const Vec2 p = body.points[0];
    if (outer >= 0 && !point_in_loop(geometry.loops[outer], p))
      throw InputError(point_location(body, 0),
                       fmt::format("{} lies outside the outer boundary ({})", body.name,
                                   geometry.loops[outer].name));
    for (std::size_t m = 0; m < geometry.loops.size(); ++m) {
      const Loop& other = geometry.loops[m];
      if (m == l || other.is_outer) continue;
      if (!overlaps(bounding_box(other), box_of(p, p))) continue;
      if (point_in_loop(other, p))
        throw InputError(point_location(body, 0),
                         fmt::format("{} lies inside {}", body.name, other.name));
    }
  }
  return report;
}

}  // namespace hymesh
