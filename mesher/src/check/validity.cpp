#include "hymesh/validity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <limits>
#include <unordered_map>

#include <omp.h>

#include "hymesh/predicates.hpp"

namespace hymesh {

namespace {

constexpr std::size_t kMaxListed = 20;
constexpr double kNearDuplicate = 1e-12;  // relative to the bounding-box diagonal

inline std::uint64_t edge_key(Index a, Index b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

class ProblemList {
public:
  explicit ProblemList(ValidityReport& r) : r_(r) {}
  template <typename... Args>
  void add(fmt::format_string<Args...> f, Args&&... args) {
    ++r_.problems_total;
    if (r_.problems.size() < kMaxListed) r_.problems.push_back(fmt::format(f, std::forward<Args>(args)...));
  }

private:
  ValidityReport& r_;
};

enum class CellStatus : std::uint8_t {
  ok,
  bad_index,       // a node id out of range
  too_few,         // fewer than three nodes
  repeated_node,   // a node id appears twice
  zero_edge,       // two consecutive nodes at the same place
  fold,            // two consecutive edges run back over each other (a spike)
  self_intersect,  // two non-adjacent edges touch or cross (bow-tie)
  collinear,       // all nodes on one line
  clockwise,       // a simple polygon wound clockwise
};

struct CellCheck {
  CellStatus status = CellStatus::ok;
  int i = -1, j = -1;  // local positions that show the problem (nodes or edges)
};

CellCheck check_cell(const Mesh& mesh, Index c, std::vector<Vec2>& p) {
  const auto nodes = mesh.cell(c);
  const int n = static_cast<int>(nodes.size());
  if (n < 3) return {CellStatus::too_few};
  for (int i = 0; i < n; ++i)
    if (nodes[i] < 0 || nodes[i] >= mesh.num_points()) return {CellStatus::bad_index, i};
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (nodes[i] == nodes[j]) return {CellStatus::repeated_node, i, j};
  p.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p[i] = mesh.points[nodes[i]];
  for (int i = 0; i < n; ++i)
    if (p[i] == p[(i + 1) % n]) return {CellStatus::zero_edge, i, (i + 1) % n};
  // Consecutive edges meet at node i; they overlap when the node turns back on a straight line.
  for (int i = 0; i < n; ++i) {
    const Vec2 a = p[(i + n - 1) % n], b = p[i], cc = p[(i + 1) % n];
    if (orient2d(a, b, cc) == 0 && dot(a - b, cc - b) > 0.0) return {CellStatus::fold, i};
  }
  // Non-adjacent edges must not share any point (closed segments): this catches bow-ties, figure
  // eights and polygons touching themselves at a node.
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_intersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
        return {CellStatus::self_intersect, i, j};
    }
  // A simple polygon's orientation is that of its lowest-leftmost corner, which is strictly convex.
  int k = 0;
  for (int i = 1; i < n; ++i)
    if (p[i].y < p[k].y || (p[i].y == p[k].y && p[i].x < p[k].x)) k = i;
  const int s = orient2d(p[(k + n - 1) % n], p[k], p[(k + 1) % n]);
  if (s == 0) return {CellStatus::collinear};
  if (s < 0) return {CellStatus::clockwise};
  return {};
}

// Neumaier's compensated sum: the total area of 10^6 cells stays accurate far below the 1e-10
// tolerance of ok().
struct CompensatedSum {
  double sum = 0.0, comp = 0.0;
  void add(double v) {
    const double t = sum + v;
    if (std::abs(sum) >= std::abs(v))
      comp += (sum - t) + v;
    else
      comp += (v - t) + sum;
    sum = t;
  }
  double value() const { return sum + comp; }
};

int bits_for(std::uint64_t max_value) {
  int b = 0;
  while (b < 64 && (max_value >> b) != 0) ++b;
  return b;
}

// Stable sort of items by key(item), whose set bits all lie below bit `bits`:
// least-significant-digit radix sort, 11 bits per pass (a comparison sort of the 4e6 edges of a
// 10^6-cell mesh costs several times more).
template <class T, class Key>
void radix_sort(std::vector<T>& items, int bits, Key&& key) {
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  std::vector<T> tmp(items.size());
  std::vector<std::size_t> start(kBuckets + 1);
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::fill(start.begin(), start.end(), 0);
    for (const T& t : items) ++start[((key(t) >> shift) & (kBuckets - 1)) + 1];
    for (std::size_t d = 0; d < kBuckets; ++d) start[d + 1] += start[d];
    for (const T& t : items) tmp[start[(key(t) >> shift) & (kBuckets - 1)]++] = t;
    items.swap(tmp);
  }
}

void radix_sort(std::vector<std::uint64_t>& keys, int bits) {
  radix_sort(keys, bits, [](std::uint64_t k) { return k; });
}

void check_structure(const Mesh& mesh, ValidityReport& r, ProblemList& problems, bool& usable) {
  usable = true;
  if (mesh.cell_offsets.empty() || mesh.cell_offsets.front() != 0 ||
      mesh.cell_offsets.back() != static_cast<Index>(mesh.cell_nodes.size())) {
    ++r.structure_errors;
    problems.add("cell offsets do not start at 0 and end at the node-list size ({})",
                 mesh.cell_nodes.size());
    usable = false;
    return;
  }
  for (std::size_t c = 0; c + 1 < mesh.cell_offsets.size(); ++c)
    if (mesh.cell_offsets[c + 1] < mesh.cell_offsets[c]) {
      ++r.structure_errors;
      problems.add("cell offsets decrease at cell {}", c);
      usable = false;
      return;
    }
  if (mesh.num_cells() == 0) {
    ++r.structure_errors;
    problems.add("the mesh has no cells");
  }
  if (mesh.cell_region.size() != static_cast<std::size_t>(mesh.num_cells())) {
    ++r.structure_errors;
    problems.add("{} region tags for {} cells", mesh.cell_region.size(), mesh.num_cells());
  }
  for (Index v = 0; v < mesh.num_points(); ++v)
    if (!std::isfinite(mesh.points[v].x) || !std::isfinite(mesh.points[v].y)) {
      ++r.structure_errors;
      problems.add("point {} has a non-finite coordinate ({}, {})", v, mesh.points[v].x,
                   mesh.points[v].y);
    }
  for (std::size_t k = 0; k < mesh.boundary.size(); ++k) {
    const auto& e = mesh.boundary[k];
    if (e.a < 0 || e.a >= mesh.num_points() || e.b < 0 || e.b >= mesh.num_points() || e.a == e.b) {
      ++r.structure_errors;
      problems.add("boundary edge {} has bad nodes {} -> {}", k, e.a, e.b);
    } else if (e.marker < 0 || e.marker >= static_cast<int>(mesh.markers.size())) {
      ++r.structure_errors;
      problems.add("boundary edge {} ({} -> {}) has marker id {}, but there are {} markers", k, e.a,
                   e.b, e.marker, mesh.markers.size());
    }
  }
}

void check_cells(const Mesh& mesh, ValidityReport& r, ProblemList& problems,
                 std::vector<std::uint8_t>& cell_ok) {
  const Index nc = mesh.num_cells();
  std::vector<CellCheck> checks(static_cast<std::size_t>(nc));
  std::vector<double> areas(static_cast<std::size_t>(nc), 0.0);
#pragma omp parallel
  {
    std::vector<Vec2> p;
#pragma omp for schedule(static)
    for (Index c = 0; c < nc; ++c) {
      checks[c] = check_cell(mesh, c, p);
      if (checks[c].status != CellStatus::bad_index && checks[c].status != CellStatus::too_few)
        areas[c] = cell_area(mesh, c);
    }
  }
  cell_ok.assign(static_cast<std::size_t>(nc), 1);
  CompensatedSum total;
  for (Index c = 0; c < nc; ++c) {
    const auto nodes = mesh.cell(c);
    const CellCheck& k = checks[c];
    const auto node = [&](int i) { return nodes[static_cast<std::size_t>(i)]; };
    total.add(areas[c]);
    switch (k.status) {
      case CellStatus::ok: break;
      case CellStatus::bad_index:
        ++r.structure_errors;
        cell_ok[c] = 0;
        problems.add("cell {} refers to node {}, but there are {} points", c, node(k.i),
                     mesh.num_points());
        break;
      case CellStatus::too_few:
        ++r.degenerate_cells;
        cell_ok[c] = 0;
        problems.add("cell {} has {} nodes", c, nodes.size());
        break;
      case CellStatus::repeated_node:
        ++r.degenerate_cells;
        problems.add("cell {} uses node {} twice", c, node(k.i));
        break;
      case CellStatus::zero_edge:
        ++r.degenerate_cells;
        problems.add("cell {} has a zero-length edge {}-{} (nodes at the same place)", c,
                     node(k.i), node(k.j));
        break;
      case CellStatus::fold:
        ++r.degenerate_cells;
        problems.add("cell {} folds back on itself at node {}", c, node(k.i));
        break;
      case CellStatus::self_intersect:
        ++r.degenerate_cells;
        problems.add("cell {} is not a simple polygon: edges {}-{} and {}-{} intersect (bow-tie)", c,
                     node(k.i), node((k.i + 1) % static_cast<int>(nodes.size())), node(k.j),
                     node((k.j + 1) % static_cast<int>(nodes.size())));
        break;
      case CellStatus::collinear:
        ++r.degenerate_cells;
        problems.add("cell {} has all its nodes on one line", c);
        break;
      case CellStatus::clockwise:
        ++r.clockwise_cells;
        problems.add("cell {} is clockwise (area {:.6g})", c, areas[c]);
        break;
    }
    if (cell_ok[c] && !(areas[c] > 0.0)) {
      ++r.negative_cells;
      if (k.status == CellStatus::ok)
        problems.add("cell {} is counter-clockwise but its computed area is {:.6g}", c, areas[c]);
    }
  }
  r.cell_area = total.value();
}

void check_edges(const Mesh& mesh, ValidityReport& r, ProblemList& problems,
                 const std::vector<std::uint8_t>& cell_ok) {
  struct Half {
    std::uint64_t key;
    Index cell;  // cell id, or boundary edge id for marked edges
    Index a;     // from node, gives the direction
    bool operator<(const Half& o) const { return key < o.key || (key == o.key && cell < o.cell); }
  };
  std::vector<Half> half;
  half.reserve(mesh.cell_nodes.size());
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    if (!cell_ok[c]) continue;
    const auto nodes = mesh.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const Index a = nodes[i], b = nodes[(i + 1) % nodes.size()];
      if (a != b) half.push_back({edge_key(a, b), c, a});
    }
  }
  std::vector<Half> marked;
  marked.reserve(mesh.boundary.size());
  for (std::size_t k = 0; k < mesh.boundary.size(); ++k) {
    const auto& e = mesh.boundary[k];
    if (e.a < 0 || e.a >= mesh.num_points() || e.b < 0 || e.b >= mesh.num_points() || e.a == e.b)
      continue;
    marked.push_back({edge_key(e.a, e.b), static_cast<Index>(k), e.a});
  }
  // By key, then cell (both lists are in cell / edge order, and the sort is stable).
  const int node_bits = bits_for(static_cast<std::uint64_t>(std::max<Index>(mesh.num_points(), 1) - 1));
  const auto packed = [node_bits](const Half& h) { return (h.key >> 32 << node_bits) | (h.key & 0xffffffffu); };
  radix_sort(half, 2 * node_bits, packed);
  radix_sort(marked, 2 * node_bits, packed);

  const auto marker_name = [&](Index k) -> std::string {
    const int m = mesh.boundary[k].marker;
    return m >= 0 && m < static_cast<int>(mesh.markers.size()) ? mesh.markers[m] : "?";
  };
  const auto other = [](const Half& h) {
    const auto lo = static_cast<Index>(h.key >> 32), hi = static_cast<Index>(h.key & 0xffffffffu);
    return h.a == lo ? hi : lo;
  };

  std::size_t i = 0, j = 0;
  while (i < half.size() || j < marked.size()) {
    const std::uint64_t key = (j >= marked.size() || (i < half.size() && half[i].key <= marked[j].key))
                                  ? half[i].key
                                  : marked[j].key;
    std::size_t i1 = i, j1 = j;
    while (i1 < half.size() && half[i1].key == key) ++i1;
    while (j1 < marked.size() && marked[j1].key == key) ++j1;
    const std::size_t m = i1 - i, mb = j1 - j;
    if (m > 2) {
      ++r.nonmanifold_edges;
      problems.add("edge {}-{} is used by {} cells ({}, {}, {}{})", half[i].a, other(half[i]), m,
                   half[i].cell, half[i + 1].cell, half[i + 2].cell, m > 3 ? ", ..." : "");
    } else if (m == 2) {
      if (half[i].a == half[i + 1].a) {
        ++r.nonmanifold_edges;
        problems.add("edge {}->{} runs the same direction in cells {} and {}", half[i].a,
                     other(half[i]), half[i].cell, half[i + 1].cell);
      }
      if (mb > 0) {
        ++r.open_boundary_edges;
        problems.add("boundary edge {}->{} ({}) lies between cells {} and {}", marked[j].a,
                     other(marked[j]), marker_name(marked[j].cell), half[i].cell, half[i + 1].cell);
      }
    } else if (m == 1) {
      if (mb == 0) {
        ++r.open_boundary_edges;
        problems.add("edge {}->{} of cell {} has no neighbour and is not a marked boundary edge",
                     half[i].a, other(half[i]), half[i].cell);
      } else if (marked[j].a != half[i].a) {
        ++r.open_boundary_edges;
        problems.add("boundary edge {}->{} ({}) runs against cell {}: the domain must be on its left",
                     marked[j].a, other(marked[j]), marker_name(marked[j].cell), half[i].cell);
      }
    } else if (mb > 0) {
      ++r.open_boundary_edges;
      problems.add("boundary edge {}->{} ({}) belongs to no cell", marked[j].a, other(marked[j]),
                   marker_name(marked[j].cell));
    }
    if (mb > 1) {
      ++r.open_boundary_edges;
      problems.add("boundary edge {}-{} is marked {} times ({} and {})", marked[j].a,
                   other(marked[j]), mb, marker_name(marked[j].cell), marker_name(marked[j + 1].cell));
    }
    i = i1;
    j = j1;
  }

  // Closed loops: every boundary node is entered as often as it is left.
  std::vector<std::array<std::int32_t, 2>> degree(static_cast<std::size_t>(mesh.num_points()), {0, 0});
  for (const Half& h : marked) {
    ++degree[static_cast<std::size_t>(h.a)][1];
    ++degree[static_cast<std::size_t>(other(h))][0];
  }
  for (Index v = 0; v < mesh.num_points(); ++v)
    if (degree[v][0] != degree[v][1]) {
      ++r.open_boundary_edges;
      problems.add("boundary node {} is entered by {} and left by {} boundary edges: the boundary "
                   "loops are not closed",
                   v, degree[v][0], degree[v][1]);
    }

  // Area enclosed by the loops, relative to the bounding-box centre to limit round-off.
  if (!marked.empty()) {
    Vec2 lo = mesh.points[marked[0].a], hi = lo;
    for (const Half& h : marked) {
      const Vec2 p = mesh.points[h.a];
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    const Vec2 o = 0.5 * (lo + hi);
    CompensatedSum twice;
    for (const auto& e : mesh.boundary) {
      if (e.a < 0 || e.a >= mesh.num_points() || e.b < 0 || e.b >= mesh.num_points()) continue;
      twice.add(cross(mesh.points[e.a] - o, mesh.points[e.b] - o));
    }
    r.boundary_area = 0.5 * twice.value();
  } else if (mesh.num_cells() > 0) {
    problems.add("the mesh has no marked boundary edges");
  }
}

