#pragma once
// Quadrature over mesh cells of any polygon shape.
//
// A cell with nodes v0..v(n-1) is split into the n triangles (c, v_i, v_(i+1)) around its area
// centroid c, and a symmetric triangle rule is applied on each. The triangle areas are signed, so
// the sum is the exact integral of a polynomial over the polygon even where a piece folds over
// (a non-star-shaped cell): the pieces' signed areas add up to the polygon's, point for point.
//
// Triangle rules (barycentric points, weights summing to one), all with positive weights and
// points inside the triangle:
//   degree 1: centroid;  degree 2: 3 points;  degree 4: 6 points;  degree 5: 7 points
//   (the classical Strang-Fix / Dunavant symmetric rules). A request for degree d gets the
//   cheapest rule of degree >= d; degree 3 is served by the degree-4 rule.
#include <span>
#include <vector>

#include "hymesh/mesh.hpp"
#include "hymesh/vec2.hpp"

namespace hymesh {

struct TrianglePoint {
  double l0 = 0.0;  // barycentric coordinates (l0 + l1 + l2 = 1)
  double l1 = 0.0;
  double l2 = 0.0;
  double weight = 0.0;  // fraction of the triangle's area
};

struct QuadraturePoint {
  Vec2 point;
  double weight = 0.0;  // absolute: the weights of a cell sum to its area
};

// Highest degree available.
inline constexpr int kMaxTriangleDegree = 5;

// The triangle rule for `degree` (1..kMaxTriangleDegree); InputError otherwise.
std::span<const TrianglePoint> triangle_rule(int degree);

// Appends the quadrature points of triangle (a, b, c); weights carry its signed area.
void triangle_quadrature(Vec2 a, Vec2 b, Vec2 c, int degree, std::vector<QuadraturePoint>& out);

// Quadrature points of cell `c` (cleared first).
void cell_quadrature(const Mesh& mesh, Index c, int degree, std::vector<QuadraturePoint>& out);

}  // namespace hymesh
