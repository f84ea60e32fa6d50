#include "hymesh/cell_quadrature.hpp"

#include <fmt/core.h>

#include <array>

#include "hymesh/error.hpp"

namespace hymesh {

namespace {

constexpr std::array<TrianglePoint, 1> kDegree1{{{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 1.0}}};

constexpr std::array<TrianglePoint, 3> kDegree2{{
    {2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0, 1.0 / 3.0},
    {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0, 1.0 / 3.0},
    {1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0, 1.0 / 3.0},
}};

// Dunavant (IJNME 21, 1985), degree 4, two orbits of three points.
constexpr double kD4a = 0.44594849091596488632;
constexpr double kD4wa = 0.22338158967801146570;
constexpr double kD4b = 0.09157621350977074346;
constexpr double kD4wb = 0.10995174365532186764;
constexpr std::array<TrianglePoint, 6> kDegree4{{
    {1.0 - 2.0 * kD4a, kD4a, kD4a, kD4wa},
    {kD4a, 1.0 - 2.0 * kD4a, kD4a, kD4wa},
    {kD4a, kD4a, 1.0 - 2.0 * kD4a, kD4wa},
    {1.0 - 2.0 * kD4b, kD4b, kD4b, kD4wb},
    {kD4b, 1.0 - 2.0 * kD4b, kD4b, kD4wb},
    {kD4b, kD4b, 1.0 - 2.0 * kD4b, kD4wb},
}};

// Radon's 7-point rule of degree 5: the centroid and two orbits at (6 -+ sqrt 15) / 21 with
// weights (155 -+ sqrt 15) / 1200.
constexpr double kSqrt15 = 3.87298334620741688518;
constexpr double kD5a = (6.0 - kSqrt15) / 21.0;
constexpr double kD5wa = (155.0 - kSqrt15) / 1200.0;
constexpr double kD5b = (6.0 + kSqrt15) / 21.0;
constexpr double kD5wb = (155.0 + kSqrt15) / 1200.0;
constexpr std::array<TrianglePoint, 7> kDegree5{{
    {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 9.0 / 40.0},
    {1.0 - 2.0 * kD5a, kD5a, kD5a, kD5wa},
    {kD5a, 1.0 - 2.0 * kD5a, kD5a, kD5wa},
    {kD5a, kD5a, 1.0 - 2.0 * kD5a, kD5wa},
    {1.0 - 2.0 * kD5b, kD5b, kD5b, kD5wb},
    {kD5b, 1.0 - 2.0 * kD5b, kD5b, kD5wb},
    {kD5b, kD5b, 1.0 - 2.0 * kD5b, kD5wb},
}};

}  // namespace

std::span<const TrianglePoint> triangle_rule(int degree) {
  switch (degree) {
    case 1:
      return kDegree1;
    case 2:
      return kDegree2;
    case 3:
    case 4:
      return kDegree4;
    case 5:
      return kDegree5;
    default:
      throw InputError("quadrature",
                       fmt::format("no triangle rule of degree {} (available: 1 to {})", degree,
                                   kMaxTriangleDegree));
  }
}

void triangle_quadrature(Vec2 a, Vec2 b, Vec2 c, int degree, std::vector<QuadraturePoint>& out) {
  const double area = 0.5 * cross(b - a, c - a);
  for (const TrianglePoint& t : triangle_rule(degree)) {
    out.push_back({t.l0 * a + t.l1 * b + t.l2 * c, t.weight * area});
  }
}

void cell_quadrature(const Mesh& mesh, Index c, int degree, std::vector<QuadraturePoint>& out) {
  out.clear();
  const auto nodes = mesh.cell(c);
  const std::size_t n = nodes.size();
  if (n == 3) {  // a triangle needs no splitting
    triangle_quadrature(mesh.points[nodes[0]], mesh.points[nodes[1]], mesh.points[nodes[2]], degree,
                        out);
    return;
  }
  const Vec2 centre = cell_centroid(mesh, c);
  for (std::size_t i = 0; i < n; ++i) {
    triangle_quadrature(centre, mesh.points[nodes[i]], mesh.points[nodes[(i + 1) % n]], degree,
                        out);
  }
}

}  // namespace hymesh
