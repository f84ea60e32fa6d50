#pragma once
// Exact cell averages for the adaptation tests.
#include "hymesh/mesh.hpp"

namespace hymesh::test {

// Exact cell average of f by a fan of triangles from the first node with the edge-midpoint rule,
// which integrates quadratics exactly (independent of the recovery's own covariance formula).
template <class F>
double cell_average_quadratic(const Mesh& m, Index c, F f) {
  const auto n = m.cell(c);
  const Vec2 p0 = m.points[n[0]];
  double area = 0.0, integral = 0.0;
  for (std::size_t k = 1; k + 1 < n.size(); ++k) {
    const Vec2 p1 = m.points[n[k]], p2 = m.points[n[k + 1]];
    const double a = 0.5 * cross(p1 - p0, p2 - p0);
    integral += a / 3.0 * (f(0.5 * (p0 + p1)) + f(0.5 * (p1 + p2)) + f(0.5 * (p2 + p0)));
    area += a;
  }
  return integral / area;
}

}  // namespace hymesh::test
