// The only translation unit that includes CGAL (see mesher/CMakeLists.txt): the constrained
// Delaunay triangulation of the stitching gap and its front-preserving refinement.
#include "stitch_cdt.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <fmt/format.h>
#include <iterator>
#include <numbers>
#include <queue>
#include <utility>

#include "hymesh/error.hpp"

namespace hymesh::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
  Index id = -1;
  double h = 0.0;  // target spacing at the vertex (the size field)
};
struct FaceInfo {
  signed char side = 0;  // +1 in the gap, -1 outside, 0 not yet known
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Fronts must not cross, overlap or touch: with this tag CGAL throws instead of constructing
// intersection points (which would split a front edge).
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;
using Point = K::Point_2;
using VH = Cdt::Vertex_handle;
using FH = Cdt::Face_handle;

inline Vec2 vec(const Point& p) { return {p.x(), p.y()}; }
inline Vec2 vec(VH v) { return vec(v->point()); }

// Inserts the points (with ids) and returns the vertex handle of each id (null for ids not given).
std::vector<VH> insert_points(Cdt& cdt, std::span<const Vec2> points, const std::vector<char>& use,
                              const std::vector<double>& h) {
  std::vector<std::pair<Point, VertexInfo>> batch;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (use[k]) batch.push_back({Point(points[k].x, points[k].y), {static_cast<Index>(k), h[k]}});
  cdt.insert(batch.begin(), batch.end());  // spatially sorted insertion
  std::vector<VH> handle(points.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    handle[static_cast<std::size_t>(v->info().id)] = v;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!use[k] || handle[k] != VH()) continue;
    Cdt::Locate_type lt;
    int li;
    const FH f = cdt.locate(Point(points[k].x, points[k].y), lt, li);
    const Index other = lt == Cdt::VERTEX ? f->vertex(li)->info().id : -1;
    throw InputError(fmt::format("point {}", k),
                     fmt::format("lies at ({}, {}), the same position as point {}", points[k].x,
                                 points[k].y, other));
  }
  return handle;
}

