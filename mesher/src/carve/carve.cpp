#include "hymesh/carve.hpp"

#include "carve_detail.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "hymesh/error.hpp"
#include "hymesh/predicates.hpp"
#include "hymesh/segment_tree.hpp"
#include "hymesh/adjacency.hpp"
#include "core/edge_key.hpp"

namespace hymesh {

namespace {

using detail::directed_key;

// Closed segment [p, q] meets the closed axis-aligned box: an endpoint inside, or a crossing of
// one of the four sides (exact predicates; the box corners are the given doubles).
bool segment_meets_box(Vec2 p, Vec2 q, const Box& b) {
  if (b.contains(p) || b.contains(q)) return true;
  const Vec2 c0 = b.lo, c1{b.hi.x, b.lo.y}, c2 = b.hi, c3{b.lo.x, b.hi.y};
  return segments_intersect(p, q, c0, c1) || segments_intersect(p, q, c1, c2) ||
         segments_intersect(p, q, c2, c3) || segments_intersect(p, q, c3, c0);
}

// Closed segment [p, q] meets the closed CCW polygon of cell c.
bool segment_meets_cell(Vec2 p, Vec2 q, const Mesh& mesh, Index c) {
  const auto nodes = mesh.cell(c);
  const std::size_t n = nodes.size();
  std::vector<Vec2> poly(n);
  for (std::size_t i = 0; i < n; ++i) poly[i] = mesh.points[nodes[i]];
  for (std::size_t i = 0; i < n; ++i)
    if (segments_intersect(p, q, poly[i], poly[(i + 1) % n])) return true;
  // No edge is touched: the segment is wholly inside or wholly outside.
  return winding_number(poly, p) != 0;
}

}  // namespace

int winding_number(std::span<const Vec2> loop, Vec2 p) {
  // Crossings of the upward ray from p, signed by edge direction; the half-open rule on y and the
  // exact orientation make each crossing count exactly once.
  int w = 0;
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = loop[i], b = loop[(i + 1) % n];
    if (a.y <= p.y) {
      if (b.y > p.y && orient2d(a, b, p) > 0) ++w;
    } else if (b.y <= p.y && orient2d(a, b, p) < 0) {
      --w;
    }
  }
  return w;
}

