#pragma once
// Meshes built in code for the solver's tests and cases: structured grids written as flat
// Mesh arrays, every cell counter-clockwise and every boundary edge marked.
//
//   rectangle_quads       nx x ny uniform quads; markers per side
//   rectangle_triangles   the same quads split along one of the two diagonals, or alternating
//   ogrid                 an O-grid around a closed airfoil loop out to a circle of radius R
//   ramp_channel          a supersonic channel whose floor rises into a compression ramp
//   naca0012_loop         NACA 0012 surface points from the analytic thickness formula
#include <array>
#include <span>
#include <string>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh {

struct RectangleGrid {
  Vec2 lo{0.0, 0.0};
  Vec2 hi{1.0, 1.0};
  int nx = 8;
  int ny = 8;
  // Marker names of the sides: bottom (y = lo.y), right, top, left.
  std::array<std::string, 4> markers{"bottom", "right", "top", "left"};
};

// Cells are numbered row by row (x fastest); node (i, j) is j * (nx + 1) + i.
Mesh rectangle_quads(const RectangleGrid& grid);

enum class Diagonal { rising, falling, alternating };
// Quad (i, j) becomes two triangles split along its rising (lower-left to upper-right) or
// falling diagonal; `alternating` flips the diagonal in a checkerboard (a "union jack"-free,
// direction-balanced pattern).
Mesh rectangle_triangles(const RectangleGrid& grid, Diagonal diagonal);

struct OgridOptions {
  int radial_cells = 64;           // cells from the wall to the far field
  double farfield_radius = 100.0;  // circle about `center`
  Vec2 center{0.5, 0.0};
  // First cell height at the wall as a fraction of the smallest wall spacing (the trailing
  // edge's with cosine points: cells there about square); the radial spacing then grows
  // geometrically to reach the far field.
  double wall_aspect = 1.0;
  // Distance over which the grid lines turn from the wall normal to the ray toward the far
  // field point (chords).
  double blend_distance = 1.0;
  std::string wall_marker = "airfoil";
  std::string farfield_marker = "farfield";
};

// `loop`: the closed airfoil, counter-clockwise around the body, last point not repeating the
// first. Its points are the wall nodes exactly. Far-field points are evenly spaced in angle by
// loop index (point 0, the trailing edge, at angle 0). Throws InputError if a cell comes out inverted.
Mesh ogrid(std::span<const Vec2> loop, const OgridOptions& opt);

// NACA 0012 from the thickness formula with cosine spacing, `per_side` intervals on each
// surface, counter-clockwise from the trailing edge over the upper surface. sharp = false: the
// standard coefficient -0.1015 (blunt base, both base corners included, the base closing the
// loop); sharp = true: the NASA TMR closed-trailing-edge definition (one trailing-edge point).
std::vector<Vec2> naca0012_loop(int per_side, bool sharp);

struct RampChannelOptions {
  double ramp_angle_deg = 30.0;
  double ramp_start = 0.5;   // x of the ramp corner (the floor is flat before it)
  double length = 1.5;       // x of the outflow plane
  double height = 1.6;       // y of the upper boundary
  int nx = 96;               // cells along x (the corner is put on a grid line)
  int ny = 96;               // cells across
  bool triangles = false;    // split every quad along its rising diagonal
  std::array<std::string, 4> markers{"wall", "outflow", "top", "inflow"};  // bottom, right, top, left
};
Mesh ramp_channel(const RampChannelOptions& opt);

}  // namespace hymesh