double min_angle(Vec2 a, Vec2 b, Vec2 c) {
  auto angle = [](Vec2 o, Vec2 p, Vec2 q) {
    return std::atan2(std::abs(cross(p - o, q - o)), dot(p - o, q - o));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

struct Item {
  double key;  // smaller is worse: processed first
  VH v[3];
  bool operator>(const Item& o) const { return key > o.key; }
};

class Refiner {
public:
  Refiner(Cdt& cdt, const CdtRefinement& r, Index first_id)
      : cdt_(cdt), r_(r), target_(r.min_angle_deg * std::numbers::pi / 180.0), next_id_(first_id) {}

  void run(CdtOutput& out) {
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f)
      if (f->info().side == 1) push(f);
    while (!queue_.empty()) {
      const Item item = queue_.top();
      queue_.pop();
      FH f;
      if (!cdt_.is_face(item.v[0], item.v[1], item.v[2], f) || f->info().side != 1) continue;
      if (static_cast<Index>(out.steiner.size()) >= r_.max_steiner) {
        out.hit_cap = true;
        break;
      }
      refine(f, out);
    }
  }

private:
  // Badness key of a gap face, or no value when it is good.
  bool badness(FH f, double& key) const {
    const Vec2 a = vec(f->vertex(0)), b = vec(f->vertex(1)), c = vec(f->vertex(2));
    const double angle = min_angle(a, b, c);
    if (angle < target_) {
      key = angle;
      return true;
    }
    if (r_.size_ratio > 0.0) {
      const double longest = std::max({norm(b - a), norm(c - b), norm(a - c)});
      const double h = (f->vertex(0)->info().h + f->vertex(1)->info().h + f->vertex(2)->info().h) / 3.0;
      if (longest > r_.size_ratio * h) {
        key = 10.0 + h / longest;  // after every angle-bad face; the most oversized first
        return true;
      }
    }
    return false;
  }

  void push(FH f) {
    double key;
    if (badness(f, key)) queue_.push({key, {f->vertex(0), f->vertex(1), f->vertex(2)}});
  }

  static bool encroaches(Vec2 c, FH f, int i) {
    const Vec2 a = vec(f->vertex(Cdt::cw(i))), b = vec(f->vertex(Cdt::ccw(i)));
    return dot(a - c, b - c) <= 0.0;  // inside the closed diametral circle of a-b
  }

  // True when c may be inserted: strictly inside a gap face or a free edge between gap faces, and
  // within no front edge's diametral circle near its cavity.
  bool acceptable(Vec2 c, FH hint, FH& loc) {
    if (!std::isfinite(c.x) || !std::isfinite(c.y)) return false;
    const Point p(c.x, c.y);
    Cdt::Locate_type lt;
    int li;
    loc = cdt_.locate(p, lt, li, hint);
    if (lt != Cdt::FACE && lt != Cdt::EDGE) return false;
    if (loc->info().side != 1) return false;
    if (lt == Cdt::EDGE && (loc->is_constrained(li) || loc->neighbor(li)->info().side != 1))
      return false;
    faces_.clear();
    edges_.clear();
    cdt_.get_conflicts_and_boundary(p, std::back_inserter(faces_), std::back_inserter(edges_), loc);
    for (const auto& [f, i] : edges_) {
      if (f->is_constrained(i)) {
        if (encroaches(c, f, i)) return false;
        continue;
      }
      // A front edge just beyond the cavity can be encroached too when its own triangle is
      // obtuse; look one face further.
      const FH n = f->neighbor(i);
      if (cdt_.is_infinite(n)) continue;
      for (int j = 0; j < 3; ++j)
        if (n->is_constrained(j) && encroaches(c, n, j)) return false;
    }
    return true;
  }

  void refine(FH f, CdtOutput& out) {
    // Shortest edge p-q, opposite vertex r.
    int k = 0;
    double shortest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const double len = norm(vec(f->vertex(Cdt::ccw(i))) - vec(f->vertex(Cdt::cw(i))));
      if (len < shortest) {
        shortest = len;
        k = i;
      }
    }
    const Vec2 p = vec(f->vertex(Cdt::ccw(k))), q = vec(f->vertex(Cdt::cw(k))),
               r = vec(f->vertex(k));
    const Vec2 cc = circumcentre(p, q, r);
    const Vec2 m = 0.5 * (p + q);
    // Ungor's off-centre: on the bisector of p-q, where triangle p q c' would just meet the angle
    // bound (apex angle = target); used when the circumcentre lies farther out.
    const double h_off = 0.5 * shortest / std::tan(0.5 * target_);
    const double d_cc = norm(cc - m);
    Vec2 candidates[2] = {cc, cc};
    int count = 1;
    if (d_cc > h_off) {
      candidates[0] = m + (h_off / d_cc) * (cc - m);
      count = 2;
    }
    for (int i = 0; i < count; ++i) {
      FH loc;
      if (!acceptable(candidates[i], f, loc)) continue;
      insert(candidates[i], loc, out);
      return;
    }
  }

  static Vec2 circumcentre(Vec2 a, Vec2 b, Vec2 c) {
    // Relative to a, to keep round-off small far from the origin.
    const Vec2 u = b - a, v = c - a;
    const double d = 2.0 * cross(u, v);
    const double uu = dot(u, u), vv = dot(v, v);
    return a + Vec2{(v.y * uu - u.y * vv) / d, (u.x * vv - v.x * uu) / d};
  }

  void insert(Vec2 c, FH loc, CdtOutput& out) {
    // Linear interpolation of the size field over the face that contains c.
    const Vec2 a = vec(loc->vertex(0)), b = vec(loc->vertex(1)), d = vec(loc->vertex(2));
    const double total = cross(b - a, d - a);
    const double w0 = cross(b - c, d - c) / total, w1 = cross(d - c, a - c) / total;
    const double h = w0 * loc->vertex(0)->info().h + w1 * loc->vertex(1)->info().h +
                     (1.0 - w0 - w1) * loc->vertex(2)->info().h;
    const VH v = cdt_.insert(Point(c.x, c.y), loc);
    v->info() = {next_id_++, h};
    out.steiner.push_back(c);
    // Every face the insertion made is incident to v and lies in the gap: flips never cross a
    // constrained edge, and c is strictly inside the gap.
    auto fc = cdt_.incident_faces(v);
    const auto done = fc;
    do {
      fc->info().side = 1;
      push(fc);
    } while (++fc != done);
  }

  Cdt& cdt_;
  CdtRefinement r_;
  double target_;
  Index next_id_;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue_;
  std::vector<FH> faces_;
  std::vector<Cdt::Edge> edges_;
};

}  // namespace

