// Cells between neighbouring stacks, removal of negative and over-skewed cells, orphan-free layer
// counts, the outer fronts and the final compact mesh.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "hymesh/predicates.hpp"
#include "viscous_detail.hpp"

namespace hymesh::viscous_detail {

namespace {

// Strictly convex, counter-clockwise, and every angle within [min_angle, max_angle] (cosine
// bounds max_cos > min_cos).
bool cell_is_good(std::span<const Vec2> p, double max_cos, double min_cos) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 u = p[(i + n - 1) % n];
    const Vec2 v = p[i];
    const Vec2 w = p[(i + 1) % n];
    if (orient2d(u, v, w) <= 0) return false;
    const Vec2 e1 = u - v;
    const Vec2 e2 = w - v;
    // cos(angle) = c / (|e1| |e2|), compared through squares (no square roots): the test runs
    // on every candidate cell.
    const double c = dot(e1, e2);
    const double l2 = dot(e1, e1) * dot(e2, e2);
    if (c > 0.0 && max_cos > 0.0 && c * c > max_cos * max_cos * l2) return false;
    if (c < 0.0 && min_cos < 0.0 && c * c > min_cos * min_cos * l2) return false;
  }
  return true;
}

double corner_angle_deg(Vec2 u, Vec2 v, Vec2 w) {
  const Vec2 e1 = u - v, e2 = w - v;
  return std::atan2(std::abs(cross(e1, e2)), dot(e1, e2)) * (180.0 / std::numbers::pi);
}

// Verdict quad skew (quality.hpp): |X1 . X2| of the unit principal axes.
double quad_skew(std::span<const Vec2> p) {
  const Vec2 x1 = (p[1] - p[0]) + (p[2] - p[3]);
  const Vec2 x2 = (p[2] - p[1]) + (p[3] - p[0]);
  const double n = norm(x1) * norm(x2);
  return n > 0.0 ? std::abs(dot(x1, x2)) / n : 1.0;
}

}  // namespace

int skew_split_corner(std::span<const Vec2> q, const ViscousOptions& options) {
  if (!options.skew_split) return -1;
  for (int i = 0; i < 4; ++i)
    if (orient2d(q[(i + 3) % 4], q[i], q[(i + 1) % 4]) <= 0) return -1;
  std::array<double, 4> angle{};
  int widest = 0;
  for (int i = 0; i < 4; ++i) {
    angle[i] = corner_angle_deg(q[(i + 3) % 4], q[i], q[(i + 1) % 4]);
    if (angle[i] > angle[widest]) widest = i;
  }
  if (!(quad_skew(q) > options.max_skew || angle[widest] > options.max_cell_angle_deg)) return -1;
  // The diagonal from the widest corner halves the angle that makes the cell skewed; the other
  // diagonal would keep it whole in one triangle.
  const int i = widest;
  const std::array<std::array<Vec2, 3>, 2> tri{
      std::array<Vec2, 3>{q[i], q[(i + 1) % 4], q[(i + 2) % 4]},
      std::array<Vec2, 3>{q[i], q[(i + 2) % 4], q[(i + 3) % 4]}};
  double widest_after = 0.0;
  for (const auto& t : tri) {
    for (int k = 0; k < 3; ++k) {
      const double a = corner_angle_deg(t[(k + 2) % 3], t[k], t[(k + 1) % 3]);
      if (orient2d(t[(k + 2) % 3], t[k], t[(k + 1) % 3]) <= 0) return -1;
      if (a < options.min_cell_angle_deg || a > options.max_cell_angle_deg) return -1;
      widest_after = std::max(widest_after, a);
    }
  }
  return widest_after < angle[widest] ? i : -1;
}

namespace {

bool same_node(const Plan& plan, const FrontNode& a, const FrontNode& b) {
  if (a.level == 0 && b.level == 0) return plan.wall_node[a.stack] == plan.wall_node[b.stack];
  return a.stack == b.stack && a.level == b.level;
}

}  // namespace