std::vector<std::vector<Index>> chain_loops(std::span<const Vec2> points,
                                            std::span<const std::array<Index, 2>> edges) {
  // CSR of outgoing edges per node.
  const Index np = static_cast<Index>(points.size());
  std::vector<Index> out_offsets(static_cast<std::size_t>(np) + 1, 0);
  std::vector<Index> in_degree(static_cast<std::size_t>(np), 0);
  for (const auto& e : edges) {
    if (e[0] < 0 || e[0] >= np || e[1] < 0 || e[1] >= np)
      throw InputError("chain_loops", fmt::format("edge {}-{} has a node out of range", e[0], e[1]));
    ++out_offsets[e[0] + 1];
    ++in_degree[e[1]];
  }
  for (Index v = 0; v < np; ++v) {
    if (out_offsets[v + 1] != in_degree[v])
      throw InputError("chain_loops",
                       fmt::format("node {} at ({}, {}) has {} incoming and {} outgoing front edges; "
                                   "the front is not closed",
                                   v, points[v].x, points[v].y, in_degree[v], out_offsets[v + 1]));
    out_offsets[v + 1] += out_offsets[v];
  }
  std::vector<Index> out_edge(edges.size());
  {
    std::vector<Index> fill(out_offsets.begin(), out_offsets.end() - 1);
    for (std::size_t k = 0; k < edges.size(); ++k) out_edge[fill[edges[k][0]]++] = static_cast<Index>(k);
  }
  std::vector<char> used(edges.size(), 0);

  // Angle turned counter-clockwise from direction `back` (pointing back along the incoming edge)
  // to `out`, in [0, 2 pi): the largest is the sharpest left turn, a U-turn scores 0. This only
  // chooses between valid chainings, never decides geometry, so floating point is fine here.
  auto ccw_angle = [](Vec2 back, Vec2 out) {
    double t = std::atan2(cross(back, out), dot(back, out));
    if (t < 0.0) t += 2.0 * std::numbers::pi;
    return t;
  };

  std::vector<std::vector<Index>> loops;
  for (std::size_t start = 0; start < edges.size(); ++start) {
    if (used[start]) continue;
    std::vector<Index> loop;
    std::size_t k = start;
    const Index first = edges[start][0];
    while (true) {
      used[k] = 1;
      const Index u = edges[k][0], v = edges[k][1];
      loop.push_back(u);
      if (v == first) break;
      std::size_t best = edges.size();
      double best_angle = -1.0;
      for (Index j = out_offsets[v]; j < out_offsets[v + 1]; ++j) {
        const auto cand = static_cast<std::size_t>(out_edge[j]);
        if (used[cand]) continue;
        const double t = ccw_angle(points[u] - points[v], points[edges[cand][1]] - points[v]);
        if (t > best_angle) {
          best_angle = t;
          best = cand;
        }
      }
      if (best == edges.size()) break;  // degree balance guarantees v == first here
      k = best;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

namespace detail {

EdgeCells::EdgeCells(const Mesh& mesh) : mesh_(mesh) {
  const Index np = mesh.num_points();
  const Index nc = mesh.num_cells();
  for (Index v : mesh.cell_nodes)
    if (v < 0 || v >= np)
      throw InputError("background mesh", fmt::format("cell node {} out of range [0, {})", v, np));
  const std::size_t entries = mesh.cell_nodes.size();
  // Each entry's successor in its cell, for the matching only: freed before the carve's own
  // arrays are allocated, which reuse its memory.
  std::vector<Index> next(entries);
  around_ = build_node_cells(mesh, [&](Index k, Index, std::span<const Index> nodes, Index i) {
    next[k] = nodes[i + 1 == static_cast<Index>(nodes.size()) ? 0 : i + 1];
  });
  const std::vector<Index>& offsets = around_.offsets;
  const std::vector<Index>& cells = around_.cells;
  // The cell across edge a -> b of cell c: the other cell with b next to a, in either direction:
  // b -> a (the one of a consistently oriented mesh: an entry at b followed by a) or a -> b.
  // Only the entries at a and b are read, no cell's node list; arrays of this size are fresh
  // memory (a page fault per 4 KiB), so no more of them than these.
  across_.resize(entries);
  for (Index c = 0; c < nc; ++c) {
    const Index first = mesh.cell_offsets[c];
    const Index n = mesh.cell_size(c);
    const Index* nodes = mesh.cell_nodes.data() + first;
    for (Index i = 0; i < n; ++i) {
      const Index a = nodes[i], b = nodes[i + 1 == n ? 0 : i + 1];
      Index found = kNoCell;
      auto take = [&](Index d) {
        if (found != kNoCell)
          throw InputError(fmt::format("background cell {}", c),
                           fmt::format("edge {}-{} is shared by more than two cells ({}, {}, {})",
                                       a, b, c, found, d));
        found = d;
      };
      for (Index k = offsets[b]; k < offsets[b + 1]; ++k)
        if (next[k] == a && cells[k] != c) take(cells[k]);
      for (Index k = offsets[a]; k < offsets[a + 1]; ++k)
        if (next[k] == b && cells[k] != c) take(cells[k]);
      across_[first + i] = found;
    }
  }
}

Index EdgeCells::neighbour(Index c, Index a, Index b) const {
  const auto nodes = mesh_.cell(c);
  const std::size_t n = nodes.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (nodes[i] != a) continue;
    if (nodes[(i + 1) % n] == b) return across_[mesh_.cell_offsets[c] + i];
    if (nodes[(i + n - 1) % n] == b) return across_[mesh_.cell_offsets[c] + (i + n - 1) % n];
  }
  return kNoCell;
}

Index EdgeCells::owner(Index a, Index b) const {
  for (const Index c : around_.at(a)) {
    const auto nodes = mesh_.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i] == a && nodes[i + 1 == nodes.size() ? 0 : i + 1] == b) return c;
  }
  return kNoCell;
}

VoxelFronts CarveSteps::fronts(std::span<const CarveState> state) const {
  const Mesh& background = background_;
  const Index nc = background.num_cells();
  // Front edges: edges of removed cells facing a kept cell, or on the outer boundary, in the
  // removed cell's own (CCW) direction, so the removed region is on their left. Those on the outer
  // boundary also go to the front's boundary with the background's marker.
  std::unordered_map<std::uint64_t, int> marker_of;
  for (const auto& e : background.boundary) marker_of[directed_key(e.a, e.b)] = e.marker;
  std::vector<std::array<Index, 2>> front_edges;
  VoxelFronts out;
  for (Index c = 0; c < nc; ++c) {
    if (state[c] == CarveState::kept) continue;
    const auto nodes = background.cell(c);
    const auto across = edges_.across(c);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Index a = nodes[i], b = nodes[(i + 1) % nodes.size()];
      const Index d = across[i];
      if (d != kNoCell && state[d] != CarveState::kept) continue;
      // The background's own boundary bounds the gap only where the removed cells are in the
      // domain; beyond an outer barrier loop (the root box larger than the outer boundary) the
      // cells are enclosed and their box edges are no front.
      if (d == kNoCell && state[c] == CarveState::enclosed) continue;
      front_edges.push_back({a, b});
      if (d != kNoCell) continue;
      const auto it = marker_of.find(directed_key(a, b));
      out.boundary.push_back({a, b, it == marker_of.end() ? kNoMarker : it->second});
    }
  }
  out.loops = chain_loops(background.points, front_edges);
  return out;
}

