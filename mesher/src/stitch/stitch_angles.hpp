#pragma once
// Triangle angles for the stitch's refinement: the smallest angle of a triangle, an apex angle,
// and a comparison of angles with a fixed bar that mostly avoids atan2.
// Included by stitch_cdt.cpp only, the one translation unit that compiles CGAL
// (mesher/CMakeLists.txt): the pieces live in their own files, the compile stays one.
#include <algorithm>
#include <cmath>

#include "hymesh/vec2.hpp"

namespace hymesh::detail {
namespace {

// The angle at o of the triangle o-p-q is atan2(sine, cosine) of these (both scaled by |op| |oq|).
struct ScaledAngle {
  double sine, cosine;
};
inline ScaledAngle scaled_angle(Vec2 o, Vec2 p, Vec2 q) {
  return {std::abs(cross(p - o, q - o)), dot(p - o, q - o)};
}

double min_angle(Vec2 a, Vec2 b, Vec2 c) {
  auto angle = [](Vec2 o, Vec2 p, Vec2 q) {
    const ScaledAngle s = scaled_angle(o, p, q);
    return std::atan2(s.sine, s.cosine);
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Compares angles with a fixed bar as min_angle and atan2 would, mostly without atan2: the
// smoothing compares the fans of some 10^6 candidate points per stitch of an adapted mesh with
// the best so far and keeps the value of few. sine * cos(bar) - cosine * sin(bar) is the sine
// of angle - bar scaled by |op| |oq|; with the angle in [0, pi] and the bar in (0, 3) the
// difference lies in (-pi, pi), so its sign is the sign of angle - bar. It decides where it is
// clear by far more than its own rounding and atan2's (some 1e-15 against the 1e-9 asked);
// elsewhere atan2 does, so every decision, ties included, is the one the computed angle gives.
class AngleBar {
 public:
  explicit AngleBar(double bar)
      : bar_(bar), cos_(std::cos(bar)), sin_(std::sin(bar)), filter_(bar > 0.0 && bar < 3.0) {}

  // atan2(s.sine, s.cosine) < bar, or <= bar when or_equal.
  bool below(ScaledAngle s, bool or_equal) const {
    if (filter_) {
      const double d = s.sine * cos_ - s.cosine * sin_;
      const double tol = 1e-9 * (s.sine + std::abs(s.cosine));
      if (d < -tol) return true;
      if (d > tol) return false;
    }
    const double angle = std::atan2(s.sine, s.cosine);
    return or_equal ? angle <= bar_ : angle < bar_;
  }
  // min_angle(a, b, c) < bar, or <= bar when or_equal.
  bool min_angle_below(Vec2 a, Vec2 b, Vec2 c, bool or_equal) const {
    return below(scaled_angle(a, b, c), or_equal) || below(scaled_angle(b, c, a), or_equal) ||
           below(scaled_angle(c, a, b), or_equal);
  }

 private:
  double bar_, cos_, sin_;
  bool filter_;
};

double apex_angle(Vec2 x, Vec2 a, Vec2 b) {
  return std::atan2(std::abs(cross(a - x, b - x)), dot(a - x, b - x));
}

}  // namespace
}  // namespace hymesh::detail
