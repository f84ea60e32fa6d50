#include "hymesh/predicates.hpp"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>

namespace hymesh {
namespace {

// Error-free transformations: a + b = s + e exactly, a * b = p + e exactly.
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}
inline void two_product(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

// Sign of the exact sum of the terms. Each pass of two-sum moves the rounding errors down the
// array without changing the exact sum; when a pass changes nothing the array is a
// non-overlapping expansion whose sign is the sign of its last (largest) non-zero entry.
template <std::size_t N>
int sign_of_exact_sum(std::array<double, N> t) {
  std::sort(t.begin(), t.end(), [](double a, double b) { return std::fabs(a) < std::fabs(b); });
  for (int pass = 0; pass < 64; ++pass) {
    bool changed = false;
    for (std::size_t i = 0; i + 1 < N; ++i) {
      double s, e;
      two_sum(t[i], t[i + 1], s, e);
      if (s != t[i + 1] || e != t[i]) changed = true;
      t[i] = e;
      t[i + 1] = s;
    }
    if (!changed) break;
  }
  for (std::size_t i = N; i-- > 0;)
    if (t[i] != 0.0) return t[i] > 0.0 ? 1 : -1;
  return 0;
}

}  // namespace

int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  const double detleft = (a.x - c.x) * (b.y - c.y);
  const double detright = (a.y - c.y) * (b.x - c.x);
  const double det = detleft - detright;
  // Forward error bound of the floating-point determinant (Shewchuk 1997, ccwerrboundA).
  const double eps = DBL_EPSILON / 2.0;
  const double bound = (3.0 + 16.0 * eps) * eps * (std::fabs(detleft) + std::fabs(detright));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  if (!std::isfinite(det)) return 0;

  // Exact: det = ax*by - ax*cy - cx*by - ay*bx + ay*cx + cy*bx (the cx*cy terms cancel), each
  // product split into its rounded value and its exact error.
  std::array<double, 12> terms{};
  const std::array<std::array<double, 3>, 6> products = {{{a.x, b.y, 1.0},
                                                         {a.x, c.y, -1.0},
                                                         {c.x, b.y, -1.0},
                                                         {a.y, b.x, -1.0},
                                                         {a.y, c.x, 1.0},
                                                         {c.y, b.x, 1.0}}};
  for (std::size_t k = 0; k < products.size(); ++k) {
    double p, e;
    two_product(products[k][0], products[k][1], p, e);
    terms[2 * k] = products[k][2] * p;
    terms[2 * k + 1] = products[k][2] * e;
  }
  return sign_of_exact_sum(terms);
}

namespace {
// For collinear p, q, r: is r within the bounding box of segment pq?
bool on_segment_box(Vec2 p, Vec2 q, Vec2 r) {
  return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
         r.y <= std::max(p.y, q.y);
}
}  // namespace

bool segments_intersect(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  const int o1 = orient2d(p0, p1, q0);
  const int o2 = orient2d(p0, p1, q1);
  const int o3 = orient2d(q0, q1, p0);
  const int o4 = orient2d(q0, q1, p1);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && on_segment_box(p0, p1, q0)) return true;
  if (o2 == 0 && on_segment_box(p0, p1, q1)) return true;
  if (o3 == 0 && on_segment_box(q0, q1, p0)) return true;
  if (o4 == 0 && on_segment_box(q0, q1, p1)) return true;
  return false;
}

bool segments_cross_properly(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  return orient2d(p0, p1, q0) * orient2d(p0, p1, q1) < 0 &&
         orient2d(q0, q1, p0) * orient2d(q0, q1, p1) < 0;
}

}  // namespace hymesh
