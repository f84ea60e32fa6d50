#include "hymesh/jacobian.hpp"

#include <algorithm>
#include <cmath>
#include "parallel.hpp"

namespace hymesh {

namespace {

// d(F . n)/dU of the pressure-only wall flux (0, p n, 0).
Block4 wall_flux_jacobian(const Conserved& U, Vec2 n) {
  const std::array<double, 4> g = pressure_gradient(U);
  const Eigen::Matrix<double, 1, 4> dp{g[0], g[1], g[2], g[3]};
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
                       std::span<const double> diagonal, BlockCsr& J, JacobianWorkspace& ws) {
  const FvGeometry& g = *problem.geometry;
  const Index nc = g.num_cells(), nf = g.num_faces(), ni = g.faces.num_interior;
  ws.dleft.resize(nf);
  ws.dright.resize(static_cast<std::size_t>(ni));
  // Each face's two blocks once (times the face length), then every row gathers its own.
#pragma omp parallel for schedule(static) if (nf > kMinParallelLoop)
  for (Index f = 0; f < nf; ++f) {
    const double len = g.length[f];
    if (f >= ni) {
      ws.dleft[f] = len * boundary_flux_jacobian(problem, f, U[g.faces.left[f]]);
      continue;
    }
    Block4 JL, JR;
    numerical_flux_jacobian(problem.disc.flux, U[g.faces.left[f]], U[g.faces.right[f]], g.normal[f], JL, JR);
    ws.dleft[f] = len * JL;
    ws.dright[f] = len * JR;
  }
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    const Index rb = J.row_offsets[c], re = J.row_offsets[c + 1];
    for (Index p = rb; p < re; ++p) J.blocks[p].setZero();
    Block4& D = J.blocks[J.diag[c]];
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
      const Index f = g.cell_faces[k];
      const Index l = g.faces.left[f], r = g.faces.right[f];
      if (r == kNoCell) {
        D += ws.dleft[f];
        continue;
      }
      // R_l gets +F len, R_r gets -F len.
      const Index other = l == c ? r : l;
      const Index p = static_cast<Index>(std::lower_bound(J.cols.begin() + rb, J.cols.begin() + re, other) -
                                         J.cols.begin());
      if (l == c) {
        D += ws.dleft[f];
        J.blocks[p] += ws.dright[f];
      } else {
        D -= ws.dright[f];
        J.blocks[p] -= ws.dleft[f];
      }
    }
    if (!diagonal.empty()) D.diagonal().array() += diagonal[c];
  }
}

void assemble_jacobian(const EulerProblem& problem, std::span<const Conserved> U,
                       std::span<const double> diagonal, BlockCsr& J) {
  JacobianWorkspace ws;
  assemble_jacobian(problem, U, diagonal, J, ws);
}

}  // namespace hymesh