void check_points(const Mesh& mesh, ValidityReport& r, ProblemList& problems) {
  const Index np = mesh.num_points();
  if (np < 2) return;
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi = -lo;
  for (const Vec2& p : mesh.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const double diag = norm(hi - lo);
  const double tol = kNearDuplicate * diag;
  // Bin the points on a grid of spacing tol: a near-duplicate pair lies in neighbouring bins.
  // With tol == 0 (all points equal) every point falls in bin (0, 0).
  struct Binned {
    std::int64_t ix, iy;
    Index v;
    bool operator<(const Binned& o) const {
      return ix < o.ix || (ix == o.ix && (iy < o.iy || (iy == o.iy && v < o.v)));
    }
  };
  std::vector<Binned> bins;
  bins.reserve(static_cast<std::size_t>(np));
  for (Index v = 0; v < np; ++v) {
    const Vec2 p = mesh.points[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const auto ix = tol > 0.0 ? static_cast<std::int64_t>(std::floor((p.x - lo.x) / tol)) : 0;
    const auto iy = tol > 0.0 ? static_cast<std::int64_t>(std::floor((p.y - lo.y) / tol)) : 0;
    bins.push_back({ix, iy, v});
  }
  std::sort(bins.begin(), bins.end());
  std::vector<std::uint8_t> flagged(static_cast<std::size_t>(np), 0);
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const Binned& b = bins[k];
    const Vec2 p = mesh.points[b.v];
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      // Scan the bins (b.ix + dx, b.iy - 1 .. b.iy + 1).
      const Binned first{b.ix + dx, b.iy - 1, std::numeric_limits<Index>::min()};
      for (auto it = std::lower_bound(bins.begin(), bins.end(), first);
           it != bins.end() && it->ix == b.ix + dx && it->iy <= b.iy + 1; ++it) {
        if (it->v <= b.v) continue;  // each pair once, from its smaller id
        const Vec2 q = mesh.points[it->v];
        if (q == p) {
          if (!flagged[it->v]) ++r.duplicate_points;
          flagged[it->v] = 1;
          problems.add("points {} and {} coincide at ({}, {})", b.v, it->v, p.x, p.y);
        } else if (norm(q - p) <= tol) {
          if (!flagged[it->v]) {
            ++r.duplicate_points;
            ++r.near_duplicate_points;
          }
          flagged[it->v] = 1;
          problems.add("points {} and {} are {:.3g} apart (near-duplicates; tolerance {:.3g})", b.v,
                       it->v, norm(q - p), tol);
        }
      }
    }
  }
}

}  // namespace

