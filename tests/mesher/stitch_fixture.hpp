#pragma once
// Inputs for the carve / stitch / assemble tests, built in code: a quadtree-like Cartesian
// background whose voxels carry their neighbours' hanging nodes, body polygons, and a ring of
// viscous-layer quads around a circle.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh::test {

struct Leaf {
  double x0, y0, x1, y1;
};

// Leaves of a grid of n x n boxes on [lo, hi]^2, each split into four while refine(leaf, level)
// says so (no balance: a coarse voxel may carry several hanging nodes on one side).
inline std::vector<Leaf> quadtree_leaves(double lo, double hi, int n,
                                         const std::function<bool(const Leaf&, int)>& refine) {
  std::vector<std::pair<Leaf, int>> work;
  const double h = (hi - lo) / n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) work.push_back({{lo + i * h, lo + j * h, lo + (i + 1) * h, lo + (j + 1) * h}, 0});
  std::vector<Leaf> leaves;
  while (!work.empty()) {
    auto [b, level] = work.back();
    work.pop_back();
    if (!refine(b, level)) {
      leaves.push_back(b);
      continue;
    }
    const double xm = 0.5 * (b.x0 + b.x1), ym = 0.5 * (b.y0 + b.y1);
    work.push_back({{b.x0, b.y0, xm, ym}, level + 1});
    work.push_back({{xm, b.y0, b.x1, ym}, level + 1});
    work.push_back({{xm, ym, b.x1, b.y1}, level + 1});
    work.push_back({{b.x0, ym, xm, b.y1}, level + 1});
  }
  return leaves;
}

// The background mesh of the leaves: each voxel a CCW polygon through every leaf corner on its
// sides (the hanging nodes), boundary edges of the outer box marked `outer_marker`.
inline Mesh voxel_mesh(const std::vector<Leaf>& leaves, const char* outer_marker = "farfield") {
  Mesh mesh;
  std::map<std::pair<double, double>, Index> id;
  auto node = [&](double x, double y) {
    auto [it, inserted] = id.try_emplace({x, y}, mesh.num_points());
    if (inserted) mesh.add_point({x, y});
    return it->second;
  };
  for (const auto& b : leaves) {
    node(b.x0, b.y0);
    node(b.x1, b.y0);
    node(b.x1, b.y1);
    node(b.x0, b.y1);
  }
  // Nodes by x then y, to find those on a vertical side; and by y then x for horizontal sides.
  std::map<double, std::vector<double>> on_x, on_y;
  for (const auto& [p, v] : id) {
    on_x[p.first].push_back(p.second);
    on_y[p.second].push_back(p.first);
  }
  for (auto& [k, v] : on_x) std::sort(v.begin(), v.end());
  for (auto& [k, v] : on_y) std::sort(v.begin(), v.end());
  std::vector<Index> poly;
  for (const auto& b : leaves) {
    poly.clear();
    const auto& bottom = on_y[b.y0];
    for (auto it = std::lower_bound(bottom.begin(), bottom.end(), b.x0); it != bottom.end() && *it < b.x1; ++it)
      poly.push_back(id.at({*it, b.y0}));
    const auto& right = on_x[b.x1];
    for (auto it = std::lower_bound(right.begin(), right.end(), b.y0); it != right.end() && *it < b.y1; ++it)
      poly.push_back(id.at({b.x1, *it}));
    const auto& top = on_y[b.y1];
    for (auto it = std::upper_bound(top.begin(), top.end(), b.x1); it != top.begin();) {
      --it;
      if (*it <= b.x0) break;
      poly.push_back(id.at({*it, b.y1}));
    }
    const auto& left = on_x[b.x0];
    for (auto it = std::upper_bound(left.begin(), left.end(), b.y1); it != left.begin();) {
      --it;
      if (*it <= b.y0) break;
      poly.push_back(id.at({b.x0, *it}));
    }
    mesh.add_cell(poly, Region::background);
  }
  mark_open_edges(mesh, outer_marker);
  return mesh;
}

// Circle of n points, clockwise (a body or a viscous front: domain outside, on the left).
inline std::vector<Vec2> circle_cw(Vec2 c, double r, int n) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double t = -2.0 * std::numbers::pi * i / n;
    p.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return p;
}

// NACA0012 with its blunt trailing edge (thickness coefficient -0.1015), chord [x0, x0 + 1] at
// y = 0, clockwise: leading edge, upper surface to the trailing edge, lower surface back; cosine
// spacing with n intervals per side.
inline std::vector<Vec2> naca0012_cw(double x0, int n) {
  auto half = [](double x) {
    return 0.6 * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x -
                  0.1015 * x * x * x * x);
  };
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) {
    const double x = 0.5 * (1.0 - std::cos(std::numbers::pi * i / n));
    p.push_back({x0 + x, half(x)});
  }
  for (int i = n; i >= 1; --i) {
    const double x = 0.5 * (1.0 - std::cos(std::numbers::pi * i / n));
    p.push_back({x0 + x, -half(x)});
  }
  return p;
}

inline double polygon_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

// Viscous layers around a circle body: `radii` (increasing, radii[0] the wall), n nodes per
// ring, quads CCW tagged viscous, wall edges marked "wall" (domain on their left).
struct Rings {
  Mesh mesh;
  std::vector<Index> wall;   // body loop, clockwise
  std::vector<Index> front;  // outermost ring, clockwise (gap on the left)
};

inline Rings viscous_rings(Vec2 c, const std::vector<double>& radii, int n) {
  Rings r;
  const auto rings = static_cast<Index>(radii.size());
  for (Index j = 0; j < rings; ++j)
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * std::numbers::pi * i / n;
      r.mesh.add_point({c.x + radii[j] * std::cos(t), c.y + radii[j] * std::sin(t)});
    }
  auto id = [&](Index j, int i) { return j * n + (i % n); };
  for (Index j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < n; ++i)
      r.mesh.add_cell({id(j, i), id(j + 1, i), id(j + 1, i + 1), id(j, i + 1)}, Region::viscous);
  const int wall = r.mesh.marker_id("wall");
  for (int i = 0; i < n; ++i) r.mesh.add_boundary_edge(id(0, i + 1), id(0, i), wall);
  for (int i = 0; i < n; ++i) {
    r.wall.push_back(id(0, (n - i) % n));
    r.front.push_back(id(rings - 1, (n - i) % n));
  }
  return r;
}

}  // namespace hymesh::test
