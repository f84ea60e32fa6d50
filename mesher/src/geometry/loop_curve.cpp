#include "hymesh/loop_curve.hpp"

#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "hymesh/error.hpp"

namespace hymesh {

namespace {

std::size_t next(std::size_t i, std::size_t n) { return i + 1 == n ? 0 : i + 1; }
std::size_t prev(std::size_t i, std::size_t n) { return i == 0 ? n - 1 : i - 1; }

// The unit tangent at vertex i along Bessel's direction (the parabola through i - 1, i, i + 1 in
// chord length). Unit, not the parabola's own speed (cos of half the turn): on a sampled circle
// that halves the curve's error (x^4 / 8 against 3 x^4 / 8 of the radius, x half the turn).
Vec2 bessel_tangent(std::span<const Vec2> p, std::size_t i) {
  const std::size_t n = p.size();
  const Vec2 a = p[i] - p[prev(i, n)], b = p[next(i, n)] - p[i];
  const double da = norm(a), db = norm(b);
  return normalized((db / (da + db)) * (a / da) + (da / (da + db)) * (b / db));
}

}  // namespace

std::vector<double> loop_turning_deg(std::span<const Vec2> points) {
  const std::size_t n = points.size();
  std::vector<double> turn(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = points[i] - points[prev(i, n)], b = points[next(i, n)] - points[i];
    turn[i] = std::abs(std::atan2(cross(a, b), dot(a, b))) * (180.0 / std::numbers::pi);
  }
  return turn;
}

std::vector<char> loop_corners(std::span<const Vec2> points, double corner_deg) {
  if (!(corner_deg > 0.0 && corner_deg < 180.0))
    throw InputError("loop curve", fmt::format("corner angle must be in (0, 180) degrees, got {}", corner_deg));
  const std::vector<double> turn = loop_turning_deg(points);
  std::vector<char> corner(turn.size(), 0);
  for (std::size_t i = 0; i < turn.size(); ++i) corner[i] = turn[i] > corner_deg ? 1 : 0;
  return corner;
}

Vec2 loop_curve_point(std::span<const Vec2> p, std::span<const char> corners, std::size_t i, double s) {
  const std::size_t n = p.size(), j = next(i, n);
  const Vec2 a = p[i], b = p[j], chord = b - a;
  const double d = norm(chord);
  const bool ca = corners[i] != 0, cb = corners[j] != 0;
  if (ca && cb) return a + s * chord;
  Vec2 ma = ca ? Vec2{} : bessel_tangent(p, i);
  Vec2 mb = cb ? Vec2{} : bessel_tangent(p, j);
  if (ca) ma = normalized(2.0 * chord / d - mb);
  if (cb) mb = normalized(2.0 * chord / d - ma);
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * a + (s3 - 2 * s2 + s) * d * ma + (-2 * s3 + 3 * s2) * b + (s3 - s2) * d * mb;
}

std::vector<Vec2> split_loop_on_curve(std::span<const Vec2> points, std::span<const Index> pieces, double corner_deg) {
  const std::size_t n = points.size();
  if (n < 3) throw InputError("loop curve", fmt::format("a closed loop needs 3 points or more, got {}", n));
  if (pieces.size() != n)
    throw InputError("loop curve", fmt::format("{} segment counts for a loop of {} segments", pieces.size(), n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!(norm(points[next(i, n)] - points[i]) > 0.0))
      throw InputError("loop curve", fmt::format("segment {} has zero length", i));
    if (pieces[i] < 1) throw InputError("loop curve", fmt::format("segment {} split into {} pieces", i, pieces[i]));
  }
  const std::vector<char> corners = loop_corners(points, corner_deg);
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(points[i]);
    for (Index k = 1; k < pieces[i]; ++k)
      out.push_back(loop_curve_point(points, corners, i, static_cast<double>(k) / static_cast<double>(pieces[i])));
  }
  return out;
}

}  // namespace hymesh