CdtOutput triangulate_gap(std::span<const Vec2> points, std::span<const std::vector<Index>> loops,
                          const CdtRefinement& refinement) {
  const std::size_t n = points.size();
  std::vector<char> use(n, 0);
  std::vector<double> h_sum(n, 0.0);
  std::vector<int> h_count(n, 0);
  for (const auto& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Index a = loop[i], b = loop[(i + 1) % loop.size()];
      use[a] = 1;
      const double len = norm(points[b] - points[a]);
      h_sum[a] += len;
      h_sum[b] += len;
      h_count[a] += 1;
      h_count[b] += 1;
    }
  std::vector<double> h(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    if (h_count[k] > 0) h[k] = h_sum[k] / h_count[k];

  Cdt cdt;
  const std::vector<VH> handle = insert_points(cdt, points, use, h);
  if (cdt.dimension() < 2) throw InputError("stitch", "all front points are collinear");

  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Index a = loop[i], b = loop[(i + 1) % loop.size()];
      try {
        cdt.insert_constraint(handle[a], handle[b]);
      } catch (const Cdt::Intersection_of_constraints_exception&) {
        throw InputError(fmt::format("front loop {} edge {}-{}", l, a, b),
                         "crosses, overlaps or repeats another front edge");
      }
    }
  }
  // A front node lying on another front edge splits that edge silently; forbid it.
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Index a = loop[i], b = loop[(i + 1) % loop.size()];
      FH f;
      int j = 0;
      if (!cdt.is_edge(handle[a], handle[b], f, j))
        throw InputError(fmt::format("front loop {} edge {}-{}", l, a, b),
                         "another front node lies on this edge");
    }
  }

  // The gap is on the left of every front edge (domain marking by orientation, which unlike
  // nesting parity also copes with fronts touching at a node); flood across free edges and reject
  // any contradiction.
  std::vector<FH> stack;
  auto assign = [&](FH f, signed char side, std::size_t l) {
    if (side == 1 && cdt.is_infinite(f))
      throw InputError(fmt::format("front loop {}", l),
                       "the gap on the left of the fronts is unbounded: loops are oriented "
                       "the wrong way (the gap must be on their left)");
    if (f->info().side == side) return;
    if (f->info().side != 0)
      throw InputError(fmt::format("front loop {}", l),
                       "the fronts are not consistently oriented with the gap on their left");
    f->info().side = side;
    stack.push_back(f);
  };
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const VH va = handle[loop[i]], vb = handle[loop[(i + 1) % loop.size()]];
      FH f;
      int j = 0;
      cdt.is_edge(va, vb, f, j);
      const bool f_left = f->vertex(Cdt::ccw(j)) == va;
      assign(f_left ? f : f->neighbor(j), 1, l);
      assign(f_left ? f->neighbor(j) : f, -1, l);
    }
  }
  while (!stack.empty()) {
    const FH f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      if (f->is_constrained(i)) continue;
      const FH nb = f->neighbor(i);
      if (nb->info().side == f->info().side) continue;
      if (nb->info().side != 0 || (f->info().side == 1 && cdt.is_infinite(nb)))
        throw InputError("stitch",
                         "the fronts are not consistently oriented with the gap on their left, "
                         "or a gap region is open to the outside");
      nb->info().side = f->info().side;
      stack.push_back(nb);
    }
  }

  CdtOutput out;
  if (refinement.steiner) {
    Refiner refiner(cdt, refinement, static_cast<Index>(n));
    refiner.run(out);
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().side == 1)
      out.triangles.push_back({f->vertex(0)->info().id, f->vertex(1)->info().id, f->vertex(2)->info().id});
  return out;
}

std::vector<std::array<Index, 3>> delaunay_triangles(std::span<const Vec2> points) {
  Cdt cdt;
  const std::vector<char> use(points.size(), 1);
  const std::vector<double> h(points.size(), 0.0);
  insert_points(cdt, points, use, h);
  if (cdt.dimension() < 2) throw InputError("delaunay", "all points are collinear");
  std::vector<std::array<Index, 3>> triangles;
  triangles.reserve(static_cast<std::size_t>(cdt.number_of_faces()));
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    triangles.push_back({f->vertex(0)->info().id, f->vertex(1)->info().id, f->vertex(2)->info().id});
  return triangles;
}

}  // namespace hymesh::detail