CarveResult CarveSteps::compact(std::vector<CarveState> state, const VoxelFronts& fronts) const {
  const Mesh& background = background_;
  const Index nc = background.num_cells();
  CarveResult result;
  std::vector<Index> new_id(background.points.size(), kNoCell);
  auto use = [&](Index v) {
    if (new_id[v] == kNoCell) {
      new_id[v] = static_cast<Index>(result.point_from.size());
      result.point_from.push_back(v);
    }
    return new_id[v];
  };
  Mesh& kept = result.kept;
  kept.markers = background.markers;
  kept.cell_offsets.reserve(static_cast<std::size_t>(nc) + 1);
  kept.cell_nodes.reserve(background.cell_nodes.size());
  for (Index c = 0; c < nc; ++c) {
    if (state[c] != CarveState::kept) continue;
    for (Index v : background.cell(c)) kept.cell_nodes.push_back(use(v));
    kept.cell_offsets.push_back(static_cast<Index>(kept.cell_nodes.size()));
    kept.cell_region.push_back(background.cell_region[c]);
    result.kept_from_cell.push_back(c);
  }
  // Front nodes after the kept cells' nodes (the order the fronts' own edges would give them).
  result.fronts = fronts.loops;
  for (auto& loop : result.fronts)
    for (Index& v : loop) v = use(v);
  kept.points.resize(result.point_from.size());
  for (std::size_t k = 0; k < result.point_from.size(); ++k)
    kept.points[k] = background.points[result.point_from[k]];

  // Marked boundary edges of kept cells carry over.
  for (const auto& e : background.boundary) {
    if (e.marker == kNoMarker) continue;
    const Index c = edges_.owner(e.a, e.b);
    if (c != kNoCell && state[c] == CarveState::kept && edges_.neighbour(c, e.a, e.b) == kNoCell)
      kept.add_boundary_edge(new_id[e.a], new_id[e.b], e.marker);
  }
  for (const auto& e : fronts.boundary) result.front_boundary.push_back({new_id[e.a], new_id[e.b], e.marker});
  result.state = std::move(state);
  return result;
}

