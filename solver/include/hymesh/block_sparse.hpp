#pragma once
// Block-sparse (4x4 blocks) matrices in CSR form on the cell adjacency graph: the layout the
// Jacobian is assembled in (jacobian.hpp). On one process the Krylov solver's matrix keeps its
// blocks in PETSc's own BAIJ value array, in the same order and layout (petsc_krylov.hpp, which
// also holds the Krylov solvers and preconditioners), so the matrix exists once.
//
// Vectors are flat: 4 values per block row.
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "hymesh/euler_flux.hpp"
#include "hymesh/fv_geometry.hpp"

namespace hymesh {

// The blocks of a BlockCsr, in its own storage or in storage that another library owns and
// that outlives it (a PETSc matrix's values, petsc_krylov.hpp: one copy of the matrix instead of
// two). A copy always owns its blocks; only use_storage borrows.
class BlockArray {
 public:
  BlockArray() = default;
  BlockArray(const BlockArray& o) : own_(o.begin(), o.end()) {}
  BlockArray(BlockArray&& o) noexcept : own_(std::move(o.own_)), borrowed_(o.borrowed_), size_(o.size_) {
    o.borrowed_ = nullptr;
    o.size_ = 0;
  }
  BlockArray& operator=(const BlockArray& o);
  BlockArray& operator=(BlockArray&& o) noexcept;

  std::size_t size() const { return borrowed_ ? size_ : own_.size(); }
  Block4* data() { return borrowed_ ? borrowed_ : own_.data(); }
  const Block4* data() const { return borrowed_ ? borrowed_ : own_.data(); }
  Block4& operator[](std::size_t k) { return data()[k]; }
  const Block4& operator[](std::size_t k) const { return data()[k]; }
  Block4* begin() { return data(); }
  Block4* end() { return data() + size(); }
  const Block4* begin() const { return data(); }
  const Block4* end() const { return data() + size(); }
  // n blocks equal to b; borrowed storage keeps its size (std::logic_error for another n).
  void assign(std::size_t n, const Block4& b);
  // Moves the blocks into `storage` (size() blocks, aligned for Block4) and uses it from then on.
  void use_storage(Block4* storage);
  bool borrowed() const { return borrowed_ != nullptr; }

 private:
  std::vector<Block4> own_;
  Block4* borrowed_ = nullptr;
  std::size_t size_ = 0;  // of the borrowed storage
};

struct BlockCsr {
  std::vector<Index> row_offsets;  // size rows + 1
  std::vector<Index> cols;         // sorted within each row
  std::vector<Index> diag;         // position of the diagonal block of each row
  BlockArray blocks;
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
