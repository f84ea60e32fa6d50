// extrude_layers: parameter checks, then the stages of viscous_normals, viscous_stack,
// viscous_collision and viscous_cells in order.
#include "hymesh/viscous.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hymesh/error.hpp"
#include "viscous_detail.hpp"

namespace hymesh {

namespace {

void check_options(const ViscousOptions& o) {
  const std::string where = "viscous layers";
  auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw InputError(where, what);
  };
  require(std::isfinite(o.reduction) && o.reduction > 1.0,
          fmt::format("reduction factor must be a number above 1, got {}", o.reduction));
  require(std::isfinite(o.aspect_tolerance) && o.aspect_tolerance >= 0.0,
          fmt::format("aspect-ratio tolerance must be >= 0, got {}", o.aspect_tolerance));
  require(std::isfinite(o.test_vector_factor) && o.test_vector_factor >= 1.0,
          fmt::format("test vector factor must be >= 1, got {}", o.test_vector_factor));
  require(std::isfinite(o.front_clearance) && o.front_clearance >= 0.0,
          fmt::format("front clearance must be >= 0, got {}", o.front_clearance));
  require(o.max_layers >= 1 && o.max_layers <= 1000,
          fmt::format("max layers must be between 1 and 1000, got {}", o.max_layers));
  require(o.max_layer_step >= -1,
          fmt::format("max layer step must be >= 0 (or -1: no grading), got {}", o.max_layer_step));
  require(std::isfinite(o.fan_threshold_deg) && o.fan_threshold_deg >= 0.0 &&
              o.fan_threshold_deg < 180.0,
          fmt::format("fan threshold must be in [0, 180) degrees, got {}", o.fan_threshold_deg));
  require(std::isfinite(o.fan_max_angle_deg) && o.fan_max_angle_deg >= 1.0 &&
              o.fan_max_angle_deg <= 90.0,
          fmt::format("fan max angle must be in [1, 90] degrees, got {}", o.fan_max_angle_deg));
  require(std::isfinite(o.concave_threshold_deg) && o.concave_threshold_deg >= 0.0,
          fmt::format("concave threshold must be >= 0 degrees, got {}", o.concave_threshold_deg));
  require(o.blend_passes >= 0 && o.blend_passes <= 100,
          fmt::format("blend passes must be between 0 and 100, got {}", o.blend_passes));
  require(
      std::isfinite(o.max_cell_angle_deg) && o.max_cell_angle_deg > 90.0 &&
          o.max_cell_angle_deg <= 180.0,
      fmt::format("maximum cell angle must be in (90, 180] degrees, got {}", o.max_cell_angle_deg));
  require(
      std::isfinite(o.min_cell_angle_deg) && o.min_cell_angle_deg >= 0.0 &&
          o.min_cell_angle_deg < 90.0,
      fmt::format("minimum cell angle must be in [0, 90) degrees, got {}", o.min_cell_angle_deg));
  require(std::isfinite(o.max_skew) && o.max_skew > 0.0 && o.max_skew < 1.0,
          fmt::format("maximum skew must be in (0, 1), got {}", o.max_skew));
}

void check_loop(const Loop& loop, std::size_t index) {
  const std::string where =
      fmt::format("loop {}{}", index, loop.name.empty() ? "" : fmt::format(" ({})", loop.name));
  const double h0 = loop.first_height;
  if (!std::isfinite(h0) || h0 < 0.0)
    throw InputError(where, fmt::format("first-layer height must be a positive number (0 for no "
                                        "layers), got {}",
                                        h0));
  if (h0 == 0.0) return;
  if (!std::isfinite(loop.growth) || loop.growth <= 0.0)
    throw InputError(where,
                     fmt::format("growth rate must be a positive number, got {}", loop.growth));
  if (loop.is_outer)
    throw InputError(where, "the outer boundary cannot carry viscous layers (first height set)");
  const std::size_t n = loop.points.size();
  const auto check_factors = [&](const std::vector<double>& factors, const char* what) {
    if (factors.empty()) return;
    if (factors.size() != n)
      throw InputError(where, fmt::format("{} {} for {} points", factors.size(), what, n));
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(factors[i]) || factors[i] <= 0.0)
        throw InputError(where, fmt::format("{} {} at point {} must be a positive number", what,
                                            factors[i], i));
  };
  check_factors(loop.layer_scale, "layer factors");
  check_factors(loop.first_height_scale, "first-height factors");
  if (n < 3) throw InputError(where, fmt::format("a layered loop needs 3 points, has {}", n));
  Vec2 lo = loop.points[0], hi = loop.points[0];
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = loop.points[i];
    const Vec2 q = loop.points[(i + 1) % n];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError(where, fmt::format("point {} is not finite", i));
    if (p == q) throw InputError(where, fmt::format("segment {} has zero length", i));
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const double size = std::max(hi.x - lo.x, hi.y - lo.y);
  if (h0 >= size)
    throw InputError(where, fmt::format("first-layer height {} is not smaller than the body "
                                        "(bounding box side {})",
                                        h0, size));
}

}  // namespace

ViscousResult extrude_layers(const Geometry& geometry, const ViscousOptions& options) {
  check_options(options);
  for (std::size_t i = 0; i < geometry.loops.size(); ++i) check_loop(geometry.loops[i], i);

  using namespace viscous_detail;
  Plan plan = plan_stacks(geometry, options);
  choose_heights(plan, options);
  const SegmentTree geometry_tree = geometry_segment_tree(geometry);
  reduce_by_test_vectors(plan, geometry, geometry_tree, options);
  cap_strips_by_cells(plan, options);
  resolve_front_conflicts(plan, geometry, geometry_tree, options);
  return build_result(plan, geometry, options);
}

}  // namespace hymesh
