#pragma once
// Block-sparse (4x4 blocks) matrices in CSR form on the cell adjacency graph, a block ILU(0)
// factorisation on the same pattern, and restarted right-preconditioned GMRES (Saad and Schultz
// 1986; Saad, "Iterative Methods for Sparse Linear Systems", 2nd ed., alg. 9.5 and 10.4).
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

// Block ILU(0): L (unit block lower) and U on A's pattern, the inverted diagonal blocks of U kept.
// The factorization works on A with rows and columns renumbered in reverse Cuthill-McKee order:
// ILU(0) drops fill, and how much it drops depends on the ordering. In the order cells come in
// from a mesh file or our mesher (neighbours far apart in index), the dropped fill makes the
// preconditioner too weak for GMRES at large CFL numbers; a banded ordering keeps it strong.
// After factorize_ilu0 every block of lu and inv_diag holds its factor block TRANSPOSED (so its
// storage reads as the column-major block): apply_ilu0 multiplies column by column.
struct BlockIlu0 {
  BlockCsr lu;                   // factors of P A P^T: row and column indices in the new order
  std::vector<Block4> inv_diag;  // per new row
  std::vector<Index> order;      // new row -> row of A (computed once per pattern)
  std::vector<Index> source;     // block of lu -> position of that block in A (once per pattern)
};
// Reverse Cuthill-McKee ordering of A's graph (every connected component, each started from a
// pseudo-peripheral row): order[new] = old.
std::vector<Index> reverse_cuthill_mckee(const BlockCsr& A);
// Throws std::runtime_error naming the row when a pivot block is singular.
void factorize_ilu0(const BlockCsr& A, BlockIlu0& ilu);
// x = (LU)^-1 b. The second form takes a scratch vector (resized to b's size) kept by the caller.
void apply_ilu0(const BlockIlu0& ilu, std::span<const double> b, std::span<double> x);
void apply_ilu0(const BlockIlu0& ilu, std::span<const double> b, std::span<double> x, std::vector<double>& scratch);

struct GmresOptions {
  int restart = 40;
  int max_iterations = 80;
  double relative_tolerance = 1e-2;
};
struct GmresResult {
  int iterations = 0;
  double relative_residual = 1.0;
};
// Krylov basis and scratch vectors kept between solves: fresh allocations of this size cost
// page faults on every call.
struct GmresWorkspace {
  std::vector<std::vector<double>> basis;
  std::vector<double> w, z, r;
  std::vector<double> ilu_scratch;  // apply_ilu0's vector in the factor's order
};
// Solves A x = b with right preconditioning by ilu, starting from x = 0.
GmresResult gmres(const BlockCsr& A, const BlockIlu0& ilu, std::span<const double> b, std::span<double> x,
                  const GmresOptions& opt, GmresWorkspace& ws);
// The same with A given as an operator y = A x (matrix-free Newton-Krylov).
using LinearOperator = std::function<void(std::span<const double> x, std::span<double> y)>;
GmresResult gmres(const LinearOperator& A, const BlockIlu0& ilu, std::span<const double> b, std::span<double> x,
                  const GmresOptions& opt, GmresWorkspace& ws);

}  // namespace hymesh