void cap_strips_by_cells(Plan& plan, const ViscousOptions& options) {
  const Index ns = plan.num_stacks();
  const double max_cos = std::cos(options.min_cell_angle_deg * std::numbers::pi / 180.0);
  const double min_cos = std::cos(options.max_cell_angle_deg * std::numbers::pi / 180.0);
  plan.strip_cap.assign(ns, 0);
  Index truncated = 0;
#pragma omp parallel for schedule(static) reduction(+ : truncated)
  for (Index s = 0; s < ns; ++s) {
    const Index t = plan.next_stack(s);
    const int most = std::min(plan.wanted[s], plan.wanted[t]);
    int cap = most;
    for (int k = 0; k < most; ++k) {
      const std::array<Vec2, 4> quad{plan.node_at(s, k), plan.node_at(t, k), plan.node_at(t, k + 1),
                                     plan.node_at(s, k + 1)};
      // The first cell of a fan strip is the triangle (corner, t_1, s_1).
      // A quad refused for its largest angle may stay as two triangles (skew splitting).
      const bool good =
          plan.fan_strip[s] && k == 0
              ? cell_is_good(std::array<Vec2, 3>{quad[0], quad[2], quad[3]}, max_cos, min_cos)
              : cell_is_good(quad, max_cos, min_cos) || skew_split_corner(quad, options) >= 0;
      if (!good) {
        cap = k;
        ++truncated;
        break;
      }
    }
    plan.strip_cap[s] = cap;
  }
  plan.stats.strips_truncated += truncated;
}

void settle(Plan& plan) {
  const Index ns = plan.num_stacks();
  plan.strip_layers.assign(ns, 0);
  for (Index s = 0; s < ns; ++s)
    plan.strip_layers[s] =
        std::min({plan.wanted[s], plan.wanted[plan.next_stack(s)], plan.strip_cap[s]});

  // Neighbouring strips differ by at most max_layer_step layers, also after collisions cut
  // some of them: lower the taller one (cyclic sweeps until nothing changes). Both strips count
  // the levels of the stack they share (strip k joins stacks k and k + 1), whose layer factor
  // turns the step into its own layers (Plan::layer_step).
  if (plan.max_layer_step >= 0) {
    for (const Body& b : plan.bodies) {
      const Index first = b.first_stack, count = b.num_stacks;
      auto stack = [&](Index k) { return first + ((k % count) + count) % count; };
      auto at = [&](Index k) -> int& { return plan.strip_layers[stack(k)]; };
      for (bool changed = true; changed;) {
        changed = false;
        for (Index k = 0; k < 2 * count; ++k) {
          const int limit = at(k - 1) + plan.layer_step(stack(k), plan.max_layer_step);
          if (at(k) > limit) at(k) = limit, changed = true;
        }
        for (Index k = 2 * count; k > 0; --k) {
          const int limit = at(k + 1) + plan.layer_step(stack(k + 1), plan.max_layer_step);
          if (at(k) > limit) at(k) = limit, changed = true;
        }
      }
    }
  }

  // A fan whose strips drop to the wall more than once (counting the wall strips on either side)
  // would make the front pass through the corner node twice; empty the fan between the first and
  // the last empty strip so it passes once.
  for (Index s = 0; s < ns; ++s) {
    if (!plan.fan_strip[s] || plan.fan_strip[plan.prev_stack(s)]) continue;
    std::vector<Index> seq{plan.prev_stack(s)};  // wall strip in, fan strips, wall strip out
    Index t = s;
    while (plan.fan_strip[t]) {
      seq.push_back(t);
      t = plan.next_stack(t);
    }
    seq.push_back(t);
    int runs = 0;
    std::size_t first_zero = seq.size(), last_zero = 0;
    for (std::size_t k = 0; k < seq.size(); ++k) {
      if (plan.strip_layers[seq[k]] != 0) continue;
      if (k == 0 || plan.strip_layers[seq[k - 1]] != 0) ++runs;
      first_zero = std::min(first_zero, k);
      last_zero = k;
    }
    if (runs > 1)
      for (std::size_t k = first_zero; k <= last_zero; ++k) plan.strip_layers[seq[k]] = 0;
  }

  plan.stack_layers.assign(ns, 0);
  for (Index s = 0; s < ns; ++s)
    plan.stack_layers[s] = std::max(plan.strip_layers[plan.prev_stack(s)], plan.strip_layers[s]);
}