bool ValidityReport::ok(double area_tol) const {
  return negative_cells == 0 && clockwise_cells == 0 && degenerate_cells == 0 &&
         duplicate_points == 0 && nonmanifold_edges == 0 && open_boundary_edges == 0 &&
         structure_errors == 0 && watertight && std::isfinite(area_relative_error) &&
         area_relative_error <= area_tol;
}

std::string ValidityReport::summary() const {
  std::string s = fmt::format(
      "negative cells {}, clockwise {}, degenerate {}, duplicate points {} (near {}), "
      "non-manifold edges {}, open/unmatched boundary {}, structure errors {}, watertight {}, "
      "cell area {:.12g}, boundary area {:.12g}, relative area error {:.3g}",
      negative_cells, clockwise_cells, degenerate_cells, duplicate_points, near_duplicate_points,
      nonmanifold_edges, open_boundary_edges, structure_errors, watertight ? "yes" : "no", cell_area,
      boundary_area, area_relative_error);
  for (const auto& p : problems) s += "\n  " + p;
  if (problems_total > static_cast<Index>(problems.size()))
    s += fmt::format("\n  ... and {} more problems", problems_total - static_cast<Index>(problems.size()));
  return s;
}

ValidityReport check_mesh(const Mesh& mesh) {
  ValidityReport r;
  ProblemList problems(r);
  bool usable = true;
  check_structure(mesh, r, problems, usable);
  if (usable) {
    std::vector<std::uint8_t> cell_ok;
    check_cells(mesh, r, problems, cell_ok);
    check_edges(mesh, r, problems, cell_ok);
  }
  check_points(mesh, r, problems);
  r.watertight = usable && mesh.num_cells() > 0 && !mesh.boundary.empty() &&
                 r.nonmanifold_edges == 0 && r.open_boundary_edges == 0;
  if (r.boundary_area != 0.0)
    r.area_relative_error = std::abs(r.cell_area - r.boundary_area) / std::abs(r.boundary_area);
  else
    r.area_relative_error = std::numeric_limits<double>::infinity();
  if (usable && r.area_relative_error > 1e-10 && std::isfinite(r.area_relative_error))
    problems.add("the cells cover {:.12g}, the boundary loops enclose {:.12g} (relative error {:.3g})",
                 r.cell_area, r.boundary_area, r.area_relative_error);
  return r;
}

// ---------------------------------------------------------------------------------------------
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