std::vector<CarveState> CarveSteps::decide(std::span<const std::vector<Vec2>> barriers,
                                           const CarveOptions& options, Index* num_blocks) const {
  const Mesh& background = background_;
  if (!(options.tolerance >= 0.0) || !std::isfinite(options.tolerance))
    throw InputError("carve options",
                     fmt::format("tolerance {} must be finite and >= 0", options.tolerance));
  if (!(options.segment_tolerance >= 0.0) || !std::isfinite(options.segment_tolerance))
    throw InputError("carve options", fmt::format("segment_tolerance {} must be finite and >= 0",
                                                  options.segment_tolerance));
  if (!(options.outer_segment_tolerance >= 0.0) || !std::isfinite(options.outer_segment_tolerance))
    throw InputError("carve options",
                     fmt::format("outer_segment_tolerance {} must be finite and >= 0",
                                 options.outer_segment_tolerance));
  std::vector<Segment> segments;
  std::vector<double> loop_area(barriers.size(), 0.0);
  for (std::size_t l = 0; l < barriers.size(); ++l) {
    const auto& loop = barriers[l];
    if (loop.size() < 3)
      throw InputError(fmt::format("barrier {}", l),
                       fmt::format("a closed curve needs at least 3 points, got {}", loop.size()));
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec2 p = loop[i], q = loop[(i + 1) % loop.size()];
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        throw InputError(fmt::format("barrier {} point {}", l, i), "coordinate is not finite");
      segments.push_back({p, q});
      loop_area[l] += cross(p - loop[0], q - loop[0]);
    }
  }
  // Each segment's own clearance (clockwise barriers: bodies and viscous fronts). The tree prunes
  // by the segment's box grown by it: a stand-in segment along that grown box's diagonal has
  // exactly that box.
  std::vector<double> clearance(segments.size(), 0.0);
  std::vector<Segment> reach(segments.size());
  std::vector<char> outer(segments.size(), 0);
  {
    std::size_t k = 0;
    for (std::size_t l = 0; l < barriers.size(); ++l)
      for (std::size_t i = 0; i < barriers[l].size(); ++i, ++k) {
        const Segment& g = segments[k];
        outer[k] = loop_area[l] > 0.0;
        clearance[k] = (outer[k] ? options.outer_segment_tolerance : options.segment_tolerance) *
                       norm(g.b - g.a);
        const Box b = box_of(g);
        const double d = clearance[k];
        reach[k] = {{b.lo.x - d, b.lo.y - d}, {b.hi.x + d, b.hi.y + d}};
      }
  }
  const SegmentTree tree(reach);
  const Index nc = background.num_cells();

  // Stage 1: the cut.
  std::vector<CarveState> state(static_cast<std::size_t>(nc), CarveState::kept);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index c = 0; c < nc; ++c) {
    const auto nodes = background.cell(c);
    Box box;
    for (Index v : nodes) box.include(background.points[v]);
    const double gx = options.tolerance * box.width(), gy = options.tolerance * box.height();
    const Box grown = box.grown(gx, gy);
    bool hit = false;
    tree.visit_overlapping(grown, [&](Index s) {
      const Segment& g = segments[s];
      // An outer loop's clearance stops at the cell's own size: an outer loop of a few long
      // sides (a box) would otherwise cut deep into the domain.
      const double d = outer[s] ? std::min(clearance[s], std::max(box.width(), box.height()))
                                : clearance[s];
      if (d > gx || d > gy)
        hit = segment_meets_box(g.a, g.b, box.grown(std::max(gx, d), std::max(gy, d)));
      else
        hit = options.tolerance > 0.0 ? segment_meets_box(g.a, g.b, grown)
                                      : segment_meets_cell(g.a, g.b, background, c);
      return !hit;
    });
    if (hit) state[c] = CarveState::cut;
  }

  // Stage 2: the flood fill of Figure 6.1 with a queue. Blocks never cross a cut cell.
  std::vector<Index> block(static_cast<std::size_t>(nc), kNoCell);
  std::vector<Index> block_seed;
  std::vector<Index> queue;  // FIFO: read from `head`, cleared per block
  // For the pruning: each kept cell's distinct kept neighbours, counted on the way.
  const bool count = options.min_neighbours > 0;
  std::vector<std::uint16_t> counts(count ? static_cast<std::size_t>(nc) : 0, 0);
  std::vector<Index> seen;
  for (Index start = 0; start < nc; ++start) {
    if (state[start] != CarveState::kept || block[start] != kNoCell) continue;
    const Index id = static_cast<Index>(block_seed.size());
    block_seed.push_back(start);
    block[start] = id;
    queue.assign(1, start);
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Index c = queue[head];
      seen.clear();
      for (const Index d : edges_.across(c)) {
        if (d == kNoCell || state[d] != CarveState::kept) continue;
        if (count && std::find(seen.begin(), seen.end(), d) == seen.end()) seen.push_back(d);
        if (block[d] != kNoCell) continue;
        block[d] = id;
        queue.push_back(d);
      }
      if (count) counts[c] = static_cast<std::uint16_t>(seen.size());
    }
  }
  // One exact point-in-loop test per block: a node of an uncut cell is off every barrier (the
  // cut test is closed), and the whole block lies on one side of each barrier.
  std::vector<char> block_inside(block_seed.size(), 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t b = 0; b < block_seed.size(); ++b) {
    const Vec2 p = background.points[background.cell(block_seed[b])[0]];
    for (std::size_t l = 0; l < barriers.size(); ++l) {
      const int w = winding_number(barriers[l], p);
      const int domain_w = loop_area[l] > 0.0 ? 1 : 0;
      if (w != domain_w) {
        block_inside[b] = 1;
        break;
      }
    }
  }
  for (Index c = 0; c < nc; ++c)
    if (state[c] == CarveState::kept && block_inside[block[c]]) state[c] = CarveState::enclosed;

  if (num_blocks) *num_blocks = static_cast<Index>(block_seed.size());
  prune(state, options, std::move(counts), block);
  return state;
}

