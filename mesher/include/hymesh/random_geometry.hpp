#pragma once
// Seeded random multi-body geometry for robustness sweeps (thesis Figures 7.23-7.35: bodies with
// concave regions, sharp corners and narrow passages between them).
//
// Each body is a star-shaped polygon about its centre: m corners at sorted random angles (no two
// closer than a third of the mean spacing) with random radii between `min_radius_ratio` and 1 of
// the body's size, so neighbouring corners of very different radius give sharp convex tips and
// deep concave notches. Its sides are subdivided into segments of about `segment_fraction` of its
// size, so the geometry's own spacing drives the split-tree. About half of the bodies are placed
// next to an earlier one, at a gap of `min_gap` to `passage_gap`: the narrow passages.
//
// The generator never returns invalid geometry: a candidate body that comes closer than `min_gap`
// to another body (or to itself across non-neighbouring segments), leaves the unit square, or
// fails validate_geometry together with the bodies already accepted is rejected, and another is
// drawn from the same random stream. The result depends only on the seed and the options.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "hymesh/geometry.hpp"

namespace hymesh {

struct RandomGeometryOptions {
  int min_bodies = 3;
  int max_bodies = 6;
  double min_size = 0.08;          // body radius range, in units of the [0, 1]^2 placement square
  double max_size = 0.2;
  int min_corners = 5;
  int max_corners = 10;
  double min_radius_ratio = 0.35;  // inner corners reach down to this fraction of the size
  double segment_fraction = 0.05;  // segment length / body size
  double min_gap = 0.01;           // smallest distance between two bodies
  double passage_gap = 0.04;       // largest gap of a deliberately narrow passage
  int max_attempts = 200;          // candidate bodies drawn per body before giving up on it
};

struct RandomGeometry {
  std::uint64_t seed = 0;
  std::vector<std::vector<Vec2>> bodies;  // clockwise loops
  double narrowest_gap = 0.0;             // smallest distance between two bodies
  Vec2 narrowest_at{0.0, 0.0};            // midpoint of that gap
  int rejected = 0;                       // candidates rejected on the way
};

// Throws InputError for inconsistent options (ranges empty or non-positive).
RandomGeometry random_geometry(std::uint64_t seed, const RandomGeometryOptions& options = {});

// Smallest distance between the closed polylines a and b (point-to-segment, both ways).
double loop_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

// Writes dir/body_K.dat (one per body) and dir/case.toml: the bodies with viscous layers
// (first_height), a circle far field at 10 chords, zoom windows on the bodies and the narrowest
// passage. Files are written atomically; dir is created.
void write_random_case(const RandomGeometry& g, const std::filesystem::path& dir,
                       double first_height = 5.0e-4);

}  // namespace hymesh
