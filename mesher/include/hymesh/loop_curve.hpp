#pragma once
// A smooth curve through a closed polygon's vertices, for refining bodies whose polygon samples a
// smooth shape (an airfoil's .dat file). Split on the polygon, a refined wall keeps the polygon's
// corners: the vertices of a 256-segment NACA 0012 turn the wall by up to 8 degrees, and the
// entropy those corners make next to the wall did not fall from uniform level 1 to 4 of our
// hybrid meshes, where the O-grids (points on the analytic airfoil) lost 6-10x per level
// (docs/adaptation.md). Split on this curve, both the adapted and the uniformly
// refined walls converge to one smooth shape.
//
// The curve is a cubic Hermite spline in chord length, C1 between corners: at a smooth vertex
// the tangent has Bessel's direction (the derivative of the parabola through the vertex and its
// two neighbours) and unit length; a corner (the polygon turns by more than corner_deg there: a
// trailing edge, a blunt base's corners) is kept, and the segments beside it take a parabola's
// end tangent (along 2 chord / d - m_other, at unit length). A segment between two corners stays
// straight.
#include <span>
#include <vector>

#include "hymesh/mesh.hpp"
#include "hymesh/vec2.hpp"

namespace hymesh {

// The angle, in degrees from 0 to 180, by which the closed polygon turns at each vertex.
std::vector<double> loop_turning_deg(std::span<const Vec2> points);

// 1 where the closed polygon turns by more than corner_deg (0 < corner_deg < 180) at a vertex.
std::vector<char> loop_corners(std::span<const Vec2> points, double corner_deg);

// The point at parameter s in [0, 1] of segment i (points[i] to points[i + 1], the last one
// closing the loop) on the curve.
Vec2 loop_curve_point(std::span<const Vec2> points, std::span<const char> corners, std::size_t i, double s);

// Each segment i of a closed loop split into pieces[i] (>= 1) pieces of equal parameter on the
// curve, in loop order: the original vertices kept, the new points on the curve. InputError for
// fewer than 3 points, a zero-length segment or pieces that do not match.
std::vector<Vec2> split_loop_on_curve(std::span<const Vec2> points, std::span<const Index> pieces, double corner_deg);

}  // namespace hymesh
