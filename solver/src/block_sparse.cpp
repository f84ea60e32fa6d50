#include "hymesh/block_sparse.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <stdexcept>
#include "parallel.hpp"

namespace hymesh {

using Vec4 = Eigen::Matrix<double, 4, 1>;

BlockArray& BlockArray::operator=(const BlockArray& o) {
  if (this == &o) return *this;
  own_.assign(o.begin(), o.end());
  borrowed_ = nullptr;
  size_ = 0;
  return *this;
}

BlockArray& BlockArray::operator=(BlockArray&& o) noexcept {
  if (this == &o) return *this;
  own_ = std::move(o.own_);
  borrowed_ = o.borrowed_;
  size_ = o.size_;
  o.borrowed_ = nullptr;
  o.size_ = 0;
  return *this;
}

void BlockArray::assign(std::size_t n, const Block4& b) {
  if (!borrowed_) {
    own_.assign(n, b);
    return;
  }
  if (n != size_) throw std::logic_error("BlockArray::assign: borrowed storage cannot change its size");
  std::fill(borrowed_, borrowed_ + size_, b);
}

void BlockArray::use_storage(Block4* storage) {
  if (storage == nullptr || reinterpret_cast<std::uintptr_t>(storage) % alignof(Block4) != 0)
    throw std::logic_error("BlockArray::use_storage: storage missing or not aligned for Block4");
  const std::size_t n = size();
  std::copy(begin(), end(), storage);
  own_.clear();
  own_.shrink_to_fit();
  borrowed_ = storage;
  size_ = n;
}

Index BlockCsr::find(Index i, Index j) const {
  const auto b = cols.begin() + row_offsets[i], e = cols.begin() + row_offsets[i + 1];
  const auto it = std::lower_bound(b, e, j);
  return it != e && *it == j ? static_cast<Index>(it - cols.begin()) : -1;
}

BlockCsr cell_graph_pattern(const FvGeometry& g) {
  BlockCsr A;
  const Index nc = g.num_cells();
  A.row_offsets.assign(nc + 1, 0);
  for (Index c = 0; c < nc; ++c) {
    Index n = 1;
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k)
      if (g.faces.right[g.cell_faces[k]] != kNoCell) ++n;
    A.row_offsets[c + 1] = A.row_offsets[c] + n;
  }
  A.cols.resize(A.row_offsets[nc]);
  A.diag.resize(nc);
  for (Index c = 0; c < nc; ++c) {
    Index p = A.row_offsets[c];
    A.cols[p++] = c;
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
      const Index f = g.cell_faces[k];
      if (g.faces.right[f] == kNoCell) continue;
      A.cols[p++] = g.faces.left[f] == c ? g.faces.right[f] : g.faces.left[f];
    }
    std::sort(A.cols.begin() + A.row_offsets[c], A.cols.begin() + A.row_offsets[c + 1]);
    A.diag[c] = A.find(c, c);
  }
  A.blocks.assign(A.cols.size(), Block4::Zero());
  return A;
}

void multiply(const BlockCsr& A, std::span<const double> x, std::span<double> y) {
  const Index n = A.rows();
#pragma omp parallel for schedule(static) if (n > kMinParallelLoop)
  for (Index i = 0; i < n; ++i) {
    Vec4 acc = Vec4::Zero();
    for (Index p = A.row_offsets[i]; p < A.row_offsets[i + 1]; ++p)
      acc.noalias() += A.blocks[p] * Eigen::Map<const Vec4>(x.data() + 4 * static_cast<std::size_t>(A.cols[p]));
    Eigen::Map<Vec4>(y.data() + 4 * static_cast<std::size_t>(i)) = acc;
  }
}

}  // namespace hymesh
