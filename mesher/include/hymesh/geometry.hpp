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

#include "hymesh/vec2.hpp"

namespace hymesh {

struct Loop {
  std::string name;              // for messages: "body 'main'", "outer"
  std::vector<Vec2> points;
  std::vector<int> segment_marker;  // marker id per segment, indices into Geometry::markers
  bool is_outer = false;
  double first_height = 0.0;     // viscous first-layer height h0 for bodies (0: no layers)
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

}  // namespace hymesh
