// Stacks and their directions: bisector normals, fans at sharp convex corners, blended normals
// near concave corners.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "viscous_detail.hpp"

namespace hymesh::viscous_detail {

namespace {

Vec2 rotated(Vec2 v, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

// Turning angle at point i of a loop: positive for a left turn. The domain is on the left, so a
// left turn is a concave corner of the domain (normals converge) and a right turn a convex one
// (a trailing edge seen from the flow: normals diverge).
double turning_angle(Vec2 e_in, Vec2 e_out) {
  return std::atan2(cross(e_in, e_out), dot(e_in, e_out));
}

void add_stack(Plan& plan, Index body, Index wall_node, Index point, Vec2 base, Vec2 dir,
               double spacing, bool fan) {
  plan.body.push_back(body);
  plan.wall_node.push_back(wall_node);
  plan.loop_point.push_back(point);
  plan.base.push_back(base);
  plan.dir.push_back(dir);
  plan.spacing.push_back(spacing);
  plan.in_fan.push_back(fan ? 1 : 0);
}

// Jacobi smoothing of the directions of non-fan stacks within `passes` nodes of a concave corner
// of body b. A blended direction must stay well inside the domain side of both of its node's
// segments, or the node keeps its previous direction.
void blend_concave(Plan& plan, Index b, const std::vector<double>& turn,
                   const std::vector<Vec2>& seg_normal, const ViscousOptions& options) {
  const Body& body = plan.bodies[b];
  const Index n = static_cast<Index>(turn.size());
  const int passes = options.blend_passes;
  if (passes <= 0) return;
  const double concave = radians(options.concave_threshold_deg);
  std::vector<std::uint8_t> near(n, 0);
  for (Index i = 0; i < n; ++i) {
    if (turn[i] <= concave) continue;
    for (int d = -passes; d <= passes; ++d) near[((i + d) % n + n) % n] = 1;
  }
  bool any = false;
  for (Index i = 0; i < n; ++i) any = any || near[i];
  if (!any) return;

  const Index first = body.first_stack;
  const Index count = body.num_stacks;
  std::vector<Vec2> next(count);
  const double min_dot = std::sin(radians(5.0));
  Index blended = 0;
  std::vector<std::uint8_t> changed(count, 0);
  for (int pass = 0; pass < passes; ++pass) {
    for (Index k = 0; k < count; ++k) {
      const Index s = first + k;
      next[k] = plan.dir[s];
      const Index i = plan.loop_point[s];
      if (plan.in_fan[s] || !near[i]) continue;
      const Vec2 sum =
          plan.dir[plan.prev_stack(s)] + 2.0 * plan.dir[s] + plan.dir[plan.next_stack(s)];
      if (norm(sum) == 0.0) continue;
      const Vec2 d = normalized(sum);
      const Vec2 nu_in = seg_normal[(i + n - 1) % n];
      const Vec2 nu_out = seg_normal[i];
      if (dot(d, nu_in) > min_dot && dot(d, nu_out) > min_dot) next[k] = d;
    }
    for (Index k = 0; k < count; ++k) {
      if (!(next[k] == plan.dir[first + k])) changed[k] = 1;
      plan.dir[first + k] = next[k];
    }
  }
  for (Index k = 0; k < count; ++k) blended += changed[k];
  plan.stats.blended_nodes += blended;
}

// max_layers / f, whole, at most 1000 (the bound on max_layers itself).
int layer_cap_for(int max_layers, double f) {
  return static_cast<int>(std::min(1000.0, std::ceil(static_cast<double>(max_layers) / f - 1e-9)));
}

}  // namespace

int Plan::layers_within(Index s, double h) const {
  // Offsets increase along the stack: the count is the number of levels 1.. at or below h.
  const auto first = offsets.begin() + static_cast<std::ptrdiff_t>(s) * levels();
  return static_cast<int>(std::upper_bound(first + 1, first + levels(), h) - (first + 1));
}

int Plan::layer_step(Index s, int step) const {
  if (step <= 0 || layer_factor[s] == 1.0) return step;
  return static_cast<int>(std::min(1000.0, std::ceil(static_cast<double>(step) / layer_factor[s] - 1e-9)));
}

Plan plan_stacks(const Geometry& geometry, const ViscousOptions& options) {
  Plan plan;
  plan.max_layer_step = options.max_layer_step;
  // Every stack's offsets are stored to the largest cap of all (a layer factor f raises a
  // stack's cap to max_layers / f, as uniform level 1 / f raises it for all).
  plan.max_layers = options.max_layers;
  for (const Loop& loop : geometry.loops)
    if (!loop.is_outer && loop.first_height > 0.0)
      for (double f : loop.layer_scale)
        plan.max_layers = std::max(plan.max_layers, layer_cap_for(options.max_layers, f));
  const double fan_threshold = radians(options.fan_threshold_deg);
  const double fan_step = radians(options.fan_max_angle_deg);
  for (Index li = 0; li < static_cast<Index>(geometry.loops.size()); ++li) {
    const Loop& loop = geometry.loops[li];
    if (loop.is_outer || loop.first_height <= 0.0) continue;
    const Index n = static_cast<Index>(loop.points.size());
    Body body;
    body.loop = li;
    body.first_stack = plan.num_stacks();
    body.first_node = plan.num_wall_nodes;
    body.h0 = loop.first_height;
    const Index b = static_cast<Index>(plan.bodies.size());
    plan.bodies.push_back(std::move(body));

    std::vector<Vec2> seg_normal(n);
    std::vector<double> seg_length(n);
    for (Index i = 0; i < n; ++i) {
      const Vec2 e = loop.points[(i + 1) % n] - loop.points[i];
      seg_length[i] = norm(e);
      seg_normal[i] = perp(e) / seg_length[i];
    }
    std::vector<double> turn(n);
    for (Index i = 0; i < n; ++i) {
      const Index im = (i + n - 1) % n;
      const Vec2 e_in = loop.points[i] - loop.points[im];
      const Vec2 e_out = loop.points[(i + 1) % n] - loop.points[i];
      turn[i] = turning_angle(e_in, e_out);
      const double spacing = 0.5 * (seg_length[im] + seg_length[i]);
      const Index wall = plan.bodies[b].first_node + i;
      if (options.fans && turn[i] < -fan_threshold) {
        // Normals rotating (clockwise, with the loop's right turn) from the incoming segment's
        // normal to the outgoing one's: the stack wraps the corner in cells as well shaped as
        // its neighbours' instead of one strip fanning out over the whole turn.
        const int parts = std::max(1, static_cast<int>(std::ceil(-turn[i] / fan_step)));
        for (int j = 0; j <= parts; ++j)
          add_stack(plan, b, wall, i, loop.points[i], rotated(seg_normal[im], turn[i] * j / parts),
                    spacing, true);
        ++plan.stats.fan_corners;
      } else {
        add_stack(plan, b, wall, i, loop.points[i], rotated(seg_normal[im], 0.5 * turn[i]), spacing,
                  false);
      }
    }
    plan.bodies[b].num_stacks = plan.num_stacks() - plan.bodies[b].first_stack;
    // Node offsets by summing the layer heights h0 (1 + r)^k (eq. 5.1), so that consecutive
    // differences reproduce the heights to round-off; h0 and r per stack from its loop point.
    for (Index s = plan.bodies[b].first_stack; s < plan.num_stacks(); ++s) {
      const Index p = plan.loop_point[s];
      const double f = loop.layer_scale.empty() ? 1.0 : loop.layer_scale[p];
      const double g = loop.first_height_scale.empty() ? 1.0 : loop.first_height_scale[p];
      const double r = loop.growth * f;
      double off = 0.0, h = loop.first_height * f * g;
      plan.layer_factor.push_back(f);
      plan.layer_cap.push_back(layer_cap_for(options.max_layers, f));
      plan.offsets.push_back(0.0);
      for (int k = 1; k <= plan.max_layers; ++k) {
        off += h;
        plan.offsets.push_back(off);
        h *= 1.0 + r;
      }
    }
    plan.num_wall_nodes += n;
    blend_concave(plan, b, turn, seg_normal, options);
  }

  const Index ns = plan.num_stacks();
  plan.fan_strip.resize(ns);
  plan.strip_segment.resize(ns);
  for (Index s = 0; s < ns; ++s) {
    const bool fan = plan.wall_node[s] == plan.wall_node[plan.next_stack(s)];
    plan.fan_strip[s] = fan ? 1 : 0;
    plan.strip_segment[s] = fan ? -1 : plan.loop_point[s];
  }
  plan.stats.bodies = static_cast<Index>(plan.bodies.size());
  plan.stats.stacks = ns;
  return plan;
}

}  // namespace hymesh::viscous_detail
