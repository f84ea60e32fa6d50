#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "hymesh/block_sparse.hpp"
#include "solver_test_meshes.hpp"

using namespace hymesh;

namespace {

// The face neighbours of every cell, from the faces directly.
std::vector<std::set<Index>> neighbours(const FvGeometry& g) {
  std::vector<std::set<Index>> n(static_cast<std::size_t>(g.num_cells()));
  for (Index f = 0; f < g.faces.num_interior; ++f) {
    n[g.faces.left[f]].insert(g.faces.right[f]);
    n[g.faces.right[f]].insert(g.faces.left[f]);
  }
  return n;
}

}  // namespace

// Row c holds c and its face neighbours, sorted, each once; diag points at (c, c); find locates
// every stored block and nothing else.
TEST(BlockSparse, PatternIsTheCellGraphWithItsDiagonal) {
  for (const Mesh& mesh : {test::triangle_mesh(5), test::polygon_mesh(8), test::hybrid_mesh(6)}) {
    const FvGeometry g = build_fv_geometry(mesh);
    const BlockCsr A = cell_graph_pattern(g);
    const auto nb = neighbours(g);
    ASSERT_EQ(A.rows(), g.num_cells());
    ASSERT_EQ(A.blocks.size(), A.cols.size());
    for (Index c = 0; c < A.rows(); ++c) {
      std::set<Index> want = nb[c];
      want.insert(c);
      const std::vector<Index> row(A.cols.begin() + A.row_offsets[c], A.cols.begin() + A.row_offsets[c + 1]);
      EXPECT_TRUE(std::is_sorted(row.begin(), row.end()));
      EXPECT_EQ(std::set<Index>(row.begin(), row.end()), want) << "row " << c;
      EXPECT_EQ(row.size(), want.size()) << "row " << c;
      EXPECT_EQ(A.cols[A.diag[c]], c);
      for (Index j = 0; j < A.rows(); ++j) {
        const Index p = A.find(c, j);
        if (want.count(j)) {
          ASSERT_GE(p, A.row_offsets[c]);
          EXPECT_EQ(A.cols[p], j);
        } else {
          EXPECT_EQ(p, -1) << c << " " << j;
        }
      }
    }
    for (const Block4& b : A.blocks) EXPECT_TRUE(b.isZero(0.0));
  }
}

// y = A x against the same matrix assembled densely.
TEST(BlockSparse, MultiplyMatchesTheDenseProduct) {
  const FvGeometry g = build_fv_geometry(test::hybrid_mesh(6));
  BlockCsr A = cell_graph_pattern(g);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Index n = 4 * A.rows();
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < A.rows(); ++i)
    for (Index p = A.row_offsets[i]; p < A.row_offsets[i + 1]; ++p) {
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) A.blocks[p](r, c) = u(rng);
      dense.block<4, 4>(4 * i, 4 * A.cols[p]) = A.blocks[p];
    }
  Eigen::VectorXd x(n);
  for (Index k = 0; k < n; ++k) x[k] = u(rng);
  std::vector<double> y(static_cast<std::size_t>(n), 123.0);  // overwritten, not added to
  multiply(A, std::span<const double>(x.data(), static_cast<std::size_t>(n)), y);
  const Eigen::VectorXd want = dense * x;
  for (Index k = 0; k < n; ++k) EXPECT_NEAR(y[k], want[k], 1e-13) << k;
}

// Borrowed blocks are read and written in place; a copy of them owns its own; the borrowed
// storage cannot change size.
TEST(BlockSparse, BorrowedBlocksStayInTheirStorageAndCopiesOwnTheirs) {
  BlockArray a;
  a.assign(3, Block4::Identity());
  std::vector<Block4> storage(3, Block4::Zero());
  a.use_storage(storage.data());
  EXPECT_TRUE(a.borrowed());
  EXPECT_EQ(a.data(), storage.data());
  EXPECT_TRUE(storage[2].isIdentity(0.0));  // the values moved into the storage
  a[1] *= 3.0;
  EXPECT_EQ(storage[1](0, 0), 3.0);
  BlockArray copy = a;
  EXPECT_FALSE(copy.borrowed());
  copy[1].setZero();
  EXPECT_EQ(storage[1](0, 0), 3.0);
  a.assign(3, Block4::Zero());
  EXPECT_TRUE(storage[0].isZero(0.0));
  EXPECT_THROW(a.assign(4, Block4::Zero()), std::logic_error);
  BlockArray moved = std::move(a);
  EXPECT_EQ(moved.data(), storage.data());
  EXPECT_THROW(moved.use_storage(nullptr), std::logic_error);
}
