#pragma once
// Validation of the geometry before meshing (thesis chapter 3, "Requirements": closed,
// watertight loops with the domain on the left). Every decision about orientation, crossing and
// containment uses the exact predicates of predicates.hpp.
//
// Checks, in order; the first failure throws InputError whose `where` names file:line, loop and
// point or segment (segment i starts at point i):
//  - a loop with fewer than three points;
//  - a NaN or infinite coordinate;
//  - a zero-length segment (two consecutive equal points);
//  - more than one outer loop;
//  - a self-intersecting loop (two segments touching, or consecutive segments folding back);
//  - two loops crossing or touching each other;
//  - a body outside the outer boundary, or a body inside another body.
// Loops in the wrong orientation (outer clockwise, body counter-clockwise) are reversed into the
// convention and the report says so. Segment intersection candidates come from a bounding-volume
// tree over the segments, so 10^5 segments take well under a second.
#include <string>
#include <vector>

#include "hymesh/geometry.hpp"

namespace hymesh {

struct GeometryReport {
  std::vector<std::string> notes;  // e.g. "body 'main' was counter-clockwise: reversed"
  Index loops = 0;
  Index segments = 0;
};

GeometryReport validate_geometry(Geometry& geometry);

// +1 when the loop runs counter-clockwise, -1 clockwise (exact, for a simple loop of >= 3
// points: the orientation at its lowest-leftmost vertex).
int loop_orientation(const Loop& loop);

// Exact even-odd test: is p strictly inside the loop? (p must not lie on the loop.)
bool point_in_loop(const Loop& loop, Vec2 p);

}  // namespace hymesh
