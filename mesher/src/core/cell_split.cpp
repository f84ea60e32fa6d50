#include "core/cell_split.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <span>
#include <vector>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/predicates.hpp"

namespace hymesh {

namespace detail {

namespace {

// +1 counter-clockwise, -1 clockwise, 0 degenerate. For a simple polygon the turn at its
// lexicographically lowest vertex (a vertex of its convex hull) has the polygon's orientation.
int polygon_orientation(const Mesh& mesh, std::span<const Index> nodes) {
  const std::size_t n = nodes.size();
  std::size_t low = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const Vec2 p = mesh.points[nodes[i]], q = mesh.points[nodes[low]];
    if (p.x < q.x || (p.x == q.x && p.y < q.y)) low = i;
  }
  const int turn = orient2d(mesh.points[nodes[(low + n - 1) % n]], mesh.points[nodes[low]],
                            mesh.points[nodes[(low + 1) % n]]);
  if (turn != 0) return turn;
  // Neighbours collinear with the hull vertex only happen in degenerate cells; the signed area
  // is then the best remaining evidence.
  double twice = 0.0;
  const Vec2 o = mesh.points[nodes[0]];
  for (std::size_t i = 1; i + 1 < n; ++i)
    twice += cross(mesh.points[nodes[i]] - o, mesh.points[nodes[i + 1]] - o);
  return twice > 0.0 ? 1 : (twice < 0.0 ? -1 : 0);
}

double min_angle_score(Vec2 a, Vec2 b, Vec2 c) {
  // Only ranks candidate ears; validity was decided exactly before.
  auto angle = [](Vec2 p, Vec2 q, Vec2 r) { return std::atan2(std::abs(cross(q - p, r - p)), dot(q - p, r - p)); };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Triangulates one cell into `out` (triples of node ids). Strictly convex cells fan from their
// first node; any other cell (non-convex, or with flat vertices such as hanging mid-edge nodes,
// where a fan would produce zero-area slivers) is ear-clipped, taking at each step the valid ear
// with the largest minimum angle.
void triangulate_one(const Mesh& mesh, Index c, std::vector<std::array<Index, 3>>& out) {
  const auto nodes = mesh.cell(c);
  const std::size_t n = nodes.size();
  auto P = [&](Index v) { return mesh.points[v]; };
  bool strictly_convex = true;
  for (std::size_t i = 0; i < n && strictly_convex; ++i)
    strictly_convex = orient2d(P(nodes[(i + n - 1) % n]), P(nodes[i]), P(nodes[(i + 1) % n])) > 0;
  if (strictly_convex) {
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({nodes[0], nodes[i], nodes[i + 1]});
    return;
  }
  // Ear clipping would happily cut a bow-tie into overlapping triangles: refuse outlines whose
  // sides touch anywhere other than at shared corners, or fold back onto each other.
  auto refuse = [&] {
    throw InputError(fmt::format("cell {}", c),
                     fmt::format("cannot split the {}-node cell into triangles: it is not a simple "
                                 "counter-clockwise polygon",
                                 n));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = P(nodes[i]), b = P(nodes[(i + 1) % n]), d = P(nodes[(i + 2) % n]);
    if (orient2d(a, b, d) == 0 && dot(b - a, d - b) <= 0) refuse();
    for (std::size_t j = i + 2; j < n; ++j) {
      if ((j + 1) % n == i) continue;  // adjacent through the wrap-around
      if (segments_intersect(a, b, P(nodes[j]), P(nodes[(j + 1) % n]))) refuse();
    }
  }
  std::vector<Index> ring(nodes.begin(), nodes.end());
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t best = m;
    double best_score = -1.0;
    for (std::size_t k = 0; k < m; ++k) {
      const Index a = ring[(k + m - 1) % m], b = ring[k], d = ring[(k + 1) % m];
      if (orient2d(P(a), P(b), P(d)) <= 0) continue;
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const Index q = ring[j];
        if (q == a || q == b || q == d) continue;
        empty = !(orient2d(P(a), P(b), P(q)) >= 0 && orient2d(P(b), P(d), P(q)) >= 0 &&
                  orient2d(P(d), P(a), P(q)) >= 0);
      }
      if (!empty) continue;
      const double score = min_angle_score(P(a), P(b), P(d));
      if (score > best_score) {
        best_score = score;
        best = k;
      }
    }
    if (best == m) refuse();
    out.push_back({ring[(best + m - 1) % m], ring[best], ring[(best + 1) % m]});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(best));
  }
  if (orient2d(P(ring[0]), P(ring[1]), P(ring[2])) <= 0) refuse();
  out.push_back({ring[0], ring[1], ring[2]});
}

}  // namespace

Index orient_cells_counter_clockwise(Mesh& mesh) {
  Index reversed = 0;
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    if (polygon_orientation(mesh, mesh.cell(c)) < 0) {
      std::reverse(mesh.cell_nodes.begin() + mesh.cell_offsets[c],
                   mesh.cell_nodes.begin() + mesh.cell_offsets[c + 1]);
      ++reversed;
    }
  }
  return reversed;
}

MeshData split_cells_larger_than(const MeshData& data, int max_nodes) {
  const Mesh& in = data.mesh;
  MeshData out;
  out.mesh.points = in.points;
  out.mesh.boundary = in.boundary;
  out.mesh.markers = in.markers;
  out.metadata = data.metadata;
  std::vector<Index> parent;
  parent.reserve(static_cast<std::size_t>(in.num_cells()));
  out.mesh.cell_offsets.reserve(in.cell_offsets.size());
  out.mesh.cell_nodes.reserve(in.cell_nodes.size());
  out.mesh.cell_region.reserve(in.cell_region.size());
  std::vector<std::array<Index, 3>> pieces;
  for (Index c = 0; c < in.num_cells(); ++c) {
    if (in.cell_size(c) <= max_nodes) {
      out.mesh.add_cell(in.cell(c), in.cell_region[c]);
      parent.push_back(c);
      continue;
    }
    pieces.clear();
    triangulate_one(in, c, pieces);
    for (const auto& t : pieces) {
      out.mesh.add_cell(std::span<const Index>(t.data(), 3), in.cell_region[c]);
      parent.push_back(c);
    }
  }
  out.fields.reserve(data.fields.size());
  for (const auto& f : data.fields) {
    CellField g{f.name, f.components, {}};
    const auto k = static_cast<std::size_t>(f.components);
    g.values.reserve(parent.size() * k);
    for (Index p : parent)
      g.values.insert(g.values.end(), f.values.begin() + static_cast<std::ptrdiff_t>(p * k),
                      f.values.begin() + static_cast<std::ptrdiff_t>((p + 1) * k));
    out.fields.push_back(std::move(g));
  }
  return out;
}

}  // namespace detail

MeshData triangulate_cells(const MeshData& data) { return detail::split_cells_larger_than(data, 3); }

}  // namespace hymesh
