// Stack heights: geometric growth to near unit aspect ratio (eqs. 5.1-5.2), and caps where the
// normals of neighbouring stacks converge.
#include <algorithm>

#include "viscous_detail.hpp"

namespace hymesh::viscous_detail {

namespace {

// The aspect-ratio rule alone leaves notches where the surface spacing jumps (the short
// segments at a trailing edge beside a long blunt base): a stack much lower than both
// neighbours, whose sides form a deep slot that the stitching triangles cannot fill well.
// Raise each local minimum to the lower of its neighbours, then limit the difference between
// neighbours to `step` layers by lowering the taller one (forward and backward sweeps around the
// loop until nothing changes). Both compare heights, not counts: beside a stack with layer factor
// f (its layers f times as thin, layer_scale) the same height takes 1 / f times the layers, and a
// count rule would cut the finer stacks to a fraction of their neighbours' height (the split
// shock foot of docs/adapt). Without factors every stack has the same offsets and the
// rule is the count rule exactly.
void grade_layers(Plan& plan, int step) {
  if (step < 0) return;
  std::vector<int>& n = plan.aspect_layers;
  for (const Body& b : plan.bodies) {
    const Index first = b.first_stack, count = b.num_stacks;
    if (count < 3) continue;
    auto stack = [&](Index k) { return first + ((k % count) + count) % count; };
    // Layers of stack k reaching at most the current height of stack j.
    auto level_with = [&](Index k, Index j) {
      return plan.layers_within(stack(k), plan.height(stack(j), n[stack(j)]));
    };
    for (Index k = 0; k < count; ++k) {
      const Index s = stack(k);
      const int low = std::min({level_with(k, k - 1), level_with(k, k + 1), plan.layer_cap[s]});
      if (n[s] < low) n[s] = low;
    }
    for (bool changed = true; changed;) {
      changed = false;
      for (Index k = 0; k < 2 * count; ++k) {
        const Index s = stack(k);
        const int limit = level_with(k, k - 1) + plan.layer_step(s, step);
        if (n[s] > limit) n[s] = limit, changed = true;
      }
      for (Index k = 2 * count; k > 0; --k) {
        const Index s = stack(k);
        const int limit = level_with(k, k + 1) + plan.layer_step(s, step);
        if (n[s] > limit) n[s] = limit, changed = true;
      }
    }
  }
}

}  // namespace

void choose_heights(Plan& plan, const ViscousOptions& options) {
  const Index ns = plan.num_stacks();
  plan.aspect_layers.assign(ns, 0);
  for (Index s = 0; s < ns; ++s) {
    // Add layers until the outermost one is at least spacing / (1 + tol) high: its aspect ratio
    // (surface spacing over height) is then at most 1 + tol, and the layer below it was still
    // flatter than that, so the stack ends at the first near-unit cell.
    const double target = plan.spacing[s] / (1.0 + options.aspect_tolerance);
    int n = 1;
    while (n < plan.layer_cap[s] && plan.height(s, n) - plan.height(s, n - 1) < target) ++n;
    plan.aspect_layers[s] = n;
  }
  plan.raw_aspect_layers = plan.aspect_layers;
  grade_layers(plan, options.max_layer_step);
  plan.wanted = plan.aspect_layers;

  // Where the rays of two neighbouring stacks cross at distances u and v, cells between them
  // shrink to nothing there; stop both at half that distance so the outer cell keeps at least
  // half the width of its base (concave corners such as the 30P30N cove).
  for (Index s = 0; s < ns; ++s) {
    if (plan.fan_strip[s]) continue;
    const Index t = plan.next_stack(s);
    const double det = cross(plan.dir[s], plan.dir[t]);
    if (det == 0.0) continue;
    const Vec2 w = plan.base[t] - plan.base[s];
    const double u = cross(w, plan.dir[t]) / det;
    const double v = cross(w, plan.dir[s]) / det;
    if (u <= 0.0 || v <= 0.0) continue;
    plan.wanted[s] = std::min(plan.wanted[s], plan.layers_within(s, 0.5 * u));
    plan.wanted[t] = std::min(plan.wanted[t], plan.layers_within(t, 0.5 * v));
  }
}

}  // namespace hymesh::viscous_detail
