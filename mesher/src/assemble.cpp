#include "hymesh/assemble.hpp"

#include <fmt/format.h>
#include <unordered_map>
#include <unordered_set>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/predicates.hpp"
#include "hymesh/segment_tree.hpp"
#include "io_common.hpp"
#include "point_key.hpp"

namespace hymesh {

namespace {

struct PositionHash {
  std::size_t operator()(Vec2 p) const { return static_cast<std::size_t>(detail::position_hash(p)); }
};

inline std::uint64_t directed_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// The marker name of the geometry segment that edge a-b lies on, or null.
class GeometryMarkers {
public:
  explicit GeometryMarkers(const Geometry& g) : g_(g) {
    std::vector<Segment> segments;
    for (std::size_t l = 0; l < g.loops.size(); ++l) {
      const auto& loop = g.loops[l];
      const std::size_t n = loop.points.size();
      for (std::size_t i = 0; i < n; ++i) {
        const int m = i < loop.segment_marker.size() ? loop.segment_marker[i] : kNoMarker;
        if (m == kNoMarker || m < 0 || static_cast<std::size_t>(m) >= g.markers.size()) continue;
        segments.push_back({loop.points[i], loop.points[(i + 1) % n]});
        marker_.push_back(m);
      }
    }
    tree_.build(segments);
  }

  const std::string* find(Vec2 a, Vec2 b) const {
    const std::string* found = nullptr;
    tree_.visit_overlapping(box_of(a, b), [&](Index s) {
      const Segment& g = tree_.segment(s);
      const Box box = box_of(g.a, g.b);
      if (box.contains(a) && box.contains(b) && orient2d(g.a, g.b, a) == 0 &&
          orient2d(g.a, g.b, b) == 0) {
        found = &g_.markers[static_cast<std::size_t>(marker_[s])];
        return false;
      }
      return true;
    });
    return found;
  }

private:
  const Geometry& g_;
  SegmentTree tree_;
  std::vector<int> marker_;
};

}  // namespace

std::string_view mesh_form_name(MeshForm form) {
  switch (form) {
    case MeshForm::polygon: return "polygon";
    case MeshForm::mixed: return "mixed";
    case MeshForm::triangles: return "triangles";
  }
  return "unknown";
}

std::optional<MeshForm> mesh_form_from_name(std::string_view name) {
  for (MeshForm f : {MeshForm::polygon, MeshForm::mixed, MeshForm::triangles})
    if (mesh_form_name(f) == name) return f;
  return std::nullopt;
}

Mesh assemble_mesh(std::span<const Mesh* const> parts, const AssembleOptions& options) {
  Mesh out;
  std::unordered_map<Vec2, Index, PositionHash> node_of;
  auto node = [&](Vec2 p) {
    auto [it, inserted] = node_of.try_emplace(p, out.num_points());
    if (inserted) out.points.push_back(p);
    return it->second;
  };

  // Cells, with merged nodes.
  std::vector<std::vector<Index>> map(parts.size());
  std::vector<Index> buffer;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Mesh& part = *parts[k];
    map[k].assign(part.points.size(), kNoCell);
    auto local = [&](Index v, const std::string& where) {
      if (v < 0 || v >= part.num_points())
        throw InputError(where, fmt::format("point {} out of range [0, {})", v, part.num_points()));
      if (map[k][v] == kNoCell) map[k][v] = node(part.points[v]);
      return map[k][v];
    };
    for (Index c = 0; c < part.num_cells(); ++c) {
      buffer.clear();
      for (Index v : part.cell(c)) buffer.push_back(local(v, fmt::format("part {} cell {}", k, c)));
      out.add_cell(buffer, part.cell_region[c]);
    }
    for (const auto& e : part.boundary) {
      local(e.a, fmt::format("part {} boundary edge", k));
      local(e.b, fmt::format("part {} boundary edge", k));
    }
  }

  // Directed cell edges and their use counts (undirected).
  std::unordered_set<std::uint64_t> directed;
  std::unordered_map<std::uint64_t, int> uses;
  directed.reserve(out.cell_nodes.size());
  uses.reserve(out.cell_nodes.size());
  for (Index c = 0; c < out.num_cells(); ++c) {
    const auto nodes = out.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Index a = nodes[i], b = nodes[(i + 1) % nodes.size()];
      directed.insert(directed_key(a, b));
      ++uses[directed_key(std::min(a, b), std::max(a, b))];
    }
  }
  auto is_open = [&](Index a, Index b) {
    return directed.contains(directed_key(a, b)) &&
           uses[directed_key(std::min(a, b), std::max(a, b))] == 1;
  };

  // The parts' markers on edges still open.
  std::unordered_set<std::uint64_t> marked;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Mesh& part = *parts[k];
    for (const auto& e : part.boundary) {
      if (e.marker == kNoMarker) continue;
      const Index a = map[k][e.a], b = map[k][e.b];
      if (!is_open(a, b) || !marked.insert(directed_key(a, b)).second) continue;
      out.add_boundary_edge(a, b, out.marker_id(part.markers.at(static_cast<std::size_t>(e.marker))));
    }
  }

  // The remaining open edges from the geometry.
  std::optional<GeometryMarkers> geometry;
  if (options.geometry) geometry.emplace(*options.geometry);
  for (Index c = 0; c < out.num_cells(); ++c) {
    const auto nodes = out.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Index a = nodes[i], b = nodes[(i + 1) % nodes.size()];
      if (!is_open(a, b) || marked.contains(directed_key(a, b))) continue;
      const std::string* name = geometry ? geometry->find(out.points[a], out.points[b]) : nullptr;
      if (!name)
        throw InputError(fmt::format("assembled mesh cell {} ({})", c, region_name(out.cell_region[c])),
                         fmt::format("edge {}-{} from ({}, {}) to ({}, {}) lies on the boundary but "
                                     "no part marks it and it lies on no geometry segment",
                                     a, b, out.points[a].x, out.points[a].y, out.points[b].x,
                                     out.points[b].y));
      marked.insert(directed_key(a, b));
      out.add_boundary_edge(a, b, out.marker_id(*name));
    }
  }

  switch (options.form) {
    case MeshForm::polygon: return out;
    case MeshForm::mixed: {
      MeshData data;
      data.mesh = std::move(out);
      return io_detail::split_cells_larger_than(data, 4).mesh;
    }
    case MeshForm::triangles: {
      MeshData data;
      data.mesh = std::move(out);
      return triangulate_cells(data).mesh;
    }
  }
  return out;
}

}  // namespace hymesh
