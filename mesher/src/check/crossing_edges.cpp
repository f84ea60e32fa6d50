// Crossing edges of a mesh (find_crossing_edges, count_crossing_edges of validity.hpp).
#include "hymesh/validity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <omp.h>

#include "hymesh/predicates.hpp"
#include "validity_keys.hpp"

namespace hymesh {

using detail::bits_for;
using detail::edge_key;
using detail::radix_sort;

// Crossing edges: a bounding-volume hierarchy over the edges' boxes and a self-join of it.
//
// The edges are ordered along a Morton (Z-order) curve of their box centres and the hierarchy
// halves that order: a node's edges are contiguous in memory and its box is the union of its
// children's, so the build is two radix sorts and one linear pass. The thin, long edges of a
// viscous stack still fall into thin nodes. Instead of one query from the root per edge, the
// tree is joined with itself: a pair of nodes whose boxes overlap descends into its children,
// so every pair of leaves is met once and every edge pair is tested once. The join's top pairs
// are handed to the OpenMP threads; the count does not depend on their number.

namespace {

struct Box {
  double xmin, xmax, ymin, ymax;
  bool overlaps(const Box& o) const {
    return xmin <= o.xmax && o.xmin <= xmax && ymin <= o.ymax && o.ymin <= ymax;
  }
  void grow(const Box& o) {
    xmin = std::min(xmin, o.xmin);
    xmax = std::max(xmax, o.xmax);
    ymin = std::min(ymin, o.ymin);
    ymax = std::max(ymax, o.ymax);
  }
};

struct EdgeRef {
  Index a, b;  // a < b
  Box box;
};

// Spreads the low 32 bits of v to the even bits of the result.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}

constexpr Index kLeafSize = 8;

class EdgeHierarchy {
public:
  // Reorders `edges` along the Morton curve and builds the hierarchy over them.
  explicit EdgeHierarchy(std::vector<EdgeRef>& edges) : edges_(edges) {
    const std::size_t n = edges.size();
    Box all = edges[0].box;
    for (const EdgeRef& e : edges) all.grow(e.box);
    // Morton code in the high bits, the edge's position in the low bits (ties by position).
    const int index_bits = bits_for(n - 1);
    const int axis_bits = std::min(31, (64 - index_bits) / 2);
    const double cells = std::ldexp(1.0, axis_bits) - 1.0;
    const double sx = all.xmax > all.xmin ? cells / (all.xmax - all.xmin) : 0.0;
    const double sy = all.ymax > all.ymin ? cells / (all.ymax - all.ymin) : 0.0;
    std::vector<std::uint64_t> keys(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Box& b = edges[k].box;
      const auto qx = static_cast<std::uint64_t>((0.5 * (b.xmin + b.xmax) - all.xmin) * sx);
      const auto qy = static_cast<std::uint64_t>((0.5 * (b.ymin + b.ymax) - all.ymin) * sy);
      keys[k] = ((spread_bits(qx) | (spread_bits(qy) << 1)) << index_bits) | k;
    }
    radix_sort(keys, 2 * axis_bits + index_bits);
    std::vector<EdgeRef> sorted(n);
    const std::uint64_t mask = (std::uint64_t{1} << index_bits) - 1;
    for (std::size_t k = 0; k < n; ++k) sorted[k] = edges[keys[k] & mask];
    edges.swap(sorted);
    nodes_.reserve(4 * n / kLeafSize + 2);
    nodes_.push_back({});
    build(0, 0, static_cast<Index>(n));
  }

  // Calls leaves(A, B) for every pair of leaf nodes (A == B included) whose boxes overlap, each
  // unordered pair once, spread over the OpenMP threads; leaves(A, B) returns a count, summed.
  template <class LeafPair>
  Index self_join(LeafPair&& leaves) const {
    // Pairs of nodes of at most `small` edges each become the threads' work items.
    const Index small = std::max<Index>(4 * kLeafSize, num_edges() / 256);
    std::vector<std::array<Index, 2>> work;
    split_join(0, 0, small, work);
    const auto nw = static_cast<std::int64_t>(work.size());
    Index total = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : total)
    for (std::int64_t w = 0; w < nw; ++w)
      total += join(work[static_cast<std::size_t>(w)][0], work[static_cast<std::size_t>(w)][1], leaves);
    return total;
  }

