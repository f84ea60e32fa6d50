#include "hymesh/stitch.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <unordered_set>

#include "hymesh/error.hpp"
#include "hymesh/predicates.hpp"
#include "hymesh/segment_tree.hpp"
#include "carve/carve_detail.hpp"
#include "core/point_key.hpp"
#include "stitch_cdt.hpp"
#include "core/edge_key.hpp"

namespace hymesh {

namespace {

using detail::undirected_key;

double corner_angle(Vec2 o, Vec2 p, Vec2 q) {
  return std::atan2(std::abs(cross(p - o, q - o)), dot(p - o, q - o));
}

// Why a stitch triangle is below the target angle (stitch.hpp, "what the fronts allow").
enum class Cause { input_angle, front_edge, other };

// The front seen from the gap: each front edge a -> b (gap on its left) and, per occurrence of a
// node in a loop, the gap's wedge there (from the outgoing edge counter-clockwise to the incoming
// one).
class FrontGeometry {
 public:
  FrontGeometry(std::span<const Vec2> points, std::span<const std::vector<Index>> loops,
                double target)
      : points_(points), target_(target) {
    const std::size_t np = points.size();
    wedge_offsets_.assign(np + 1, 0);
    for (const auto& loop : loops)
      for (Index v : loop) ++wedge_offsets_[static_cast<std::size_t>(v) + 1];
    for (std::size_t k = 0; k < np; ++k) wedge_offsets_[k + 1] += wedge_offsets_[k];
    wedges_.resize(wedge_offsets_[np]);
    std::vector<Index> fill(wedge_offsets_.begin(), wedge_offsets_.end() - 1);
    for (const auto& loop : loops) {
      const std::size_t n = loop.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Index v = loop[i];
        wedges_[fill[v]++] = {loop[(i + n - 1) % n], loop[(i + 1) % n]};
        segments_.push_back({points[v], points[loop[(i + 1) % n]]});
        segment_ends_.push_back({v, loop[(i + 1) % n]});
        edge_keys_.insert(undirected_key(v, loop[(i + 1) % n]));
      }
    }
  }

  bool is_front_edge(Index a, Index b) const {
    return a < num_points() && b < num_points() && edge_keys_.contains(undirected_key(a, b));
  }
  Index num_points() const { return static_cast<Index>(points_.size()); }

  // Triangle t (CCW ids; ids from num_points() on are Steiner points) is below the target: is
  // that forced by the fronts?
  Cause cause(const std::array<Index, 3>& t, const std::array<Vec2, 3>& x) {
    for (int i = 0; i < 3; ++i)
      if (t[i] < num_points() && wedge_cannot_be_fanned(t[i], x[(i + 1) % 3], x[(i + 2) % 3]))
        return Cause::input_angle;
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      if (!is_front_edge(t[i], t[j])) continue;
      // A front node seeing a-b under more than 180 - 2 target degrees is, in any constrained
      // Delaunay triangulation, the apex of a-b or nearer than the apex: a-b's triangle is bad.
      if (t[k] < num_points() && angle_at(x[k], x[i], x[j]) > std::numbers::pi - 2.0 * target_)
        return Cause::front_edge;
      if (isosceles_blocked(t[i], t[j])) return Cause::front_edge;
    }
    return Cause::other;
  }

 private:
  static double angle_at(Vec2 o, Vec2 p, Vec2 q) {
    return std::atan2(std::abs(cross(p - o, q - o)), dot(p - o, q - o));
  }
  // Counter-clockwise angle from u to w in [0, 2 pi).
  static double ccw_from(Vec2 u, Vec2 w) {
    double t = std::atan2(cross(u, w), dot(u, w));
    if (t < 0.0) t += 2.0 * std::numbers::pi;
    return t;
  }

