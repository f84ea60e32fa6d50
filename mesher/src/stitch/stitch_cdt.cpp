// The only translation unit that includes CGAL (see mesher/CMakeLists.txt): the constrained
// Delaunay triangulation of the stitching gap and its front-preserving refinement
// (front_refiner.hpp, on the types of cdt_types.hpp and the angles of stitch_angles.hpp).
#include "stitch_cdt.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <utility>

#include "cdt_types.hpp"
#include "front_refiner.hpp"
#include "hymesh/error.hpp"
#include "stitch_angles.hpp"

namespace hymesh::detail {

namespace {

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

// A front corner u -> v -> w whose gap wedge is narrower than 60 degrees holds at most two
// triangles with angles of at least the target (three would need 60), and none once a Steiner
// point lands in the wedge near v and splits its angle. Where the plain triangulation already
// has the corner's own triangle u-v-w and it meets the target, the edge u-w becomes a constraint
// (an internal one: it bounds no gap) and the triangle is kept as it is; the refinement treats
// u-w like a front edge it must not split (corner lopping, in the spirit of Shewchuk's handling
// of small input angles, "Delaunay refinement algorithms for triangular mesh generation",
// section 3.4).
void keep_corner_triangles(Cdt& cdt, std::span<const Vec2> points,
                           std::span<const std::vector<Index>> loops, const std::vector<VH>& handle,
                           double min_angle_deg) {
  const double target = min_angle_deg * std::numbers::pi / 180.0;
  for (const auto& loop : loops) {
    const std::size_t n = loop.size();
    if (n < 4) continue;
    for (std::size_t i = 0; i < n; ++i) {
      const Index u = loop[(i + n - 1) % n], v = loop[i], w = loop[(i + 1) % n];
      const Vec2 out = points[w] - points[v], in = points[u] - points[v];
      double wedge = std::atan2(cross(out, in), dot(out, in));
      if (wedge < 0.0) wedge += 2.0 * std::numbers::pi;
      if (wedge >= std::numbers::pi / 3.0) continue;
      if (min_angle(points[u], points[v], points[w]) < target) continue;
      FH f;
      if (!cdt.is_face(handle[u], handle[v], handle[w], f) || f->info().side != 1) continue;
      cdt.insert_constraint(handle[u], handle[w]);
      f->info().kept = true;
    }
  }
}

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
    keep_corner_triangles(cdt, points, loops, handle, refinement.min_angle_deg);
    Refiner refiner(cdt, refinement, static_cast<Index>(n));
    refiner.seed_corner_fans(points, loops, handle, out);
    refiner.run(out);
    // Smoothing removes Steiner vertices: renumber those left in the order they went in.
    std::vector<std::pair<Index, VH>> live;
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
      if (v->info().id >= static_cast<Index>(n)) live.push_back({v->info().id, v});
    std::sort(live.begin(), live.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    out.steiner.clear();
    for (std::size_t k = 0; k < live.size(); ++k) {
      live[k].second->info().id = static_cast<Index>(n + k);
      out.steiner.push_back(vec(live[k].second));
    }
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
