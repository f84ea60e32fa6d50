#include "hymesh/jacobian.hpp"

#include <algorithm>
#include <cmath>
#include "parallel.hpp"

namespace hymesh {

namespace {

// d(F . n)/dU of the pressure-only wall flux (0, p n, 0).
Block4 wall_flux_jacobian(const Conserved& U, Vec2 n) {
  const double u = U[1] / U[0], v = U[2] / U[0];
  const Eigen::Matrix<double, 1, 4> dp{0.5 * kGm1 * (u * u + v * v), -kGm1 * u, -kGm1 * v, kGm1};
  Block4 J = Block4::Zero();
  J.row(1) = n.x * dp;
  J.row(2) = n.y * dp;
  return J;
}

Block4 boundary_flux_jacobian(const EulerProblem& problem, Index f, const Conserved& U) {
  const FvGeometry& g = *problem.geometry;
  const BoundaryCondition& bc = problem.boundary[g.faces.marker[f]];
  const Vec2 n = g.normal[f], x = g.face_center[f];
  if (is_wall(bc.kind)) return wall_flux_jacobian(U, n);
  const Conserved G = boundary_ghost_state(bc, U, n, x, f);
  Block4 JL, JR;
  numerical_flux_jacobian(problem.disc.flux, U, G, n, JL, JR);
  if (bc.kind == BcKind::supersonic_inflow || bc.kind == BcKind::dirichlet) return JL;  // ghost fixed
  if (bc.kind == BcKind::supersonic_outflow) return JL + JR;
  Block4 dG;
  for (int j = 0; j < 4; ++j) {
    Conserved Up = U;
    const double h = 1e-7 * (std::abs(U[j]) + std::abs(U[0]));
    Up[j] += h;
    const Conserved Gp = boundary_ghost_state(bc, Up, n, x, f);
    for (int i = 0; i < 4; ++i) dG(i, j) = (Gp[i] - G[i]) / h;
  }
  return JL + JR * dG;
}

}  // namespace

void assemble_jacobian(const EulerProblem& problem, std::span<const Conserved> U,
                       std::span<const double> diagonal, BlockCsr& J) {
  const FvGeometry& g = *problem.geometry;
  const Index nc = g.num_cells();
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    const Index rb = J.row_offsets[c], re = J.row_offsets[c + 1];
    for (Index p = rb; p < re; ++p) J.blocks[p].setZero();
    Block4& D = J.blocks[J.diag[c]];
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
      const Index f = g.cell_faces[k];
      const double len = g.length[f];
      const Index l = g.faces.left[f], r = g.faces.right[f];
      if (r == kNoCell) {
        D += len * boundary_flux_jacobian(problem, f, U[c]);
        continue;
      }
      Block4 JL, JR;
      numerical_flux_jacobian(problem.disc.flux, U[l], U[r], g.normal[f], JL, JR);
      // R_l gets +F len, R_r gets -F len.
      const Index other = l == c ? r : l;
      const Index p = static_cast<Index>(std::lower_bound(J.cols.begin() + rb, J.cols.begin() + re, other) -
                                         J.cols.begin());
      if (l == c) {
        D += len * JL;
        J.blocks[p] += len * JR;
      } else {
        D -= len * JR;
        J.blocks[p] -= len * JL;
      }
    }
    if (!diagonal.empty()) D.diagonal().array() += diagonal[c];
  }
}

}  // namespace hymesh