  struct Node {
    Box box;
    Index first, count;  // edges [first, first + count)
    Index left;          // children left and left + 1; -1 for a leaf
  };
  const Node& node(Index k) const { return nodes_[static_cast<std::size_t>(k)]; }

private:
  Index num_edges() const { return static_cast<Index>(edges_.size()); }

  void build(Index id, Index first, Index last) {
    if (last - first <= kLeafSize) {
      Box box = edges_[static_cast<std::size_t>(first)].box;
      for (Index i = first + 1; i < last; ++i) box.grow(edges_[static_cast<std::size_t>(i)].box);
      nodes_[static_cast<std::size_t>(id)] = {box, first, last - first, -1};
      return;
    }
    const auto left = static_cast<Index>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    const Index mid = first + (last - first) / 2;
    build(left, first, mid);
    build(left + 1, mid, last);
    Box box = nodes_[static_cast<std::size_t>(left)].box;
    box.grow(nodes_[static_cast<std::size_t>(left) + 1].box);
    nodes_[static_cast<std::size_t>(id)] = {box, first, last - first, left};
  }

  // The join of a with b (a == b: a with itself) down to pairs of nodes of at most `small`
  // edges, which are listed instead of joined.
  void split_join(Index a, Index b, Index small, std::vector<std::array<Index, 2>>& out) const {
    const Node& A = node(a);
    const Node& B = node(b);
    if (!A.box.overlaps(B.box)) return;
    if ((A.count <= small && B.count <= small) || (A.left < 0 && B.left < 0)) {
      out.push_back({a, b});
      return;
    }
    if (a == b) {
      split_join(A.left, A.left, small, out);
      split_join(A.left, A.left + 1, small, out);
      split_join(A.left + 1, A.left + 1, small, out);
    } else if (B.left < 0 || (A.left >= 0 && A.count >= B.count)) {
      split_join(A.left, b, small, out);
      split_join(A.left + 1, b, small, out);
    } else {
      split_join(a, B.left, small, out);
      split_join(a, B.left + 1, small, out);
    }
  }

  template <class LeafPair>
  Index join(Index a, Index b, LeafPair& leaves) const {
    const Node& A = node(a);
    const Node& B = node(b);
    if (!A.box.overlaps(B.box)) return 0;
    if (A.left < 0 && B.left < 0) return leaves(A, B, a == b);
    if (a == b)
      return join(A.left, A.left, leaves) + join(A.left, A.left + 1, leaves) +
             join(A.left + 1, A.left + 1, leaves);
    if (B.left < 0 || (A.left >= 0 && A.count >= B.count))
      return join(A.left, b, leaves) + join(A.left + 1, b, leaves);
    return join(a, B.left, leaves) + join(a, B.left + 1, leaves);
  }

  const std::vector<EdgeRef>& edges_;
  std::vector<Node> nodes_;
};

bool edges_meet(const Mesh& mesh, const EdgeRef& e, const EdgeRef& f) {
  // Sharing a node: they meet elsewhere only when collinear and on the same side of that node.
  Index shared = -1, e_other = -1, f_other = -1;
  if (e.a == f.a) { shared = e.a; e_other = e.b; f_other = f.b; }
  else if (e.a == f.b) { shared = e.a; e_other = e.b; f_other = f.a; }
  else if (e.b == f.a) { shared = e.b; e_other = e.a; f_other = f.b; }
  else if (e.b == f.b) { shared = e.b; e_other = e.a; f_other = f.a; }
  if (shared >= 0) {
    const Vec2 s = mesh.points[shared], u = mesh.points[e_other], v = mesh.points[f_other];
    // The cheap half of the test first: most edges at a node turn away from each other.
    return dot(u - s, v - s) > 0.0 && orient2d(s, u, v) == 0;
  }
  return segments_intersect(mesh.points[e.a], mesh.points[e.b], mesh.points[f.a], mesh.points[f.b]);
}

bool lower_edge(const EdgeRef& e, const EdgeRef& f) { return e.a < f.a || (e.a == f.a && e.b < f.b); }

// The `limit` smallest pairs seen, in order: the same list for any split of the work.
class SmallestPairs {
public:
  explicit SmallestPairs(std::size_t limit) : limit_(limit) {}
  void add(const std::array<Index, 4>& p) {
    if (limit_ == 0) return;
    pairs_.push_back(p);
    if (pairs_.size() >= 4 * limit_) trim();
  }
  void merge(const SmallestPairs& o) {
    pairs_.insert(pairs_.end(), o.pairs_.begin(), o.pairs_.end());
    trim();
  }
  std::vector<std::array<Index, 4>> take() {
    trim();
    return std::move(pairs_);
  }

private:
  void trim() {
    std::sort(pairs_.begin(), pairs_.end());
    if (pairs_.size() > limit_) pairs_.resize(limit_);
  }
  std::size_t limit_;
  std::vector<std::array<Index, 4>> pairs_;
};

}  // namespace

