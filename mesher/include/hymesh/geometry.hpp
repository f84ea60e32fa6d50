#pragma once
// Closed geometry loops, the mesher's input.
//
// Orientation convention (thesis Figure 3.1): the computational domain lies to the LEFT of every
// segment. The outer boundary therefore runs counter-clockwise and each body clockwise. Readers
// accept body loops in either orientation and reverse them into this convention.
//
// Segment i of a loop runs points[i] -> points[(i + 1) % n]; the closing segment is implied, and a
// repeated first point at the end of a file is a closure marker, not a segment.
#include <string>
#include <vector>

#include "hymesh/box.hpp"
#include "hymesh/vec2.hpp"

namespace hymesh {

struct Loop {
  std::string name;              // for messages: "body 'main'", "outer"
  std::vector<Vec2> points;
  std::vector<int> segment_marker;  // marker id per segment, indices into Geometry::markers
  bool is_outer = false;
  double first_height = 0.0;     // viscous first-layer height h0 for bodies (0: no layers)
  double growth = 0.2;           // viscous growth rate r of equation 5.1, h = h0 (1 + r)^n
  // Per point (empty: 1 everywhere): the stack at point i has first height first_height * f,
  // rate growth * f and at most max_layers / f layers, f = layer_scale[i] (in (0, 1] in use): the
  // stack of uniform level 1 / f. An adapted wall split
  // into m pieces takes f = 1 / m there, as a uniform level does everywhere, so that its stacks
  // keep the height and the normal spacing per wall distance grows finer with the wall
  // (adapt/surface_spacing.hpp).
  std::vector<double> layer_scale;
  // Per point (empty: 1 everywhere): a factor g of the first height alone, growth and layer cap
  // unchanged (on top of layer_scale: first height first_height * f * g). The adaptation loop
  // raises it where the solution's metric asks for a coarser wall-normal spacing than the case's
  // first height (adapt/surface_spacing.hpp), so that the stack reaches unit aspect ratio in
  // fewer layers there.
  std::vector<double> first_height_scale;
  // Where the points came from, for messages: the file (empty when generated in code) and the
  // file line of each point (empty, or one per point).
  std::string source;
  std::vector<long> source_line;
  bool reversed = false;         // validate_geometry reversed the loop into the convention
};

struct Geometry {
  std::vector<Loop> loops;           // outer boundary first, then bodies
  std::vector<std::string> markers;  // boundary names (wall, farfield, inflow, ...)

  int marker_id(const std::string& name) {
    for (std::size_t k = 0; k < markers.size(); ++k)
      if (markers[k] == name) return static_cast<int>(k);
    markers.push_back(name);
    return static_cast<int>(markers.size()) - 1;
  }
};

// Number of segments of a loop (equal to its number of points: the closing segment is implied).
inline Index num_segments(const Loop& loop) { return static_cast<Index>(loop.points.size()); }
// Axis-aligned bounding box of a loop, and of every loop of a geometry.
Box bounding_box(const Loop& loop);
Box bounding_box(const Geometry& geometry);
// "file:line: body 'main' point 12" (or without file:line for generated loops): the `where` of
// an InputError about point i of the loop, also used for segment i (which starts at point i).
std::string point_location(const Loop& loop, Index i);
// Reverses the loop's direction, keeping each segment's marker on the same piece of boundary.
void reverse_loop(Loop& loop);

}  // namespace hymesh