std::vector<Index> level_bases(const Plan& plan) {
  std::vector<Index> lb(plan.num_stacks());
  Index next = plan.num_wall_nodes;
  for (Index s = 0; s < plan.num_stacks(); ++s) {
    lb[s] = next;
    next += plan.stack_layers[s];
  }
  return lb;
}

std::vector<FrontNode> walk_front(const Plan& plan, Index b) {
  const Body& body = plan.bodies[b];
  std::vector<FrontNode> front;
  for (Index t = body.first_stack; t < body.first_stack + body.num_stacks; ++t) {
    // Arrive at stack t across the top of the strip before it, then climb or descend t to the
    // level of the strip after it.
    const int from = plan.strip_layers[plan.prev_stack(t)];
    const int to = plan.strip_layers[t];
    const int step = from <= to ? 1 : -1;
    for (int lev = from;; lev += step) {
      FrontNode f{t, lev, -1, -1};
      if (lev == from)
        f.edge_strip = plan.prev_stack(t);
      else
        f.edge_stack = t;
      if (front.empty() || !same_node(plan, front.back(), f)) front.push_back(f);
      if (lev == to) break;
    }
  }
  if (front.size() > 1 && same_node(plan, front.back(), front.front())) {
    front.front().edge_stack = front.back().edge_stack;
    front.front().edge_strip = front.back().edge_strip;
    front.pop_back();
  }
  return front;
}