  // A wedge of angle alpha between front edges of lengths s <= l at node v holds a fan of k
  // triangles, each with an angle phi_j >= target at v (sum alpha); in a triangle whose angles all
  // reach the target, the two sides at v differ by at most sin(phi + target) / sin(target) (the
  // law of sines with the far angle at its minimum). Along the fan these ratios multiply up to
  // l / s; the product is largest for equal phi_j (log sin is concave). A wedge narrower than
  // the target, or one whose ratio l / s beats every k, forces an angle below the target in it.
  bool wedge_cannot_be_fanned(Index v, Vec2 p, Vec2 q) const {
    const Vec2 o = points_[v];
    const Vec2 dp = normalized(p - o), dq = normalized(q - o);
    const Vec2 mid = dp + dq;
    for (Index k = wedge_offsets_[v]; k < wedge_offsets_[v + 1]; ++k) {
      const auto [u, w] = wedges_[k];
      const Vec2 out = points_[w] - o, in = points_[u] - o;
      const double alpha = ccw_from(out, in);
      if (ccw_from(out, mid) > alpha) continue;  // the triangle is in another wedge at v
      if (alpha < target_) return true;
      const double s = std::min(norm(out), norm(in)), l = std::max(norm(out), norm(in));
      const double need = std::log(l / s);
      const int k_max = static_cast<int>(alpha / target_);
      for (int j = 1; j <= k_max; ++j) {
        const double phi = alpha / j;
        if (phi + target_ >= std::numbers::pi) continue;
        if (j * std::log(std::sin(phi + target_) / std::sin(target_)) >= need) return false;
      }
      return true;
    }
    return false;
  }

  // Every triangle on front edge a-b with angles of at least the target contains the isosceles
  // triangle on a-b with base angles equal to the target; another front edge reaching into that
  // one leaves a-b no such triangle. (Edges at a or b are the wedges' business.)
  bool isosceles_blocked(Index a, Index b) {
    if (tree_.size() == 0 && !segments_.empty()) tree_.build(segments_);
    const Vec2 pa = points_[a], pb = points_[b];
    const Vec2 ab = pb - pa;
    const Vec2 apex = 0.5 * (pa + pb) + 0.5 * std::tan(target_) * Vec2{-ab.y, ab.x};
    Box box;
    box.include(pa);
    box.include(pb);
    box.include(apex);
    auto inside = [&](Vec2 x) {
      return orient2d(pa, pb, x) > 0 && orient2d(pb, apex, x) > 0 && orient2d(apex, pa, x) > 0;
    };
    bool blocked = false;
    tree_.visit_overlapping(box, [&](Index s) {
      const auto [c, d] = segment_ends_[s];
      if (c == a || c == b || d == a || d == b) return true;
      const Vec2 pc = points_[c], pd = points_[d];
      blocked = inside(pc) || inside(pd) || segments_cross_properly(pc, pd, pa, apex) ||
                segments_cross_properly(pc, pd, pb, apex);
      return !blocked;
    });
    return blocked;
  }

  std::span<const Vec2> points_;
  double target_;
  std::vector<Index> wedge_offsets_;
  std::vector<std::array<Index, 2>> wedges_;  // per occurrence: {previous node, next node}
  std::vector<Segment> segments_;
  std::vector<std::array<Index, 2>> segment_ends_;
  std::unordered_set<std::uint64_t> edge_keys_;
  SegmentTree tree_;
};

void check_points(std::span<const Vec2> points, const char* where) {
  for (std::size_t k = 0; k < points.size(); ++k)
    if (!std::isfinite(points[k].x) || !std::isfinite(points[k].y))
      throw InputError(fmt::format("{} point {}", where, k), "coordinate is not finite");
}

}  // namespace

