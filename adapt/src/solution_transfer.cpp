#include "hymesh/solution_transfer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <cstdint>
#include <limits>

#include "hymesh/box.hpp"
#include "hymesh/cell_rings.hpp"
#include "hymesh/error.hpp"
#include "hymesh/predicates.hpp"

namespace hymesh {

bool cell_contains(const Mesh& mesh, Index c, Vec2 p) {
  // Winding number with exact orientation tests (Sunday's crossing rule); a point on an edge is
  // reported inside so that points on shared edges are always located.
  const auto nodes = mesh.cell(c);
  int winding = 0;
  const std::size_t n = nodes.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = mesh.points[nodes[k]];
    const Vec2 b = mesh.points[nodes[(k + 1) % n]];
    const int o = orient2d(a, b, p);
    if (o == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
        std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y))
      return true;
    if (a.y <= p.y) {
      if (b.y > p.y && o > 0) ++winding;
    } else if (b.y <= p.y && o < 0) {
      --winding;
    }
  }
  return winding != 0;
}

CellLocator::CellLocator(const Mesh& mesh) : mesh_(mesh) {
  const Index nc = mesh.num_cells();
  centroid_.resize(static_cast<std::size_t>(nc));
  for (Index c = 0; c < nc; ++c) centroid_[c] = cell_centroid(mesh, c);
  for (const Vec2& p : mesh.points) bounds_.include(p);
  order_.resize(static_cast<std::size_t>(nc));
  for (Index c = 0; c < nc; ++c) order_[c] = c;
  split_axis_.assign(static_cast<std::size_t>(nc), 0);
  build_kd(0, nc);

  // Edge neighbours by sorting the undirected edges: two cells share an edge when they list
  // the same two nodes (hanging nodes are nodes of both sides, so the edges match one to one).
  struct Edge {
    Index a, b, slot;
  };
  std::vector<Edge> edges;
  edges.reserve(mesh.cell_nodes.size());
  for (Index c = 0; c < nc; ++c) {
    const auto nodes = mesh.cell(c);
    const Index n = static_cast<Index>(nodes.size());
    for (Index k = 0; k < n; ++k) {
      const Index u = nodes[k], v = nodes[(k + 1) % n];
      edges.push_back({std::min(u, v), std::max(u, v), mesh.cell_offsets[c] + k});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  std::vector<Index> slot_cell(mesh.cell_nodes.size());
  for (Index c = 0; c < nc; ++c)
    for (Index k = mesh.cell_offsets[c]; k < mesh.cell_offsets[c + 1]; ++k) slot_cell[k] = c;
  across_.assign(mesh.cell_nodes.size(), kNoCell);
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    if (edges[i].a == edges[i + 1].a && edges[i].b == edges[i + 1].b) {
      across_[edges[i].slot] = slot_cell[edges[i + 1].slot];
      across_[edges[i + 1].slot] = slot_cell[edges[i].slot];
      ++i;
    }
  }
}

void CellLocator::build_kd(Index lo, Index hi) {
  if (hi - lo <= 1) return;
  Box b;
  for (Index k = lo; k < hi; ++k) b.include(centroid_[order_[k]]);
  const int axis = b.width() >= b.height() ? 0 : 1;
  const Index mid = lo + (hi - lo) / 2;
  std::nth_element(order_.begin() + lo, order_.begin() + mid, order_.begin() + hi,
                   [&](Index x, Index y) {
                     return axis == 0 ? centroid_[x].x < centroid_[y].x
                                      : centroid_[x].y < centroid_[y].y;
                   });
  split_axis_[mid] = static_cast<char>(axis);
  build_kd(lo, mid);
  build_kd(mid + 1, hi);
}

void CellLocator::nearest_in(Index lo, Index hi, Vec2 p, Index& best, double& best_d2) const {
  if (lo >= hi) return;
  const Index mid = lo + (hi - lo) / 2;
  const Index c = order_[mid];
  const Vec2 d = centroid_[c] - p;
  const double d2 = dot(d, d);
  if (d2 < best_d2) {
    best_d2 = d2;
    best = c;
  }
  const double delta = split_axis_[mid] == 0 ? p.x - centroid_[c].x : p.y - centroid_[c].y;
  // The side holding p first; the other only if the splitting line is closer than the best.
  if (delta < 0.0) {
    nearest_in(lo, mid, p, best, best_d2);
    if (delta * delta < best_d2) nearest_in(mid + 1, hi, p, best, best_d2);
  } else {
    nearest_in(mid + 1, hi, p, best, best_d2);
    if (delta * delta < best_d2) nearest_in(lo, mid, p, best, best_d2);
  }
}

Index CellLocator::nearest(Vec2 p) const {
  Index best = kNoCell;
  double best_d2 = std::numeric_limits<double>::infinity();
  nearest_in(0, mesh_.num_cells(), p, best, best_d2);
  return best;
}

namespace {
constexpr Index kWalkFailed = -2;
constexpr std::size_t kBoundarySearchCells = 64;
}  // namespace

Index CellLocator::walk(Index start, Vec2 p) const {
  // Visibility walk (after Devillers, Pion and Teillaud's "Walking in a triangulation"): leave
  // through an edge with p strictly outside it. On meshes that are not Delaunay a fixed choice
  // among several such edges can cycle, so the first edge tried rotates with a small
  // pseudo-random sequence (the stochastic walk), which makes cycles vanishingly unlikely; a
  // step cap still bounds the work, and a walk that ends at the boundary reports p outside.
  std::uint32_t state = 2463534242u;
  Index c = start;
  const Index max_steps = 64 + 4 * static_cast<Index>(std::sqrt(static_cast<double>(mesh_.num_cells())));
  for (Index step = 0; step < max_steps; ++step) {
    const auto nodes = mesh_.cell(c);
    const Index n = static_cast<Index>(nodes.size());
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    const Index first = static_cast<Index>(state % static_cast<std::uint32_t>(n));
    Index next = kNoCell;
    bool outside = false;
    for (Index i = 0; i < n; ++i) {
      const Index k = (first + i) % n;
      const Vec2 a = mesh_.points[nodes[k]], b = mesh_.points[nodes[(k + 1) % n]];
      if (orient2d(a, b, p) < 0) {
        outside = true;
        const Index other = across_[mesh_.cell_offsets[c] + k];
        if (other != kNoCell) {
          next = other;
          break;
        }
      }
    }
    if (!outside) return cell_contains(mesh_, c, p) ? c : kWalkFailed;
    if (next == kNoCell) return kNoCell;  // only boundary edges face p
    c = next;
  }
  return kWalkFailed;
}

Index CellLocator::locate(Vec2 p) const {
  if (mesh_.num_cells() == 0) return kNoCell;
  if (p.x < bounds_.lo.x || p.x > bounds_.hi.x || p.y < bounds_.lo.y || p.y > bounds_.hi.y)
    return kNoCell;
  const Index start = nearest(p);
  if (cell_contains(mesh_, start, p)) return start;
  const Index found = walk(start, p);
  if (found >= 0) return found;
  // The walk reached the boundary with p beyond it: p is outside, unless the boundary it met is
  // a concave part between the start and p; the face neighbours around the start (a few rings)
  // decide that case without a scan of the mesh.
  if (found == kNoCell) {
    std::vector<Index> queue{start};
    for (std::size_t q = 0; q < queue.size() && queue.size() < kBoundarySearchCells; ++q) {
      const Index c = queue[q];
      for (Index k = mesh_.cell_offsets[c]; k < mesh_.cell_offsets[c + 1]; ++k) {
        const Index o = across_[k];
        if (o == kNoCell || std::find(queue.begin(), queue.end(), o) != queue.end()) continue;
        if (cell_contains(mesh_, o, p)) return o;
        queue.push_back(o);
      }
    }
    return kNoCell;
  }
  // The walk gave up (a cycle through cells that are not convex, never seen on the loop's
  // meshes): every cell decides, so that a point in the mesh is never reported outside.
  for (Index c = 0; c < mesh_.num_cells(); ++c)
    if (cell_contains(mesh_, c, p)) return c;
  return kNoCell;
}

namespace {
// Least-squares gradients of each component over the vertex ring of each cell (unweighted),
// used for the linear reconstruction inside each source cell, each scaled down so that the
// reconstruction stays within the values of the cell and its ring at the cell's own vertices
// (Barth-Jespersen limiting, one factor per component). The vertex ring, unlike the face
// neighbours, gives corner cells enough independent directions. Without the limit, the steep
// gradients across a shock overshoot: a transferred state with a near-zero pressure where the
// new mesh puts a small cell at the shock is a worse start than the plain cell value.
std::vector<double> limited_gradients(const Mesh& mesh, std::span<const double> values, int k,
                                      std::span<const Vec2> centroid) {
  const Index nc = mesh.num_cells();
  const NodeCells n2c = build_node_cells(mesh);
  std::vector<char> seen(nc, 0);
  std::vector<Index> ring;
  std::vector<double> grad(static_cast<std::size_t>(nc) * k * 2, 0.0);
  for (Index c = 0; c < nc; ++c) {
    ring.clear();
    vertex_ring(mesh, n2c, c, seen, ring);
    Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
    for (Index j : ring) {
      const Vec2 d = centroid[j] - centroid[c];
      ata(0, 0) += d.x * d.x;
      ata(0, 1) += d.x * d.y;
      ata(1, 1) += d.y * d.y;
    }
    ata(1, 0) = ata(0, 1);
    if (ring.size() < 2 || std::fabs(ata.determinant()) <= 1e-14 * ata.squaredNorm()) continue;
    const Eigen::Matrix2d inv = ata.inverse();
    for (int q = 0; q < k; ++q) {
      const double uc = values[c * k + q];
      Eigen::Vector2d atb = Eigen::Vector2d::Zero();
      double lo = uc, hi = uc;
      for (Index j : ring) {
        const Vec2 d = centroid[j] - centroid[c];
        const double uj = values[j * k + q];
        atb += (uj - uc) * Eigen::Vector2d(d.x, d.y);
        lo = std::min(lo, uj);
        hi = std::max(hi, uj);
      }
      const Eigen::Vector2d g = inv * atb;
      double phi = 1.0;
      for (Index v : mesh.cell(c)) {
        const Vec2 d = mesh.points[v] - centroid[c];
        const double du = g(0) * d.x + g(1) * d.y;
        if (du > hi - uc) phi = std::min(phi, (hi - uc) / du);
        else if (du < lo - uc) phi = std::min(phi, (lo - uc) / du);
      }
      phi = std::max(phi, 0.0);
      grad[(c * k + q) * 2] = phi * g(0);
      grad[(c * k + q) * 2 + 1] = phi * g(1);
    }
  }
  return grad;
}
}  // namespace

std::vector<double> transfer_cell_field(const Mesh& source, std::span<const double> values,
                                        int components, const Mesh& target, TransferStats* stats) {
  const Index ns = source.num_cells();
  if (components < 1 || values.size() != static_cast<std::size_t>(ns) * components)
    throw InputError("solution transfer",
                     fmt::format("{} values for {} cells of {} components", values.size(), ns,
                                 components));
  if (ns == 0) throw InputError("solution transfer", "the source mesh has no cells");
  std::vector<Vec2> centroid(ns);
  for (Index c = 0; c < ns; ++c) centroid[c] = cell_centroid(source, c);
  const auto grad = limited_gradients(source, values, components, centroid);
  const CellLocator locator(source);

  const Index nt = target.num_cells();
  std::vector<double> out(static_cast<std::size_t>(nt) * components);
  TransferStats s;
  for (Index t = 0; t < nt; ++t) {
    const Vec2 p = cell_centroid(target, t);
    Index c = locator.locate(p);
    const bool inside = c != kNoCell;
    if (inside) {
      ++s.located;
    } else {
      c = locator.nearest(p);
      ++s.nearest;
    }
    const Vec2 d = inside ? p - centroid[c] : Vec2{};
    for (int q = 0; q < components; ++q)
      out[t * components + q] = values[c * components + q] + grad[(c * components + q) * 2] * d.x +
                                grad[(c * components + q) * 2 + 1] * d.y;
  }
  if (stats) *stats = s;
  return out;
}

}  // namespace hymesh
