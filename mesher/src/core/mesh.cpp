#include "hymesh/mesh.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <unordered_map>

#include "hymesh/error.hpp"
#include "core/edge_key.hpp"

namespace hymesh {

std::string_view region_name(Region r) {
  switch (r) {
    case Region::background: return "background";
    case Region::viscous: return "viscous";
    case Region::stitch: return "stitch";
  }
  return "unknown";
}

std::optional<Region> region_from_name(std::string_view name) {
  for (int k = 0; k < kNumRegions; ++k)
    if (region_name(static_cast<Region>(k)) == name) return static_cast<Region>(k);
  return std::nullopt;
}

Index Mesh::add_point(Vec2 p) {
  points.push_back(p);
  return num_points() - 1;
}

Index Mesh::add_cell(std::span<const Index> nodes, Region region) {
  cell_nodes.insert(cell_nodes.end(), nodes.begin(), nodes.end());
  cell_offsets.push_back(static_cast<Index>(cell_nodes.size()));
  cell_region.push_back(region);
  return num_cells() - 1;
}

int Mesh::marker_id(std::string_view name) {
  const int id = find_marker(name);
  if (id != kNoMarker) return id;
  markers.emplace_back(name);
  return static_cast<int>(markers.size()) - 1;
}

int Mesh::find_marker(std::string_view name) const {
  for (std::size_t k = 0; k < markers.size(); ++k)
    if (markers[k] == name) return static_cast<int>(k);
  return kNoMarker;
}

double cell_area(const Mesh& mesh, Index c) {
  const auto nodes = mesh.cell(c);
  const std::size_t n = nodes.size();
  // Relative to the first node, to keep round-off small for cells far from the origin.
  const Vec2 o = mesh.points[nodes[0]];
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i)
    twice += cross(mesh.points[nodes[i]] - o, mesh.points[nodes[i + 1]] - o);
  return 0.5 * twice;
}

Vec2 cell_centroid(const Mesh& mesh, Index c) {
  const auto nodes = mesh.cell(c);
  const std::size_t n = nodes.size();
  const Vec2 o = mesh.points[nodes[0]];
  double twice = 0.0;
  Vec2 moment{};
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 a = mesh.points[nodes[i]] - o;
    const Vec2 b = mesh.points[nodes[i + 1]] - o;
    const double w = cross(a, b);
    twice += w;
    moment += w * (a + b);
  }
  if (twice == 0.0) {  // degenerate: fall back to the vertex average
    Vec2 s{};
    for (Index v : nodes) s += mesh.points[v];
    return s / static_cast<double>(n);
  }
  return o + moment / (3.0 * twice);
}

using detail::undirected_key;

Faces build_faces(const Mesh& mesh) {
  struct Half {
    Index cell;
    Index a, b;
  };
  const Index nc = mesh.num_cells();
  std::unordered_map<std::uint64_t, Index> face_of_edge;
  face_of_edge.reserve(mesh.cell_nodes.size());
  std::vector<Half> first;  // the first half-edge seen of each face
  std::vector<Index> second;
  first.reserve(mesh.cell_nodes.size() / 2 + 8);
  second.reserve(mesh.cell_nodes.size() / 2 + 8);

  for (Index c = 0; c < nc; ++c) {
    const auto nodes = mesh.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Index a = nodes[i];
      const Index b = nodes[(i + 1) % nodes.size()];
      if (a == b) throw InputError(fmt::format("cell {}", c), fmt::format("repeated node {}", a));
      auto [it, inserted] = face_of_edge.try_emplace(undirected_key(a, b), static_cast<Index>(first.size()));
      if (inserted) {
        first.push_back({c, a, b});
        second.push_back(kNoCell);
        continue;
      }
      const Index f = it->second;
      if (second[f] != kNoCell)
        throw InputError(fmt::format("cell {}", c),
                         fmt::format("edge {}-{} is shared by more than two cells ({}, {}, {})", a, b,
                                     first[f].cell, second[f], c));
      if (first[f].a == a)
        throw InputError(fmt::format("cell {}", c),
                         fmt::format("edge {}-{} runs the same direction in cells {} and {} "
                                     "(inconsistent orientation)",
                                     a, b, first[f].cell, c));
      second[f] = c;
    }
  }

  std::unordered_map<std::uint64_t, int> marker_of_edge;
  marker_of_edge.reserve(mesh.boundary.size());
  for (const auto& e : mesh.boundary) marker_of_edge[undirected_key(e.a, e.b)] = e.marker;

  Faces faces;
  const std::size_t nf = first.size();
  faces.nodes.reserve(nf);
  faces.left.reserve(nf);
  faces.right.reserve(nf);
  faces.marker.reserve(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (second[f] == kNoCell) continue;
    faces.nodes.push_back({first[f].a, first[f].b});
    faces.left.push_back(first[f].cell);
    faces.right.push_back(second[f]);
    faces.marker.push_back(kNoMarker);
  }
  faces.num_interior = faces.num_faces();
  for (std::size_t f = 0; f < nf; ++f) {
    if (second[f] != kNoCell) continue;
    const auto it = marker_of_edge.find(undirected_key(first[f].a, first[f].b));
    if (it == marker_of_edge.end() || it->second == kNoMarker)
      throw InputError(fmt::format("cell {}", first[f].cell),
                       fmt::format("edge {}-{} lies on the boundary but no marked boundary edge "
                                   "covers it",
                                   first[f].a, first[f].b));
    faces.nodes.push_back({first[f].a, first[f].b});
    faces.left.push_back(first[f].cell);
    faces.right.push_back(kNoCell);
    faces.marker.push_back(it->second);
  }
  return faces;
}

Index mark_open_edges(Mesh& mesh, std::string_view name) {
  std::unordered_map<std::uint64_t, int> uses;
  uses.reserve(mesh.cell_nodes.size());
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const auto nodes = mesh.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i) ++uses[undirected_key(nodes[i], nodes[(i + 1) % nodes.size()])];
  }
  for (const auto& e : mesh.boundary) uses[undirected_key(e.a, e.b)] += 2;  // already marked
  const int marker = mesh.marker_id(name);
  Index added = 0;
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const auto nodes = mesh.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Index a = nodes[i], b = nodes[(i + 1) % nodes.size()];
      if (uses[undirected_key(a, b)] == 1) {
        mesh.add_boundary_edge(a, b, marker);
        ++added;
      }
    }
  }
  return added;
}

const CellField* MeshData::find_field(std::string_view name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace hymesh