StitchResult stitch_gap(std::span<const Vec2> points, std::span<const std::vector<Index>> loops,
                        const StitchOptions& options, std::span<const BoundaryEdge> boundary,
                        std::span<const std::string> markers) {
  if (!(options.min_angle_deg > 0.0 && options.min_angle_deg <= 30.0))
    throw InputError("stitch options",
                     fmt::format("min_angle_deg {} must lie in (0, 30]", options.min_angle_deg));
  if (!(options.size_ratio >= 0.0) || !std::isfinite(options.size_ratio))
    throw InputError("stitch options",
                     fmt::format("size_ratio {} must be finite and >= 0", options.size_ratio));
  if (options.max_steiner < -1)
    throw InputError("stitch options", fmt::format("max_steiner {} must be >= -1", options.max_steiner));
  check_points(points, "stitch");
  const Index np = static_cast<Index>(points.size());
  if (loops.empty()) throw InputError("stitch", "no front loops to stitch");
  std::unordered_set<std::uint64_t> front_edges;
  Index front_nodes = 0;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    if (loop.size() < 3)
      throw InputError(fmt::format("front loop {}", l),
                       fmt::format("a closed front needs at least 3 nodes, got {}", loop.size()));
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Index a = loop[i], b = loop[(i + 1) % loop.size()];
      if (a < 0 || a >= np)
        throw InputError(fmt::format("front loop {} node {}", l, i),
                         fmt::format("point id {} out of range [0, {})", a, np));
      if (a == b)
        throw InputError(fmt::format("front loop {} node {}", l, i),
                         fmt::format("point {} repeats consecutively", a));
      front_edges.insert(undirected_key(a, b));
    }
    front_nodes += static_cast<Index>(loop.size());
  }
  for (const auto& e : boundary)
    if (e.a < 0 || e.a >= np || e.b < 0 || e.b >= np || !front_edges.contains(undirected_key(e.a, e.b)))
      throw InputError("stitch boundary",
                       fmt::format("edge {}-{} is not a front edge", e.a, e.b));

  detail::CdtRefinement refinement;
  refinement.steiner = options.steiner;
  refinement.min_angle_deg = options.min_angle_deg;
  refinement.size_ratio = options.size_ratio;
  refinement.max_steiner = options.max_steiner >= 0 ? options.max_steiner : 10 * front_nodes + 10000;
  const double target = options.min_angle_deg * std::numbers::pi / 180.0;
  FrontGeometry fronts(points, loops, target);
  // Refining a triangle the fronts force below the target only adds bad triangles around it
  // (points in a narrow slot or beside a blocked edge): the refinement leaves those alone.
  refinement.forced = [&fronts](const std::array<Index, 3>& t, const std::array<Vec2, 3>& x) {
    return fronts.cause(t, x) != Cause::other;
  };
  const detail::CdtOutput cdt = detail::triangulate_gap(points, loops, refinement);

  StitchResult result;
  Mesh& mesh = result.mesh;
  mesh.points.assign(points.begin(), points.end());
  mesh.points.insert(mesh.points.end(), cdt.steiner.begin(), cdt.steiner.end());
  mesh.cell_nodes.reserve(3 * cdt.triangles.size());
  for (const auto& t : cdt.triangles) mesh.add_cell({t[0], t[1], t[2]}, Region::stitch);
  mesh.markers.assign(markers.begin(), markers.end());
  mesh.boundary.assign(boundary.begin(), boundary.end());
  result.num_input_points = np;
  result.num_steiner = static_cast<Index>(cdt.steiner.size());
  result.hit_cap = cdt.hit_cap;

  double worst = std::numbers::pi;
  for (std::size_t k = 0; k < cdt.triangles.size(); ++k) {
    const auto& t = cdt.triangles[k];
    double smallest = std::numbers::pi;
    for (int i = 0; i < 3; ++i)
      smallest = std::min(smallest, corner_angle(mesh.points[t[i]], mesh.points[t[(i + 1) % 3]],
                                                 mesh.points[t[(i + 2) % 3]]));
    worst = std::min(worst, smallest);
    if (smallest >= target) continue;
    ++result.below_target;
    switch (fronts.cause(t, {mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]})) {
      case Cause::input_angle: ++result.front_angle_limited; continue;
      case Cause::front_edge: ++result.encroach_limited; break;
      case Cause::other: ++result.unforced; break;
    }
    result.limited_cells.push_back(static_cast<Index>(k));
  }
  result.min_angle_deg = cdt.triangles.empty() ? 0.0 : worst * 180.0 / std::numbers::pi;
  return result;
}

Mesh delaunay_of_points(std::span<const Vec2> points) {
  if (points.size() < 3)
    throw InputError("delaunay", fmt::format("needs at least 3 points, got {}", points.size()));
  check_points(points, "delaunay");
  Mesh mesh;
  mesh.points.assign(points.begin(), points.end());
  for (const auto& t : detail::delaunay_triangles(points))
    mesh.add_cell({t[0], t[1], t[2]}, Region::stitch);
  return mesh;
}

Index GapBuilder::point_id(Vec2 p) {
  auto& bucket = by_position_[detail::position_hash(p)];
  for (Index id : bucket)
    if (points_[id] == p) return id;
  const Index id = static_cast<Index>(points_.size());
  points_.push_back(p);
  bucket.push_back(id);
  return id;
}

