#include "hymesh/validity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <limits>
#include <unordered_map>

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
  std::sort(half.begin(), half.end());
  std::sort(marked.begin(), marked.end());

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
// Crossing edges: a bounding-volume hierarchy over the edges' boxes (median splits of the edge
// centres along the longer side of each node's box). Unlike a grid it adapts to both grading and
// anisotropy: the thin, long edges of a viscous stack fall into thin nodes, so an edge is compared
// only with the few edges whose boxes actually overlap its own.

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
  Index a, b;
  Box box;
};

struct BvhNode {
  Box box;
  Index first, count;  // leaf: edges order[first .. first + count); inner: count == 0
  Index left, right;   // children (inner nodes)
};

constexpr Index kLeafSize = 8;

class EdgeBvh {
public:
  explicit EdgeBvh(const std::vector<EdgeRef>& edges) : edges_(edges) {
    order_.resize(edges.size());
    for (std::size_t k = 0; k < edges.size(); ++k) order_[k] = static_cast<Index>(k);
    nodes_.reserve(2 * edges.size() / kLeafSize + 2);
    build(0, static_cast<Index>(edges.size()));
  }

  // Calls visit(f) for every edge f whose box overlaps `box`.
  template <typename Visit>
  void query(const Box& box, Visit&& visit) const {
    Index stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const BvhNode& n = nodes_[static_cast<std::size_t>(stack[--top])];
      if (!n.box.overlaps(box)) continue;
      if (n.count > 0) {
        for (Index i = n.first; i < n.first + n.count; ++i) {
          const Index f = order_[static_cast<std::size_t>(i)];
          if (edges_[static_cast<std::size_t>(f)].box.overlaps(box)) visit(f);
        }
      } else {
        stack[top++] = n.left;
        stack[top++] = n.right;
      }
    }
  }

private:
  Index build(Index first, Index last) {
    const auto id = static_cast<Index>(nodes_.size());
    nodes_.push_back({});
    Box box = edges_[static_cast<std::size_t>(order_[static_cast<std::size_t>(first)])].box;
    Box centres{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (Index i = first; i < last; ++i) {
      const Box& b = edges_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])].box;
      box.grow(b);
      const double cx = 0.5 * (b.xmin + b.xmax), cy = 0.5 * (b.ymin + b.ymax);
      centres.grow({cx, cx, cy, cy});
    }
    if (last - first <= kLeafSize ||
        (centres.xmax == centres.xmin && centres.ymax == centres.ymin)) {
      nodes_[static_cast<std::size_t>(id)] = {box, first, last - first, -1, -1};
      return id;
    }
    // Depth stays logarithmic (median splits), well inside the query stack.
    const bool split_x = centres.xmax - centres.xmin >= centres.ymax - centres.ymin;
    const Index mid = first + (last - first) / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + last,
                     [&](Index u, Index v) {
                       const Box& bu = edges_[static_cast<std::size_t>(u)].box;
                       const Box& bv = edges_[static_cast<std::size_t>(v)].box;
                       return split_x ? bu.xmin + bu.xmax < bv.xmin + bv.xmax
                                      : bu.ymin + bu.ymax < bv.ymin + bv.ymax;
                     });
    const Index left = build(first, mid);
    const Index right = build(mid, last);
    nodes_[static_cast<std::size_t>(id)] = {box, first, 0, left, right};
    return id;
  }

  const std::vector<EdgeRef>& edges_;
  std::vector<Index> order_;
  std::vector<BvhNode> nodes_;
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
    return orient2d(s, u, v) == 0 && dot(u - s, v - s) > 0.0;
  }
  return segments_intersect(mesh.points[e.a], mesh.points[e.b], mesh.points[f.a], mesh.points[f.b]);
}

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
  std::sort(keys.begin(), keys.end());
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
  const EdgeBvh bvh(edges);

  const auto ne = static_cast<std::int64_t>(edges.size());
  Index count = 0;
  std::vector<std::array<Index, 4>> listed;
#pragma omp parallel for schedule(dynamic, 4096) reduction(+ : count)
  for (std::int64_t k = 0; k < ne; ++k) {
    const EdgeRef& e = edges[static_cast<std::size_t>(k)];
    Index found = 0;
    bvh.query(e.box, [&](Index f) {
      if (f <= k) return;  // each pair once
      const EdgeRef& g = edges[static_cast<std::size_t>(f)];
      if (!edges_meet(mesh, e, g)) return;
      ++found;
      if (max_listed > 0) {
#pragma omp critical(hymesh_crossing_list)
        if (listed.size() < max_listed) listed.push_back({e.a, e.b, g.a, g.b});
      }
    });
    count += found;
  }
  report.count = count;
  std::sort(listed.begin(), listed.end());
  report.pairs = std::move(listed);
  return report;
}

Index count_crossing_edges(const Mesh& mesh) { return find_crossing_edges(mesh, 0).count; }

}  // namespace hymesh
