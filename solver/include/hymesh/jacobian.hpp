#pragma once
// The first-order Jacobian dR/dU of the residual (residual.hpp) for the implicit scheme, on the
// cell-graph pattern (block_sparse.hpp), plus a diagonal A_c / dt_c.
//
// Interior faces use numerical_flux_jacobian (analytic). Boundary faces: slip walls and
// symmetry lines differentiate their pressure flux analytically; the other conditions chain the
// flux Jacobian with d(ghost)/d(inside), the latter by one-sided differences of the ghost state
// (4 extra ghost evaluations per boundary face).
#include <span>
#include <vector>

#include "hymesh/block_sparse.hpp"
#include "hymesh/residual.hpp"

namespace hymesh {

// The two flux-Jacobian blocks of every face (times its length), kept between assemblies.
struct JacobianWorkspace {
  std::vector<Block4> dleft;   // d(F len)/dU_left, per face (boundary faces: the whole chain)
  std::vector<Block4> dright;  // d(F len)/dU_right, per interior face
};

// J must have the cell_graph_pattern of the problem's geometry. diagonal[c] (may be empty) is
// added to each diagonal block times the identity. OpenMP over faces (each face's blocks once),
// then over rows (each row gathers its faces in a fixed order: the same result on any number of
// threads).
void assemble_jacobian(const EulerProblem& problem, std::span<const Conserved> U,
                       std::span<const double> diagonal, BlockCsr& J, JacobianWorkspace& ws);
void assemble_jacobian(const EulerProblem& problem, std::span<const Conserved> U,
                       std::span<const double> diagonal, BlockCsr& J);

}  // namespace hymesh