Index CarveSteps::prune_around(std::vector<CarveState>& state, const CarveOptions& options,
                               std::span<const Index> removed) const {
  if (options.min_neighbours < 0 || options.min_island < 0) return prune(state, options);  // throws
  if (options.min_neighbours == 0 && options.min_island == 0) return 0;
  const Mesh& background = background_;
  std::vector<Index> around;
  auto kept_neighbours = [&](Index c) {
    around.clear();
    for (const Index d : edges_.across(c)) {
      if (d != kNoCell && state[d] == CarveState::kept &&
          std::find(around.begin(), around.end(), d) == around.end())
        around.push_back(d);
    }
  };
  Index pruned = 0;
  std::vector<Index> touched;  // kept cells next to a removed one
  std::vector<Index> queue(removed.begin(), removed.end());
  while (!queue.empty()) {
    const Index r = queue.back();
    queue.pop_back();
    kept_neighbours(r);
    const std::vector<Index> next = around;
    for (Index d : next) {
      touched.push_back(d);
      if (options.min_neighbours == 0) continue;
      kept_neighbours(d);
      if (static_cast<int>(around.size()) >= options.min_neighbours) continue;
      state[d] = CarveState::pruned;
      ++pruned;
      queue.push_back(d);
    }
  }
  if (options.min_island <= 1) return pruned;
  // A component that lost cells: grown from each touched cell until it reaches min_island
  // cells (then it stays) or runs out (then it goes).
  std::vector<Index> component;
  std::vector<char> in_component(static_cast<std::size_t>(background.num_cells()), 0);
  for (Index start : touched) {
    if (state[start] != CarveState::kept) continue;
    component.assign(1, start);
    in_component[start] = 1;
    for (std::size_t k = 0; k < component.size() &&
                            static_cast<Index>(component.size()) < options.min_island;
         ++k) {
      kept_neighbours(component[k]);
      for (Index d : around)
        if (!in_component[d]) {
          in_component[d] = 1;
          component.push_back(d);
        }
    }
    const bool island = static_cast<Index>(component.size()) < options.min_island;
    for (Index c : component) {
      in_component[c] = 0;
      if (island) state[c] = CarveState::pruned;
    }
    if (island) pruned += static_cast<Index>(component.size());
  }
  return pruned;
}

