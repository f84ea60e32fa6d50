#pragma once
// Internal interface between stitch.cpp and stitch_cdt.cpp, the one translation unit that
// includes CGAL. Plain arrays only.
#include <array>
#include <functional>
#include <span>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh::detail {

struct CdtRefinement {
  bool steiner = true;
  double min_angle_deg = 20.0;
  double size_ratio = 1.5;
  Index max_steiner = 0;
  // Whether a triangle below the target (CCW ids, ids from the input's size on are Steiner
  // points, and positions) is forced there by the fronts: it is not refined.
  std::function<bool(const std::array<Index, 3>&, const std::array<Vec2, 3>&)> forced;
};

struct CdtOutput {
  std::vector<Vec2> steiner;                     // new points, ids num_points + k
  std::vector<std::array<Index, 3>> triangles;   // CCW, gap faces only
  bool hit_cap = false;
};

// Constrained Delaunay triangulation of the gap on the left of the loops (validated by the caller:
// ids in range, loops of at least 3 distinct nodes), refined as in stitch.hpp.
CdtOutput triangulate_gap(std::span<const Vec2> points, std::span<const std::vector<Index>> loops,
                          const CdtRefinement& refinement);

// Delaunay triangles of the point set, CCW.
std::vector<std::array<Index, 3>> delaunay_triangles(std::span<const Vec2> points);

}  // namespace hymesh::detail
