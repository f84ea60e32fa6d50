#pragma once
// Block-sparse (4x4 blocks) matrices in CSR form on the cell adjacency graph: the layout the
// Jacobian is assembled in (jacobian.hpp) before PETSc takes it (petsc_krylov.hpp, which also
// holds the Krylov solvers and preconditioners).
//
// Vectors are flat: 4 values per block row.
#include <functional>
#include <span>
#include <vector>

#include "hymesh/euler_flux.hpp"
#include "hymesh/fv_geometry.hpp"

namespace hymesh {

struct BlockCsr {
  std::vector<Index> row_offsets;  // size rows + 1
  std::vector<Index> cols;         // sorted within each row
  std::vector<Index> diag;         // position of the diagonal block of each row
  std::vector<Block4> blocks;
  Index rows() const { return static_cast<Index>(row_offsets.size()) - 1; }
  // Position of block (i, j), or -1.
  Index find(Index i, Index j) const;
};

// The pattern of the cell graph: row c holds c and its face neighbours; blocks zeroed.
BlockCsr cell_graph_pattern(const FvGeometry& g);

// y = A x (OpenMP over rows).
void multiply(const BlockCsr& A, std::span<const double> x, std::span<double> y);

// y = A x for a matrix given only as a product (a matrix-free Jacobian): petsc_krylov.hpp.
using LinearOperator = std::function<void(std::span<const double> x, std::span<double> y)>;

}  // namespace hymesh