ViscousResult build_result(const Plan& plan, const Geometry& geometry,
                           const ViscousOptions& options) {
  ViscousResult r;
  Mesh& mesh = r.layers;
  mesh.markers = geometry.markers;
  const Index ns = plan.num_stacks();
  const std::vector<Index> lb = level_bases(plan);
  auto id = [&](Index s, int k) { return k == 0 ? plan.wall_node[s] : lb[s] + k - 1; };

  Index total = plan.num_wall_nodes;
  for (Index s = 0; s < ns; ++s) total += plan.stack_layers[s];
  mesh.points.reserve(total);
  for (const Body& b : plan.bodies)
    for (const Vec2 p : geometry.loops[b.loop].points) mesh.points.push_back(p);
  for (Index s = 0; s < ns; ++s)
    for (int k = 1; k <= plan.stack_layers[s]; ++k) mesh.points.push_back(plan.node_at(s, k));

  Index cells = 0;
  for (Index s = 0; s < ns; ++s) cells += plan.strip_layers[s];
  mesh.cell_offsets.reserve(static_cast<std::size_t>(cells) + 1);
  mesh.cell_nodes.reserve(4 * static_cast<std::size_t>(cells));
  mesh.cell_region.reserve(cells);
  mesh.boundary.reserve(ns);
  r.stack_nodes.reserve(static_cast<std::size_t>(total - plan.num_wall_nodes + ns));
  int wall_marker = kNoMarker;
  for (Index s = 0; s < ns; ++s) {
    const Index t = plan.next_stack(s);
    const int m = plan.strip_layers[s];
    for (int k = 0; k < m; ++k) {
      if (plan.fan_strip[s] && k == 0) {
        for (const Index v : {id(s, 0), id(t, 1), id(s, 1)}) mesh.cell_nodes.push_back(v);
        ++r.stats.triangles;
      } else {
        const std::array<Index, 4> quad{id(s, k), id(t, k), id(t, k + 1), id(s, k + 1)};
        const int split =
            options.skew_split
                ? skew_split_corner(std::array<Vec2, 4>{plan.node_at(s, k), plan.node_at(t, k),
                                                        plan.node_at(t, k + 1),
                                                        plan.node_at(s, k + 1)},
                                    options)
                : -1;
        if (split < 0) {
          for (const Index v : quad) mesh.cell_nodes.push_back(v);
          ++r.stats.quads;
        } else {
          for (const int j : {0, 1, 2}) mesh.cell_nodes.push_back(quad[(split + j) % 4]);
          mesh.cell_offsets.push_back(static_cast<Index>(mesh.cell_nodes.size()));
          mesh.cell_region.push_back(Region::viscous);
          for (const int j : {0, 2, 3}) mesh.cell_nodes.push_back(quad[(split + j) % 4]);
          r.stats.triangles += 2;
          ++r.stats.skew_splits;
        }
      }
      // Filled here rather than through Mesh::add_cell: millions of cells, one range insert each.
      mesh.cell_offsets.push_back(static_cast<Index>(mesh.cell_nodes.size()));
      mesh.cell_region.push_back(Region::viscous);
    }
    if (m > 0 && !plan.fan_strip[s]) {
      const Loop& loop = geometry.loops[plan.bodies[plan.body[s]].loop];
      const Index seg = plan.strip_segment[s];
      int marker = seg < static_cast<Index>(loop.segment_marker.size()) ? loop.segment_marker[seg]
                                                                        : kNoMarker;
      if (marker == kNoMarker) {
        if (wall_marker == kNoMarker) wall_marker = mesh.marker_id("wall");
        marker = wall_marker;
      }
      mesh.add_boundary_edge(id(s, 0), id(t, 0), marker);
    }
  }

  for (Index b = 0; b < static_cast<Index>(plan.bodies.size()); ++b) {
    const std::vector<FrontNode> front = walk_front(plan, b);
    std::vector<Index> ids;
    ids.reserve(front.size());
    for (const FrontNode& f : front) ids.push_back(id(f.stack, f.level));
    const Loop& loop = geometry.loops[plan.bodies[b].loop];
    for (std::size_t j = 0; j < front.size(); ++j) {
      const FrontNode& f = front[j];
      if (f.level != 0 || f.edge_strip < 0 || plan.fan_strip[f.edge_strip]) continue;
      const Index seg = plan.strip_segment[f.edge_strip];
      int marker = seg < static_cast<Index>(loop.segment_marker.size()) ? loop.segment_marker[seg]
                                                                        : kNoMarker;
      if (marker == kNoMarker) marker = mesh.marker_id("wall");
      r.exposed.push_back(
          {plan.bodies[b].loop, seg, ids[(j + ids.size() - 1) % ids.size()], ids[j], marker});
    }
    r.fronts.push_back(std::move(ids));
    r.front_loop.push_back(plan.bodies[b].loop);
  }

  for (Index s = 0; s < ns; ++s) {
    for (int k = 0; k <= plan.stack_layers[s]; ++k) r.stack_nodes.push_back(id(s, k));
    r.stack_offsets.push_back(static_cast<Index>(r.stack_nodes.size()));
    r.stack_loop.push_back(plan.bodies[plan.body[s]].loop);
    r.stack_adjusted.push_back(plan.stack_layers[s] != plan.raw_aspect_layers[s] ? 1 : 0);
    r.stack_in_fan.push_back(plan.in_fan[s]);
    r.stats.max_layers = std::max<Index>(r.stats.max_layers, plan.stack_layers[s]);
  }
  const ViscousStats keep = r.stats;
  r.stats = plan.stats;
  r.stats.quads = keep.quads;
  r.stats.triangles = keep.triangles;
  r.stats.skew_splits = keep.skew_splits;
  r.stats.max_layers = keep.max_layers;
  r.stats.exposed_segments = static_cast<Index>(r.exposed.size());
  return r;
}

}  // namespace hymesh::viscous_detail