void GapBuilder::add(const Mesh& mesh, std::span<const std::vector<Index>> loops,
                     std::span<const BoundaryEdge> boundary) {
  for (const auto& loop : loops) {
    std::vector<Index> ids;
    ids.reserve(loop.size());
    for (Index v : loop) {
      if (v < 0 || v >= mesh.num_points())
        throw InputError("gap fronts", fmt::format("node {} out of range [0, {})", v, mesh.num_points()));
      ids.push_back(point_id(mesh.points[v]));
    }
    loops_.push_back(std::move(ids));
  }
  for (const auto& e : boundary) {
    int marker = kNoMarker;
    if (e.marker != kNoMarker) {
      const std::string& name = mesh.markers.at(static_cast<std::size_t>(e.marker));
      const auto it = std::find(markers_.begin(), markers_.end(), name);
      marker = static_cast<int>(it - markers_.begin());
      if (it == markers_.end()) markers_.push_back(name);
    }
    boundary_.push_back({point_id(mesh.points[e.a]), point_id(mesh.points[e.b]), marker});
  }
}

void GapBuilder::add(std::span<const std::vector<Vec2>> loops) {
  for (const auto& loop : loops) {
    std::vector<Index> ids;
    ids.reserve(loop.size());
    for (Vec2 p : loop) ids.push_back(point_id(p));
    loops_.push_back(std::move(ids));
  }
}

CarvedStitch carve_and_stitch(const Mesh& background, std::span<const std::vector<Vec2>> barriers,
                              const GapFronts& fronts, const CarveOptions& carve,
                              const StitchOptions& stitch, int max_rounds) {
  if (max_rounds < 0)
    throw InputError("carve_and_stitch", fmt::format("max_rounds {} must be >= 0", max_rounds));
  if (fronts.viscous == nullptr && !fronts.viscous_fronts.empty())
    throw InputError("carve_and_stitch", "viscous fronts given without the viscous mesh");
  // One adjacency of the background for every round; the rounds re-chain the voxel fronts (in
  // background node ids) and only the winning decisions are compacted.
  const detail::CarveSteps steps(background);
  auto stitch_of = [&](const detail::VoxelFronts& voxel) {
    GapBuilder gap;
    gap.add(background, voxel.loops, voxel.boundary);
    if (fronts.viscous) gap.add(*fronts.viscous, fronts.viscous_fronts);
    gap.add(fronts.exposed_loops);
    return gap.stitch(stitch);
  };
  auto better = [](const StitchResult& a, const StitchResult& b) {
    const auto na = a.limited_cells.size(), nb = b.limited_cells.size();
    return na != nb ? na < nb : a.min_angle_deg > b.min_angle_deg;
  };

  Index blocks = 0;
  std::vector<CarveState> state = steps.decide(barriers, carve, &blocks);
  detail::VoxelFronts best_fronts = steps.fronts(state);
  CarvedStitch best;
  best.stitch = stitch_of(best_fronts);
  std::vector<CarveState> best_state = state;
  detail::VoxelFronts current = best_fronts;
  StitchResult current_stitch = best.stitch;
  Index released = 0;
  for (int round = 1; round <= max_rounds && !current_stitch.limited_cells.empty(); ++round) {
    // Voxel-front nodes by position (the stitch's ids are GapBuilder's, not the voxels').
    std::unordered_map<std::uint64_t, std::vector<Index>> voxel_node;
    for (const auto& loop : current.loops)
      for (Index v : loop) voxel_node[detail::position_hash(background.points[v])].push_back(v);
    Index now = 0;
    std::vector<Index> freed;
    for (Index t : current_stitch.limited_cells)
      for (Index v : current_stitch.mesh.cell(t)) {
        const Vec2 p = current_stitch.mesh.points[v];
        const auto it = voxel_node.find(detail::position_hash(p));
        if (it == voxel_node.end()) continue;
        for (Index b : it->second) {
          if (background.points[b] != p) continue;
          for (Index c : steps.edges().cells_at(b))
            if (state[c] == CarveState::kept) {
              state[c] = CarveState::released;
              freed.push_back(c);
              ++now;
            }
        }
      }
    if (now == 0) break;  // the bad triangles lie between viscous fronts and geometry only
    // Releasing can leave voxels isolated in turn.
    now += steps.prune_around(state, carve, freed);
    released += now;
    current = steps.fronts(state);
    current_stitch = stitch_of(current);
    if (better(current_stitch, best.stitch)) {
      best_state = state;
      best_fronts = current;
      best.stitch = current_stitch;
      best.rounds = round;
      best.released = released;
    }
  }
  best.carved = steps.compact(std::move(best_state), best_fronts);
  best.carved.num_blocks = blocks;
  return best;
}

}  // namespace hymesh