Index CarveSteps::prune(std::vector<CarveState>& state, const CarveOptions& options,
                        std::vector<std::uint16_t> counts, std::span<const Index> block) const {
  if (options.min_neighbours < 0)
    throw InputError("carve options",
                     fmt::format("min_neighbours {} must be >= 0", options.min_neighbours));
  if (options.min_island < 0)
    throw InputError("carve options", fmt::format("min_island {} must be >= 0", options.min_island));
  if (options.min_neighbours == 0 && options.min_island == 0) return 0;
  const Mesh& background = background_;
  const Index nc = background.num_cells();
  // The distinct kept cells across the edges of kept cell c (a voxel side with a hanging node
  // faces two cells).
  std::vector<Index> around;
  auto kept_neighbours = [&](Index c) -> std::span<const Index> {
    around.clear();
    for (const Index d : edges_.across(c)) {
      if (d != kNoCell && state[d] == CarveState::kept &&
          std::find(around.begin(), around.end(), d) == around.end())
        around.push_back(d);
    }
    return around;
  };
  Index pruned = 0;
  // Peeling: each removal leaves its neighbours one neighbour fewer, and maybe short in turn.
  if (options.min_neighbours > 0) {
    if (counts.size() != static_cast<std::size_t>(nc)) {
      counts.assign(static_cast<std::size_t>(nc), 0);
      for (Index c = 0; c < nc; ++c)
        if (state[c] == CarveState::kept)
          counts[c] = static_cast<std::uint16_t>(kept_neighbours(c).size());
    }
    std::vector<Index> queue;
    for (Index c = 0; c < nc; ++c)
      if (state[c] == CarveState::kept && counts[c] < options.min_neighbours) queue.push_back(c);
    while (!queue.empty()) {
      const Index c = queue.back();
      queue.pop_back();
      if (state[c] != CarveState::kept) continue;
      kept_neighbours(c);
      state[c] = CarveState::pruned;
      ++pruned;
      for (Index d : around)
        if (counts[d] > 0 && --counts[d] < options.min_neighbours) queue.push_back(d);
    }
  }
  // Islands. Peeling never splits a component (a cell with at most one neighbour holds none
  // together), so after the flood fill's blocks an island is a block with few cells left.
  if (options.min_island > 1 && block.size() == static_cast<std::size_t>(nc)) {
    std::vector<Index> size;
    for (Index c = 0; c < nc; ++c)
      if (state[c] == CarveState::kept) {
        if (static_cast<std::size_t>(block[c]) >= size.size()) size.resize(block[c] + 1, 0);
        ++size[block[c]];
      }
    for (Index c = 0; c < nc; ++c)
      if (state[c] == CarveState::kept && size[block[c]] < options.min_island) {
        state[c] = CarveState::pruned;
        ++pruned;
      }
  } else if (options.min_island > 1) {
    // Components of kept cells across edges, grown by a queue like the flood fill.
    std::vector<char> seen(static_cast<std::size_t>(nc), 0);
    std::vector<Index> component;
    for (Index start = 0; start < nc; ++start) {
      if (state[start] != CarveState::kept || seen[start]) continue;
      component.assign(1, start);
      seen[start] = 1;
      for (std::size_t k = 0; k < component.size(); ++k)
        for (Index d : kept_neighbours(component[k]))
          if (!seen[d]) {
            seen[d] = 1;
            component.push_back(d);
          }
      if (static_cast<Index>(component.size()) >= options.min_island) continue;
      for (Index c : component) state[c] = CarveState::pruned;
      pruned += static_cast<Index>(component.size());
    }
  }
  return pruned;
}

}  // namespace detail

CarveResult carve_background(const Mesh& background, std::span<const std::vector<Vec2>> barriers,
                             const CarveOptions& options) {
  const detail::CarveSteps steps(background);  // first: it checks the node ids
  Index blocks = 0;
  std::vector<CarveState> state = steps.decide(barriers, options, &blocks);
  const detail::VoxelFronts fronts = steps.fronts(state);
  CarveResult result = steps.compact(std::move(state), fronts);
  result.num_blocks = blocks;
  return result;
}

CarveResult carve_with_state(const Mesh& background, std::vector<CarveState> state) {
  if (state.size() != static_cast<std::size_t>(background.num_cells()))
    throw InputError("carve_with_state", fmt::format("{} decisions for {} cells", state.size(),
                                                       background.num_cells()));
  const detail::CarveSteps steps(background);
  const detail::VoxelFronts fronts = steps.fronts(state);
  return steps.compact(std::move(state), fronts);
}

}  // namespace hymesh
