#include "hymesh/hessian_recovery.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "hymesh/cell_rings.hpp"
#include "hymesh/error.hpp"

namespace hymesh {

Hessian cell_area_covariance(const Mesh& mesh, Index c) {
  const auto nodes = mesh.cell(c);
  const Vec2 g = cell_centroid(mesh, c);
  // Fan of triangles (g, p_k, p_k+1): for a triangle with vertices q0, q1, q2 (relative to g),
  // integral x x^T dA = A/12 (sum q q^T + (sum q)(sum q)^T).
  double area = 0.0, xx = 0.0, xy = 0.0, yy = 0.0;
  const std::size_t n = nodes.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 q1 = mesh.points[nodes[k]] - g;
    const Vec2 q2 = mesh.points[nodes[(k + 1) % n]] - g;
    const double a = 0.5 * cross(q1, q2);
    const Vec2 s = q1 + q2;  // q0 = 0
    xx += a / 12.0 * (q1.x * q1.x + q2.x * q2.x + s.x * s.x);
    xy += a / 12.0 * (q1.x * q1.y + q2.x * q2.y + s.x * s.y);
    yy += a / 12.0 * (q1.y * q1.y + q2.y * q2.y + s.y * s.y);
    area += a;
  }
  return {xx / area, xy / area, yy / area};
}

std::vector<Hessian> recover_hessian(const Mesh& mesh, std::span<const double> cell_values,
                                     const HessianOptions& options) {
  return recover_derivatives(mesh, cell_values, 1, options).hessian;
}

CellDerivatives recover_derivatives(const Mesh& mesh, std::span<const double> cell_values, int fields,
                                    const HessianOptions& options) {
  const Index nc = mesh.num_cells();
  if (fields < 1) throw InputError("recover_hessian", fmt::format("{} fields", fields));
  const std::size_t nf = static_cast<std::size_t>(fields);
  if (cell_values.size() != nf * static_cast<std::size_t>(nc))
    throw InputError("recover_hessian", fmt::format("{} values for {} cells", cell_values.size(), nc));
  for (std::size_t i = 0; i < cell_values.size(); ++i)
    if (!std::isfinite(cell_values[i]))
      throw InputError(fmt::format("cell {}", i / nf), "field value is not finite");

  const NodeCells n2c = build_node_cells(mesh);

  std::vector<Vec2> centroid(nc);
  std::vector<Hessian> covariance(nc);
  for (Index c = 0; c < nc; ++c) {
    centroid[c] = cell_centroid(mesh, c);
    covariance[c] = cell_area_covariance(mesh, c);
  }

  CellDerivatives result;
  result.gradient.assign(nf * static_cast<std::size_t>(nc), Vec2{});
  result.hessian.assign(nf * static_cast<std::size_t>(nc), Hessian{});
#pragma omp parallel
  {
    std::vector<Index> hood, next;
    std::vector<char> seen(nc, 0);
#pragma omp for schedule(static)
    for (Index i = 0; i < nc; ++i) {
      // Grow rings until the fit has enough equations: ring k+1 is the vertex ring of ring k.
      hood.assign(1, i);
      std::size_t ring_start = 0;
      for (int ring = 0; ring < options.max_rings &&
                         static_cast<int>(hood.size()) < options.min_neighbours + 1;
           ++ring) {
        const std::size_t ring_end = hood.size();
        for (std::size_t k = 0; k < hood.size(); ++k) seen[hood[k]] = 1;
        for (std::size_t k = ring_start; k < ring_end; ++k) {
          next.clear();
          vertex_ring(mesh, n2c, hood[k], seen, next);
          seen[hood[k]] = 1;  // vertex_ring clears its centre cell's mark
          for (Index j : next) {
            seen[j] = 1;  // keep marked so later cells of this ring do not add it again
            hood.push_back(j);
          }
        }
        for (Index j : hood) seen[j] = 0;
        ring_start = ring_end;
      }

      // Local length scale: the largest distance in the neighbourhood, so the unknowns are O(1).
      double scale = 0.0;
      for (Index j : hood) scale = std::max(scale, norm(centroid[j] - centroid[i]));
      if (scale == 0.0) scale = 1.0;

      const int m = static_cast<int>(hood.size());
      Eigen::MatrixXd a(m, 6);
      Eigen::MatrixXd rhs(m, fields);
      for (int r = 0; r < m; ++r) {
        const Index j = hood[r];
        const Vec2 d = (centroid[j] - centroid[i]) / scale;
        const Hessian& s = covariance[j];
        const double sxx = s.xx / (scale * scale), sxy = s.xy / (scale * scale),
                     syy = s.yy / (scale * scale);
        // The cell itself keeps weight 1; neighbours weigh 1/|d|^2 (|d| <= 1 after scaling).
        const double w = (j == i) ? 1.0 : 1.0 / std::max(dot(d, d), 1e-12);
        const double sw = std::sqrt(w);
        a(r, 0) = sw;
        a(r, 1) = sw * d.x;
        a(r, 2) = sw * d.y;
        a(r, 3) = sw * 0.5 * (d.x * d.x + sxx);
        a(r, 4) = sw * (d.x * d.y + sxy);
        a(r, 5) = sw * 0.5 * (d.y * d.y + syy);
        for (int k = 0; k < fields; ++k) rhs(r, k) = sw * cell_values[static_cast<std::size_t>(j) * nf + k];
      }
      // Not enough data for curvature: the field is treated as locally flat (zero derivatives).
      if (m < 6) continue;
      const Eigen::MatrixXd x = a.colPivHouseholderQr().solve(rhs);
      const double inv = 1.0 / scale, inv2 = inv * inv;
      for (int k = 0; k < fields; ++k) {
        if (!x.col(k).allFinite()) continue;
        const std::size_t out = static_cast<std::size_t>(i) * nf + k;
        result.gradient[out] = {x(1, k) * inv, x(2, k) * inv};
        result.hessian[out] = {x(3, k) * inv2, x(4, k) * inv2, x(5, k) * inv2};
      }
    }
  }
  return result;
}

}  // namespace hymesh
