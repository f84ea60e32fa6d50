#include "hymesh/goal_metric.hpp"

#include <cmath>
#include <fmt/format.h>

#include "hymesh/error.hpp"

namespace hymesh {

Hessian absolute(const Hessian& h) {
  // Eigenvalues m +- r of [[xx, xy], [xy, yy]]; |H| = (|l1| + |l2|)/2 I + (|l1| - |l2|)/(2r) (H - m I).
  const double m = 0.5 * (h.xx + h.yy);
  const double d = 0.5 * (h.xx - h.yy);
  const double r = std::hypot(d, h.xy);
  const double l1 = std::fabs(m + r), l2 = std::fabs(m - r);
  if (r == 0.0) return {l1, 0.0, l1};
  const double s = 0.5 * (l1 + l2), k = 0.5 * (l1 - l2) / r;
  return {s + k * d, k * h.xy, s - k * d};
}

std::vector<Hessian> goal_oriented_hessian(const Mesh& mesh, std::span<const Conserved> state,
                                           std::span<const Conserved> adjoint,
                                           const HessianOptions& options) {
  const Index nc = mesh.num_cells();
  if (static_cast<Index>(state.size()) != nc || static_cast<Index>(adjoint.size()) != nc)
    throw InputError("goal_oriented_hessian",
                     fmt::format("{} states and {} adjoint values for {} cells", state.size(),
                                 adjoint.size(), nc));
  // Per cell: F_x (4), F_y (4), psi (4).
  constexpr int kFields = 12;
  std::vector<double> values(static_cast<std::size_t>(nc) * kFields);
  for (Index c = 0; c < nc; ++c) {
    const Conserved& U = state[c];
    if (!is_physical(U))
      throw InputError(fmt::format("cell {}", c), "the state is not physical");
    const double rho = U[0], u = U[1] / rho, v = U[2] / rho, p = pressure(U);
    double* out = &values[static_cast<std::size_t>(c) * kFields];
    const double fx[4] = {U[1], U[1] * u + p, U[1] * v, u * (U[3] + p)};
    const double fy[4] = {U[2], U[2] * u, U[2] * v + p, v * (U[3] + p)};
    for (int k = 0; k < 4; ++k) {
      out[k] = fx[k];
      out[4 + k] = fy[k];
      out[8 + k] = adjoint[c][k];
    }
  }
  const CellDerivatives d = recover_derivatives(mesh, values, kFields, options);
  std::vector<Hessian> goal(static_cast<std::size_t>(nc));
  for (Index c = 0; c < nc; ++c) {
    const std::size_t base = static_cast<std::size_t>(c) * kFields;
    Hessian sum;
    for (int k = 0; k < 4; ++k) {
      const Vec2 gpsi = d.gradient[base + 8 + k];
      const Hessian hx = absolute(d.hessian[base + k]), hy = absolute(d.hessian[base + 4 + k]);
      const double wx = std::fabs(gpsi.x), wy = std::fabs(gpsi.y);
      sum.xx += wx * hx.xx + wy * hy.xx;
      sum.xy += wx * hx.xy + wy * hy.xy;
      sum.yy += wx * hx.yy + wy * hy.yy;
    }
    goal[c] = sum;
  }
  return goal;
}

}  // namespace hymesh
