#include "hymesh/block_sparse.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
#include "parallel.hpp"

namespace hymesh {

using Vec4 = Eigen::Matrix<double, 4, 1>;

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

namespace {
struct LevelInfo {
  std::size_t levels = 0;      // depth of the breadth-first level structure
  std::size_t last_level = 0;  // index in `out` where the deepest level starts
};

// Rows reachable from `start` by breadth-first search, in Cuthill-McKee order (neighbours by
// increasing degree), appended to `out`.
LevelInfo cuthill_mckee_from(const BlockCsr& A, Index start, std::vector<char>& seen, std::vector<Index>& out,
                             std::vector<Index>& nbrs) {
  const auto degree = [&](Index r) { return A.row_offsets[r + 1] - A.row_offsets[r]; };
  LevelInfo info;
  std::size_t head = out.size();
  info.last_level = head;
  out.push_back(start);
  seen[start] = 1;
  std::size_t level_end = out.size();
  info.levels = 1;
  while (head < out.size()) {
    if (head == level_end) {
      info.last_level = head;
      level_end = out.size();
      ++info.levels;
    }
    const Index r = out[head++];
    nbrs.clear();
    for (Index p = A.row_offsets[r]; p < A.row_offsets[r + 1]; ++p)
      if (!seen[A.cols[p]]) {
        seen[A.cols[p]] = 1;
        nbrs.push_back(A.cols[p]);
      }
    std::sort(nbrs.begin(), nbrs.end(), [&](Index a, Index b) {
      return degree(a) != degree(b) ? degree(a) < degree(b) : a < b;
    });
    out.insert(out.end(), nbrs.begin(), nbrs.end());
  }
  return info;
}
}  // namespace

std::vector<Index> reverse_cuthill_mckee(const BlockCsr& A) {
  const Index n = A.rows();
  std::vector<Index> order;
  order.reserve(n);
  std::vector<char> seen(n, 0);
  std::vector<Index> trial, nbrs;
  for (Index s = 0; s < n; ++s) {
    if (seen[s]) continue;
    // Pseudo-peripheral start (George and Liu): restart from a node of the deepest level while
    // that deepens the level structure; a few rounds suffice.
    Index start = s;
    std::size_t depth = 0;
    for (int round = 0; round < 4; ++round) {
      trial.clear();
      const LevelInfo info = cuthill_mckee_from(A, start, seen, trial, nbrs);
      for (Index r : trial) seen[r] = 0;  // a trial visits only this component: undo its marks
      if (round > 0 && info.levels <= depth) break;
      depth = info.levels;
      start = trial[info.last_level];
    }
    cuthill_mckee_from(A, start, seen, order, nbrs);
  }
  std::reverse(order.begin(), order.end());
  return order;
}

void factorize_ilu0(const BlockCsr& A, BlockIlu0& ilu) {
  const Index n = A.rows();
  if (static_cast<Index>(ilu.order.size()) != n || ilu.lu.cols.size() != A.cols.size()) {
    ilu.order = reverse_cuthill_mckee(A);
    // The permuted pattern, built once.
    std::vector<Index> position(n);
    for (Index i = 0; i < n; ++i) position[ilu.order[i]] = i;
    BlockCsr& P = ilu.lu;
    P.row_offsets.assign(n + 1, 0);
    for (Index i = 0; i < n; ++i)
      P.row_offsets[i + 1] = P.row_offsets[i] + (A.row_offsets[ilu.order[i] + 1] - A.row_offsets[ilu.order[i]]);
    P.cols.resize(A.cols.size());
    P.diag.resize(n);
    P.blocks.assign(A.blocks.size(), Block4::Zero());
    for (Index i = 0; i < n; ++i) {
      const Index o = ilu.order[i];
      Index q = P.row_offsets[i];
      for (Index p = A.row_offsets[o]; p < A.row_offsets[o + 1]; ++p) P.cols[q++] = position[A.cols[p]];
      std::sort(P.cols.begin() + P.row_offsets[i], P.cols.begin() + P.row_offsets[i + 1]);
      P.diag[i] = P.find(i, i);
    }
    ilu.source.resize(P.cols.size());
    for (Index i = 0; i < n; ++i)
      for (Index p = P.row_offsets[i]; p < P.row_offsets[i + 1]; ++p)
        ilu.source[p] = A.find(ilu.order[i], ilu.order[P.cols[p]]);
  }
  BlockCsr& M = ilu.lu;
  // Copy A's blocks into the permuted pattern.
#pragma omp parallel for schedule(static) if (n > kMinParallelLoop)
  for (Index i = 0; i < n; ++i)
    for (Index p = M.row_offsets[i]; p < M.row_offsets[i + 1]; ++p) M.blocks[p] = A.blocks[ilu.source[p]];
  ilu.inv_diag.resize(n);
  // IKJ variant of ILU(0) (Saad alg. 10.4) on blocks: row i is eliminated by the earlier rows
  // k < i it touches, keeping only fill that lands on the existing pattern.
  for (Index i = 0; i < n; ++i) {
    const Index rb = M.row_offsets[i], re = M.row_offsets[i + 1];
    for (Index p = rb; p < re && M.cols[p] < i; ++p) {
      const Index k = M.cols[p];
      M.blocks[p] = M.blocks[p] * ilu.inv_diag[k];
      const Block4 Lik = M.blocks[p];
      // Merge row k (columns > k) into row i (columns > k).
      Index q = M.diag[k] + 1;
      const Index qe = M.row_offsets[k + 1];
      Index s = p + 1;
      while (q < qe && s < re) {
        if (M.cols[q] < M.cols[s]) {
          ++q;
        } else if (M.cols[q] > M.cols[s]) {
          ++s;
        } else {
          M.blocks[s].noalias() -= Lik * M.blocks[q];
          ++q;
          ++s;
        }
      }
    }
    // Eigen's closed-form 4x4 inverse (cofactors); a pivot is singular when the inverse is not
    // finite or its condition number (infinity norm) passes 1e14.
    const Block4& D = M.blocks[M.diag[i]];
    ilu.inv_diag[i] = D.inverse();
    const double cond = D.cwiseAbs().rowwise().sum().maxCoeff() * ilu.inv_diag[i].cwiseAbs().rowwise().sum().maxCoeff();
    if (!std::isfinite(cond) || cond > 1e14)
      throw std::runtime_error(fmt::format("ILU(0): singular pivot block in row (cell) {}", ilu.order[i]));
  }
  // The sweeps of apply_ilu0 multiply the blocks column by column (SIMD along the column, no
  // horizontal sums): store every factor block transposed, i.e. in column-major order.
#pragma omp parallel for schedule(static) if (n > kMinParallelLoop)
  for (Index i = 0; i < n; ++i) {
    for (Index p = M.row_offsets[i]; p < M.row_offsets[i + 1]; ++p) M.blocks[p].transposeInPlace();
    ilu.inv_diag[i].transposeInPlace();
  }
}

void apply_ilu0(const BlockIlu0& ilu, std::span<const double> b, std::span<double> x, std::vector<double>& scratch) {
  // Solved on a copy of b gathered into the new order: the triangular sweeps then read their
  // neighbours from a banded window of one contiguous array instead of scattered positions.
  const BlockCsr& M = ilu.lu;
  const Index n = M.rows();
  scratch.resize(4 * static_cast<std::size_t>(n));
  double* t = scratch.data();
  const auto at = [](Index i) { return 4 * static_cast<std::size_t>(i); };
  using ColBlock = Eigen::Map<const Eigen::Matrix4d>;  // a factor block, stored column-major
  const auto block = [&](Index p) { return ColBlock(M.blocks[p].data()); };
  for (Index i = 0; i < n; ++i) Eigen::Map<Vec4>(t + at(i)) = Eigen::Map<const Vec4>(b.data() + at(ilu.order[i]));
  for (Index i = 0; i < n; ++i) {
    Vec4 acc = Eigen::Map<const Vec4>(t + at(i));
    for (Index p = M.row_offsets[i]; p < M.diag[i]; ++p)
      acc.noalias() -= block(p) * Eigen::Map<const Vec4>(t + at(M.cols[p]));
    Eigen::Map<Vec4>(t + at(i)) = acc;
  }
  for (Index i = n - 1; i >= 0; --i) {
    Vec4 acc = Eigen::Map<const Vec4>(t + at(i));
    for (Index p = M.diag[i] + 1; p < M.row_offsets[i + 1]; ++p)
      acc.noalias() -= block(p) * Eigen::Map<const Vec4>(t + at(M.cols[p]));
    Eigen::Map<Vec4>(t + at(i)) = ColBlock(ilu.inv_diag[i].data()) * acc;
  }
  for (Index i = 0; i < n; ++i) Eigen::Map<Vec4>(x.data() + at(ilu.order[i])) = Eigen::Map<const Vec4>(t + at(i));
}

void apply_ilu0(const BlockIlu0& ilu, std::span<const double> b, std::span<double> x) {
  std::vector<double> scratch;
  apply_ilu0(ilu, b, x, scratch);
}

GmresResult gmres(const BlockCsr& A, const BlockIlu0& ilu, std::span<const double> b, std::span<double> x,
                  const GmresOptions& opt, GmresWorkspace& ws) {
  const LinearOperator op = [&A](std::span<const double> in, std::span<double> out) { multiply(A, in, out); };
  return gmres(op, ilu, b, x, opt, ws);
}

GmresResult gmres(const LinearOperator& A, const BlockIlu0& ilu, std::span<const double> b, std::span<double> x,
                  const GmresOptions& opt, GmresWorkspace& ws) {
  using Vector = Eigen::VectorXd;
  using Map = Eigen::Map<Vector>;
  const Eigen::Index N = static_cast<Eigen::Index>(b.size());
  const std::size_t n = b.size();
  const int m = std::max(opt.restart, 1);
  Eigen::Map<const Vector> bv(b.data(), N);
  Map xv(x.data(), N);
  xv.setZero();
  GmresResult res;
  const double bnorm = bv.norm();
  if (bnorm == 0.0) {
    res.relative_residual = 0.0;
    return res;
  }
  ws.w.resize(n);
  ws.z.resize(n);
  ws.r.resize(n);
  if (ws.basis.size() < static_cast<std::size_t>(m + 1)) ws.basis.resize(m + 1);
  const auto basis = [&](int i) {
    if (ws.basis[i].size() != n) ws.basis[i].resize(n);
    return Map(ws.basis[i].data(), N);
  };
  Map w(ws.w.data(), N), z(ws.z.data(), N), r(ws.r.data(), N);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
  Vector cs(m), sn(m), gvec(m + 1);
  r = bv;
  double beta = bnorm;
  while (res.iterations < opt.max_iterations) {
    basis(0) = r / beta;
    gvec.setZero();
    gvec[0] = beta;
    int j = 0;
    for (; j < m && res.iterations < opt.max_iterations; ++j) {
      ++res.iterations;
      apply_ilu0(ilu, ws.basis[j], ws.z, ws.ilu_scratch);
      A(ws.z, ws.w);
      // Modified Gram-Schmidt.
      for (int i = 0; i <= j; ++i) {
        H(i, j) = w.dot(basis(i));
        w -= H(i, j) * basis(i);
      }
      H(j + 1, j) = w.norm();
      if (H(j + 1, j) > 0.0) basis(j + 1) = w / H(j + 1, j);
      for (int i = 0; i < j; ++i) {
        const double t = cs[i] * H(i, j) + sn[i] * H(i + 1, j);
        H(i + 1, j) = -sn[i] * H(i, j) + cs[i] * H(i + 1, j);
        H(i, j) = t;
      }
      const double d = std::hypot(H(j, j), H(j + 1, j));
      cs[j] = H(j, j) / d;
      sn[j] = H(j + 1, j) / d;
      H(j, j) = d;
      H(j + 1, j) = 0.0;
      gvec[j + 1] = -sn[j] * gvec[j];
      gvec[j] = cs[j] * gvec[j];
      res.relative_residual = std::abs(gvec[j + 1]) / bnorm;
      if (res.relative_residual <= opt.relative_tolerance) {
        ++j;
        break;
      }
    }
    // x += M^-1 V y, y from the triangular system.
    const Vector y = H.topLeftCorner(j, j).triangularView<Eigen::Upper>().solve(gvec.head(j));
    w.setZero();
    for (int i = 0; i < j; ++i) w += y[i] * basis(i);
    apply_ilu0(ilu, ws.w, ws.z, ws.ilu_scratch);
    xv += z;
    if (res.relative_residual <= opt.relative_tolerance || res.iterations >= opt.max_iterations) break;
    A(x, ws.w);
    r = bv - w;
    beta = r.norm();
    res.relative_residual = beta / bnorm;
    if (res.relative_residual <= opt.relative_tolerance) break;
  }
  return res;
}

}  // namespace hymesh