CrossingReport find_crossing_edges(const Mesh& mesh, std::size_t max_listed) {
  CrossingReport report;
  // Unique undirected edges of the cells and the boundary.
  std::vector<std::uint64_t> keys;
  keys.reserve(mesh.cell_nodes.size() + mesh.boundary.size());
  const Index np = mesh.num_points();
  const auto valid = [&](Index v) {
    return v >= 0 && v < np && std::isfinite(mesh.points[v].x) && std::isfinite(mesh.points[v].y);
  };
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const auto nodes = mesh.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Index a = nodes[i], b = nodes[(i + 1) % nodes.size()];
      if (a != b && valid(a) && valid(b)) keys.push_back(edge_key(a, b));
    }
  }
  for (const auto& e : mesh.boundary)
    if (e.a != e.b && valid(e.a) && valid(e.b)) keys.push_back(edge_key(e.a, e.b));
  radix_sort(keys, 32 + bits_for(static_cast<std::uint64_t>(std::max<Index>(np, 1) - 1)));
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  if (keys.size() < 2) return report;

  std::vector<EdgeRef> edges(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k) {
    EdgeRef& e = edges[k];
    e.a = static_cast<Index>(keys[k] >> 32);
    e.b = static_cast<Index>(keys[k] & 0xffffffffu);
    const Vec2 p = mesh.points[e.a], q = mesh.points[e.b];
    e.box = {std::min(p.x, q.x), std::max(p.x, q.x), std::min(p.y, q.y), std::max(p.y, q.y)};
  }
  std::vector<std::uint64_t>().swap(keys);
  const EdgeHierarchy tree(edges);

  std::vector<SmallestPairs> listed;
#pragma omp parallel
  {
#pragma omp single
    listed.assign(static_cast<std::size_t>(omp_get_num_threads()), SmallestPairs(max_listed));
  }
  const auto test = [&](const EdgeRef& e, const EdgeRef& f) -> Index {
    if (!e.box.overlaps(f.box)) return 0;
    // The lower edge (by node ids) first, as one query per edge in id order would see them.
    const bool ef = lower_edge(e, f);
    const EdgeRef& lo = ef ? e : f;
    const EdgeRef& hi = ef ? f : e;
    if (!edges_meet(mesh, lo, hi)) return 0;
    if (max_listed > 0)
      listed[static_cast<std::size_t>(omp_get_thread_num())].add({lo.a, lo.b, hi.a, hi.b});
    return 1;
  };
  report.count = tree.self_join([&](const EdgeHierarchy::Node& A, const EdgeHierarchy::Node& B,
                                    bool same) -> Index {
    Index found = 0;
    if (same) {
      for (Index i = A.first; i < A.first + A.count; ++i) {
        const EdgeRef& e = edges[static_cast<std::size_t>(i)];
        for (Index j = i + 1; j < A.first + A.count; ++j)
          found += test(e, edges[static_cast<std::size_t>(j)]);
      }
      return found;
    }
    // Only the edges of each leaf that reach the other leaf's box can meet its edges.
    Index near_a[kLeafSize], near_b[kLeafSize];
    int na = 0, nb = 0;
    for (Index i = A.first; i < A.first + A.count; ++i)
      if (edges[static_cast<std::size_t>(i)].box.overlaps(B.box)) near_a[na++] = i;
    if (na == 0) return 0;
    for (Index j = B.first; j < B.first + B.count; ++j)
      if (edges[static_cast<std::size_t>(j)].box.overlaps(A.box)) near_b[nb++] = j;
    for (int i = 0; i < na; ++i) {
      const EdgeRef& e = edges[static_cast<std::size_t>(near_a[i])];
      for (int j = 0; j < nb; ++j) found += test(e, edges[static_cast<std::size_t>(near_b[j])]);
    }
    return found;
  });
  SmallestPairs all(max_listed);
  for (const SmallestPairs& p : listed) all.merge(p);
  report.pairs = all.take();
  return report;
}

Index count_crossing_edges(const Mesh& mesh) { return find_crossing_edges(mesh, 0).count; }

}  // namespace hymesh
