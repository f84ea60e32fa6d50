#include "hymesh/assemble.hpp"

#include <array>
#include <fmt/format.h>
#include <unordered_set>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/predicates.hpp"
#include "hymesh/segment_tree.hpp"
#include "core/point_key.hpp"
#include "hymesh/adjacency.hpp"
#include "core/edge_key.hpp"
#include "core/cell_split.hpp"

namespace hymesh {

namespace {

// Exact positions -> node ids: open addressing with linear probing over a power-of-two table at
// most half full. One flat array instead of a node per entry keeps the merge of 10^6 points
// cheap; the splitmix64 finaliser spreads the position hash over the low bits the mask keeps.
class PositionIndex {
public:
  explicit PositionIndex(std::size_t expected) {
    std::size_t size = 16;
    while (size < 2 * expected) size *= 2;
    slots_.assign(size, kNoCell);
  }
  // The id of the point at p in `points`, appended when no point there was added yet.
  Index find_or_add(Vec2 p, std::vector<Vec2>& points) {
    if (2 * (points.size() + 1) > slots_.size()) grow(points);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = start(p);; i = (i + 1) & mask) {
      const Index id = slots_[i];
      if (id == kNoCell) {
        slots_[i] = static_cast<Index>(points.size());
        points.push_back(p);
        return slots_[i];
      }
      if (points[static_cast<std::size_t>(id)] == p) return id;
    }
  }

private:
  std::size_t start(Vec2 p) const {
    return static_cast<std::size_t>(detail::mix_bits(detail::position_hash(p))) & (slots_.size() - 1);
  }
  void grow(const std::vector<Vec2>& points) {
    std::vector<Index> old(2 * slots_.size(), kNoCell);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (Index id : old) {
      if (id == kNoCell) continue;
      std::size_t i = start(points[static_cast<std::size_t>(id)]);
      while (slots_[i] != kNoCell) i = (i + 1) & mask;
      slots_[i] = id;
    }
  }
  std::vector<Index> slots_;
};

using detail::directed_key;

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
  // Node ids are checked once per part, before the loops that use them.
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Mesh& part = *parts[k];
    const Index np = part.num_points();
    for (Index c = 0; c < part.num_cells(); ++c)
      for (Index v : part.cell(c))
        if (v < 0 || v >= np)
          throw InputError(fmt::format("part {} cell {}", k, c),
                           fmt::format("point {} out of range [0, {})", v, np));
    for (const auto& e : part.boundary)
      for (Index v : {e.a, e.b})
        if (v < 0 || v >= np)
          throw InputError(fmt::format("part {} boundary edge", k),
                           fmt::format("point {} out of range [0, {})", v, np));
  }

  Mesh out;
  std::size_t total_points = 0, total_nodes = 0;
  for (const Mesh* part : parts) {
    total_points += part->points.size();
    total_nodes += part->cell_nodes.size();
  }
  PositionIndex node_of(total_points);
  out.points.reserve(total_points);
  out.cell_nodes.reserve(total_nodes);

  // Cells, with merged nodes (first use numbers a node, as the parts' cells come).
  std::vector<std::vector<Index>> map(parts.size());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Mesh& part = *parts[k];
    std::vector<Index>& to = map[k];
    to.assign(part.points.size(), kNoCell);
    auto local = [&](Index v) {
      if (to[v] == kNoCell) to[v] = node_of.find_or_add(part.points[v], out.points);
      return to[v];
    };
    out.cell_offsets.reserve(out.cell_offsets.size() + part.cell_region.size());
    for (Index c = 0; c < part.num_cells(); ++c) {
      for (Index v : part.cell(c)) out.cell_nodes.push_back(local(v));
      out.cell_offsets.push_back(static_cast<Index>(out.cell_nodes.size()));
      out.cell_region.push_back(part.cell_region[c]);
    }
    for (const auto& e : part.boundary) {
      local(e.a);
      local(e.b);
    }
  }

  // Open cell edges: those no other cell uses, in either direction (an edge used twice the same
  // way counts as used). Cells around each node (CSR) make this one scan of a few cells per edge
  // instead of hashing every edge; edge i of cell c is flagged at cell_offsets[c] + i.
  const Index nc = out.num_cells();
  const NodeCells around = build_node_cells(out);
  std::vector<char> open(out.cell_nodes.size(), 0);
#pragma omp parallel for schedule(static, 4096)
  for (Index c = 0; c < nc; ++c) {
    const auto nodes = out.cell(c);
    const std::size_t n = nodes.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Index a = nodes[i], b = nodes[(i + 1) % n];
      int uses = 0;
      for (const Index d : around.at(a)) {
        const auto other = out.cell(d);
        const std::size_t m = other.size();
        for (std::size_t j = 0; j < m; ++j) {
          if (other[j] != a) continue;
          if (other[(j + 1) % m] == b) ++uses;
          if (other[(j + m - 1) % m] == b) ++uses;
        }
      }
      open[static_cast<std::size_t>(out.cell_offsets[c]) + i] = uses == 1 ? 1 : 0;
    }
  }
  std::unordered_set<std::uint64_t> open_edges;
  std::vector<std::array<Index, 3>> open_list;  // a, b, cell: in cell order
  for (Index c = 0; c < nc; ++c) {
    const auto nodes = out.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (open[static_cast<std::size_t>(out.cell_offsets[c]) + i]) {
        const Index a = nodes[i], b = nodes[(i + 1) % nodes.size()];
        open_edges.insert(directed_key(a, b));
        open_list.push_back({a, b, c});
      }
  }

  // The parts' markers on edges still open.
  std::unordered_set<std::uint64_t> marked;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const Mesh& part = *parts[k];
    for (const auto& e : part.boundary) {
      if (e.marker == kNoMarker) continue;
      const Index a = map[k][e.a], b = map[k][e.b];
      if (!open_edges.contains(directed_key(a, b)) || !marked.insert(directed_key(a, b)).second)
        continue;
      out.add_boundary_edge(a, b, out.marker_id(part.markers.at(static_cast<std::size_t>(e.marker))));
    }
  }

  // The remaining open edges from the geometry.
  std::optional<GeometryMarkers> geometry;
  if (options.geometry) geometry.emplace(*options.geometry);
  for (const auto& [a, b, c] : open_list) {
    if (marked.contains(directed_key(a, b))) continue;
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
  switch (options.form) {
    case MeshForm::polygon: return out;
    case MeshForm::mixed: {
      MeshData data;
      data.mesh = std::move(out);
      return detail::split_cells_larger_than(data, 4).mesh;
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
