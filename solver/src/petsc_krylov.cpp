#include "hymesh/petsc_krylov.hpp"

#include <petscksp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "hymesh/error.hpp"
#include "parallel.hpp"

namespace hymesh {

namespace {

// PETSc reports errors by code; ours are exceptions naming the call that failed.
void check(PetscErrorCode code, const char* call) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw std::runtime_error(fmt::format("PETSc: {} failed: {}", call, text ? text : "unknown error"));
}
#define HYMESH_PETSC(call) check((call), #call)

struct PetscRuntime {
  bool started_here = false;
  PetscRuntime() {
    PetscBool up = PETSC_FALSE;
    PetscInitialized(&up);
    if (up) return;
    // Our own errors are exceptions with context, and a crash is ours to report, so PETSc's
    // signal handler and its error traceback printing are off.
    static char arg0[] = "hymesh";
    static char arg1[] = "-no_signal_handler";
    static char* args[] = {arg0, arg1, nullptr};
    static int argc = 2;
    static char** argv = args;
    if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0)
      throw std::runtime_error("PETSc: PetscInitialize failed (is MPI usable here?)");
    PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
    started_here = true;
  }
  ~PetscRuntime() {
    if (!started_here) return;
    // The handler pushed above is PETSc memory that PetscFinalize does not free: popped first,
    // so that PETSc's own leak report (-malloc_dump) stays empty and names our objects alone.
    PetscPopErrorHandler();
    PetscFinalize();
  }
};

PetscRuntime* runtime = nullptr;
std::once_flag runtime_once;

std::string reason_name(KSPConvergedReason r) {
  const char* name = KSPConvergedReasons[r];
  return name ? name : fmt::format("{}", static_cast<int>(r));
}

PetscErrorCode shell_multiply(Mat A, Vec x, Vec y) {
  void* ctx = nullptr;
  PetscCall(MatShellGetContext(A, &ctx));
  const auto* op = static_cast<const LinearOperator*>(ctx);
  const PetscScalar* xa = nullptr;
  PetscScalar* ya = nullptr;
  PetscInt n = 0;
  PetscCall(VecGetLocalSize(x, &n));
  PetscCall(VecGetArrayRead(x, &xa));
  PetscCall(VecGetArray(y, &ya));
  try {
    (*op)(std::span<const double>(xa, static_cast<std::size_t>(n)), std::span<double>(ya, static_cast<std::size_t>(n)));
  } catch (...) {
    // An exception must not cross PETSc's C frames: the product is marked failed instead and
    // the solve ends with a diverged reason.
    VecRestoreArray(y, &ya);
    VecRestoreArrayRead(x, &xa);
    return PETSC_ERR_LIB;
  }
  PetscCall(VecRestoreArray(y, &ya));
  PetscCall(VecRestoreArrayRead(x, &xa));
  return 0;
}

}  // namespace

void ensure_petsc() {
  std::call_once(runtime_once, [] {
    static PetscRuntime r;
    runtime = &r;
  });
}

namespace {

static_assert(sizeof(Block4) == 16 * sizeof(PetscScalar) && !(Block4::Flags & Eigen::RowMajorBit),
              "a BAIJ matrix's values are BlockCsr blocks: 16 contiguous values, column by column");

// A sequential BAIJ matrix (block size 4) of B's pattern and values, whose value array B's blocks
// then use as their storage (BlockArray::use_storage): one copy of the matrix, not two (16
// doubles per block, about 0.6 kB per cell on the finest level of a hybrid mesh). PETSc 3.18
// cannot take a user's array for block sizes above 1 (MatCreateSeqBAIJWithArrays), so PETSc
// owns the array and B borrows it; A must outlive B's use of its blocks.
Mat wrap_block_matrix(BlockCsr& B) {
  std::vector<PetscInt> ia(B.row_offsets.begin(), B.row_offsets.end());
  std::vector<PetscInt> ja(B.cols.begin(), B.cols.end());
  const PetscInt n = 4 * static_cast<PetscInt>(B.rows());
  Mat A = nullptr;
  HYMESH_PETSC(MatCreate(PETSC_COMM_SELF, &A));
  HYMESH_PETSC(MatSetSizes(A, n, n, n, n));
  HYMESH_PETSC(MatSetType(A, MATSEQBAIJ));
  HYMESH_PETSC(MatSeqBAIJSetPreallocationCSR(A, 4, ia.data(), ja.data(), nullptr));
  HYMESH_PETSC(MatSetOption(A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  PetscScalar* a = nullptr;
  HYMESH_PETSC(MatSeqBAIJGetArray(A, &a));
  B.blocks.use_storage(reinterpret_cast<Block4*>(a));
  HYMESH_PETSC(MatSeqBAIJRestoreArray(A, &a));
  return A;
}

// A's values (written in place through B, which borrows them) have changed: restoring the
// array and assembling are PETSc's public ways of saying so, so that the next solve rebuilds
// the preconditioners built on A.
void blocks_changed(Mat A, const BlockCsr& B) {
  HYMESH_PETSC(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  HYMESH_PETSC(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
  PetscScalar* a = nullptr;
  HYMESH_PETSC(MatSeqBAIJGetArray(A, &a));
  const bool moved = reinterpret_cast<const PetscScalar*>(B.blocks.data()) != a;
  HYMESH_PETSC(MatSeqBAIJRestoreArray(A, &a));
  if (moved) throw std::logic_error("KrylovSolver: PETSc moved a matrix's values away from the blocks that borrow them");
}

// This rank's rows of a matrix distributed over the world (petsc_krylov.hpp: DistributedRows):
// the owned rows' columns in global numbering, sorted within each row as the CSR preallocation
// wants, and where each sorted entry sits in the pattern.
struct DistributedLayout {
  std::vector<PetscInt> ia{0}, ja;
  std::vector<Index> source;  // ja[k] is the block pattern.blocks[source[k]]
  PetscInt first_row = 0;
};

DistributedLayout distributed_layout(const BlockCsr& pattern, const DistributedRows& rows) {
  DistributedLayout L;
  std::vector<std::pair<PetscInt, Index>> row;
  for (Index i = 0; i < rows.owned_rows; ++i) {
    row.clear();
    for (Index k = pattern.row_offsets[i]; k < pattern.row_offsets[i + 1]; ++k)
      row.emplace_back(static_cast<PetscInt>(rows.global_row[pattern.cols[k]]), k);
    std::sort(row.begin(), row.end());
    for (const auto& [col, k] : row) {
      L.ja.push_back(col);
      L.source.push_back(k);
    }
    L.ia.push_back(static_cast<PetscInt>(L.ja.size()));
  }
  L.first_row = rows.owned_rows > 0 ? static_cast<PetscInt>(rows.global_row[0]) : 0;
  return L;
}

Mat create_distributed_matrix(const DistributedLayout& L, Index owned_rows) {
  const PetscInt n = 4 * static_cast<PetscInt>(owned_rows);
  Mat A = nullptr;
  HYMESH_PETSC(MatCreate(PETSC_COMM_WORLD, &A));
  HYMESH_PETSC(MatSetSizes(A, n, n, PETSC_DETERMINE, PETSC_DETERMINE));
  HYMESH_PETSC(MatSetType(A, MATMPIBAIJ));
  HYMESH_PETSC(MatMPIBAIJSetPreallocationCSR(A, 4, L.ia.data(), L.ja.data(), nullptr));
  HYMESH_PETSC(MatSetOption(A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  return A;
}

// A's owned rows from B's first rows (the pattern's), a block row at a time.
void copy_distributed_blocks(const BlockCsr& B, const DistributedLayout& L, Mat A) {
  std::vector<PetscScalar> v;
  const PetscInt rows = static_cast<PetscInt>(L.ia.size()) - 1;
  for (PetscInt i = 0; i < rows; ++i) {
    const PetscInt n = L.ia[i + 1] - L.ia[i];
    // Row-oriented values of one block row: 4 rows of 4 n entries.
    v.assign(16 * static_cast<std::size_t>(n), 0.0);
    for (PetscInt j = 0; j < n; ++j) {
      const Block4& M = B.blocks[L.source[L.ia[i] + j]];
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) v[static_cast<std::size_t>(a * 4 * n + 4 * j + b)] = M(a, b);
    }
    const PetscInt row = L.first_row + i;
    HYMESH_PETSC(MatSetValuesBlocked(A, 1, &row, n, L.ja.data() + L.ia[i], v.data(), INSERT_VALUES));
  }
  HYMESH_PETSC(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
  HYMESH_PETSC(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
}

// Sets a PETSc option unless PETSC_OPTIONS (or an earlier call) already did: the user's
// settings win over these defaults.
void default_option(const char* name, const std::string& value) {
  PetscBool set = PETSC_FALSE;
  HYMESH_PETSC(PetscOptionsHasName(nullptr, nullptr, name, &set));
  if (!set) HYMESH_PETSC(PetscOptionsSetValue(nullptr, name, value.c_str()));
}

// The piecewise constant interpolation from a level's agglomerates to its nodes: one block per
// row, in the agglomerate's column, the identity times the row's weight (empty: 1). Given as
// the restriction, PETSc applies its transpose.
Mat create_interpolation(const AgglomerationLevel& level, std::span<const double> weights = {}) {
  const PetscInt rows = static_cast<PetscInt>(level.coarse_of.size());
  std::vector<PetscInt> ia(rows + 1), ja(level.coarse_of.begin(), level.coarse_of.end());
  for (PetscInt i = 0; i <= rows; ++i) ia[i] = i;
  std::vector<PetscScalar> v(16 * static_cast<std::size_t>(rows), 0.0);
  for (PetscInt i = 0; i < rows; ++i)
    for (int k = 0; k < 4; ++k) v[16 * static_cast<std::size_t>(i) + 5 * k] = weights.empty() ? 1.0 : weights[i];
  Mat P = nullptr;
  HYMESH_PETSC(MatCreate(PETSC_COMM_SELF, &P));
  HYMESH_PETSC(MatSetSizes(P, 4 * rows, 4 * level.coarse_nodes, 4 * rows, 4 * level.coarse_nodes));
  HYMESH_PETSC(MatSetType(P, MATSEQBAIJ));
  HYMESH_PETSC(MatSetOption(P, MAT_ROW_ORIENTED, PETSC_FALSE));
  HYMESH_PETSC(MatSeqBAIJSetPreallocationCSR(P, 4, ia.data(), ja.data(), v.data()));
  return P;
}

void set_ilu(PC pc, const KrylovOptions& o) {
  HYMESH_PETSC(PCSetType(pc, PCILU));
  HYMESH_PETSC(PCFactorSetLevels(pc, o.ilu_levels));
  HYMESH_PETSC(PCFactorSetMatOrderingType(pc, o.ordering.c_str()));
}

}  // namespace

struct KrylovSolver::Impl {
  PetscInt rows = 0;  // block rows of this rank's part (all of them on one process)
  PetscInt pattern_rows = 0;
  MPI_Comm comm = PETSC_COMM_SELF;
  bool distributed = false;
  DistributedLayout layout;
  // The preconditioning matrix in our layout: on one process its blocks live in P's value array
  // (wrap_block_matrix), over ranks its owned rows are copied into P.
  BlockCsr matrix;
  Mat P = nullptr;
  Mat shell = nullptr;
  KSP ksp = nullptr;
  Vec b = nullptr, x = nullptr;
  LinearOperator op;
  bool shell_in_use = false;
  KrylovOptions options;
  // Multigrid: the agglomerations, each coarse level's matrix in our layout and PETSc's, and
  // the interpolations (interpolation[k] from level k + 1 to level k, level 0 the finest).
  std::vector<AgglomerationLevel> levels;
  std::vector<double> row_weights;
  std::vector<BlockCsr> coarse;
  std::vector<Mat> coarse_mats, interpolation;
  Mat weighted_restriction = nullptr;  // of the finest level, when its rows have weights

  ~Impl() {
    if (b) VecDestroy(&b);
    if (x) VecDestroy(&x);
    if (ksp) KSPDestroy(&ksp);
    if (shell) MatDestroy(&shell);
    if (P) MatDestroy(&P);
    for (Mat& A : coarse_mats) MatDestroy(&A);
    for (Mat& A : interpolation) MatDestroy(&A);
    if (weighted_restriction) MatDestroy(&weighted_restriction);
  }

  void setup_multigrid(PC pc);
  void matrix_changed();

  void use_operators(bool matrix_free) {
    if (matrix_free == shell_in_use && ksp) return;
    HYMESH_PETSC(KSPSetOperators(ksp, matrix_free ? shell : P, P));
    shell_in_use = matrix_free;
  }

  KrylovResult finish(std::span<const double> bv, std::span<double> xv, PetscErrorCode code) {
    KrylovResult r;
    PetscInt its = 0;
    KSPGetIterationNumber(ksp, &its);
    r.iterations = static_cast<int>(its);
    if (code != 0) {
      const char* text = nullptr;
      PetscErrorMessage(code, &text, nullptr);
      r.reason = fmt::format("PETSc error: {}", text ? text : "unknown");
      r.failed = true;
      std::fill(xv.begin(), xv.end(), 0.0);
      return r;
    }
    KSPConvergedReason reason;
    KSPGetConvergedReason(ksp, &reason);
    r.reason = reason_name(reason);
    r.converged = reason > 0;
    PetscReal rn = 0.0;
    KSPGetResidualNorm(ksp, &rn);
    double bn = 0.0;
    for (double v : bv) bn += v * v;
    int finite = std::all_of(xv.begin(), xv.end(), [](double v) { return std::isfinite(v); }) ? 1 : 0;
    if (distributed) {
      MPI_Allreduce(MPI_IN_PLACE, &bn, 1, MPI_DOUBLE, MPI_SUM, comm);
      MPI_Allreduce(MPI_IN_PLACE, &finite, 1, MPI_INT, MPI_MIN, comm);
    }
    bn = std::sqrt(bn);
    r.relative_residual = bn > 0.0 ? rn / bn : 0.0;
    // A failed preconditioner (a zero pivot) or a breakdown can leave x unusable.
    if (!finite || !std::isfinite(rn)) {
      std::fill(xv.begin(), xv.end(), 0.0);
      r.converged = false;
      r.failed = true;
      r.relative_residual = 1.0;
    } else if (reason < 0 && reason != KSP_DIVERGED_ITS) {
      r.failed = reason != KSP_DIVERGED_BREAKDOWN;
    }
    return r;
  }
};

void KrylovSolver::Impl::setup_multigrid(PC pc) {
  const PetscInt L = static_cast<PetscInt>(levels.size()) + 1;
  // Reserved: the coarse matrices read their BlockCsr's arrays in place.
  coarse.reserve(levels.size());
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const BlockCsr& finer = k == 0 ? matrix : coarse[k - 1];
    if (levels[k].coarse_of.size() != static_cast<std::size_t>(finer.rows()))
      throw std::logic_error("KrylovSolver: an agglomeration level does not match the level above it");
    coarse.push_back(coarse_pattern(finer, levels[k]));
    coarse_mats.push_back(wrap_block_matrix(coarse.back()));
    interpolation.push_back(create_interpolation(levels[k]));
  }
  if (!levels.empty() && !row_weights.empty()) weighted_restriction = create_interpolation(levels[0], row_weights);
  HYMESH_PETSC(PCSetType(pc, PCMG));
  // PCMG smooths the finest level on the outer operator by default: here the matrix-free
  // Jacobian, a residual evaluation per smoothing step (the M 0.8 solves on the N 64 and 128
  // O-grids took more than twice as long). The V-cycle approximates the assembled matrix's
  // inverse.
  HYMESH_PETSC(PCSetUseAmat(pc, PETSC_FALSE));
  HYMESH_PETSC(PCMGSetLevels(pc, L, nullptr));
  HYMESH_PETSC(PCMGSetType(pc, PC_MG_MULTIPLICATIVE));
  HYMESH_PETSC(PCMGSetCycleType(pc, PC_MG_CYCLE_V));
  // PETSc numbers the levels from the coarsest (0); ours from the finest.
  for (PetscInt l = 0; l < L; ++l) {
    const std::size_t k = static_cast<std::size_t>(L - 1 - l);
    if (l > 0) HYMESH_PETSC(PCMGSetInterpolation(pc, l, interpolation[k]));
    if (l > 0 && k == 0 && weighted_restriction) HYMESH_PETSC(PCMGSetRestriction(pc, l, weighted_restriction));
    KSP smoother;
    HYMESH_PETSC(PCMGGetSmoother(pc, l, &smoother));
    Mat A = k == 0 ? P : coarse_mats[k - 1];
    HYMESH_PETSC(KSPSetOperators(smoother, A, A));
    PC spc;
    HYMESH_PETSC(KSPGetPC(smoother, &spc));
    if (l == 0) {
      HYMESH_PETSC(KSPSetType(smoother, KSPPREONLY));
      HYMESH_PETSC(PCSetType(spc, PCLU));
      HYMESH_PETSC(PCFactorSetMatOrderingType(spc, MATORDERINGND));
    } else {
      // A few GMRES iterations on ILU: at large CFL numbers ILU alone is not a convergent
      // stationary iteration on these matrices (Richardson smoothing made the V-cycle worse than
      // no coarse levels at all), while a short Krylov smoothing stays robust at any CFL number.
      HYMESH_PETSC(KSPSetType(smoother, KSPGMRES));
      HYMESH_PETSC(KSPGMRESSetRestart(smoother, options.mg_smoothing));
      HYMESH_PETSC(KSPSetTolerances(smoother, 1e-300, 1e-300, 1e30, options.mg_smoothing));
      HYMESH_PETSC(KSPSetNormType(smoother, KSP_NORM_NONE));
      HYMESH_PETSC(KSPSetPCSide(smoother, PC_RIGHT));
      set_ilu(spc, options);
    }
  }
}

KrylovOptions resolved_krylov_options(const KrylovOptions& options, bool distributed) {
  KrylovOptions o = options;
  if (o.preconditioner != "auto") return o;
  o.preconditioner = distributed ? "ilu" : "mg";
  if (!distributed && o.method == "gmres") o.method = "fgmres";
  return o;
}

KrylovSolver::KrylovSolver(BlockCsr matrix, const KrylovOptions& options, MultigridLevels multigrid,
                           const DistributedRows* rows)
    : impl_(std::make_unique<Impl>()) {
  ensure_petsc();
  Impl& m = *impl_;
  m.matrix = std::move(matrix);
  const BlockCsr& pattern = m.matrix;
  m.options = options;
  m.pattern_rows = pattern.rows();
  m.distributed = rows != nullptr;
  m.rows = m.distributed ? rows->owned_rows : pattern.rows();
  if (m.distributed) {
    m.comm = PETSC_COMM_WORLD;
    if (rows->global_row.size() != static_cast<std::size_t>(pattern.rows()) || rows->owned_rows > pattern.rows())
      throw std::logic_error("KrylovSolver: one global row per pattern row, owned rows first");
    if (options.preconditioner == PCMG)
      throw InputError("krylov options", "the multigrid preconditioner (mg) runs on one rank; on several, use ilu "
                                         "(block Jacobi with ILU per rank) or asm");
  }
  if (options.restart < 1 || options.max_iterations < 1 || !(options.relative_tolerance > 0.0) ||
      options.ilu_levels < 0 || options.mg_smoothing < 1)
    throw InputError("krylov options", "restart, max_iterations, relative_tolerance and mg_smoothing must be "
                                       "positive, ilu_levels not negative");
  if (pattern.diag.size() != static_cast<std::size_t>(m.pattern_rows))
    throw InputError("krylov options", "the matrix pattern has no diagonal positions");
  if (m.distributed) {
    m.layout = distributed_layout(pattern, *rows);
    m.P = create_distributed_matrix(m.layout, m.rows);
    HYMESH_PETSC(MatCreateShell(m.comm, 4 * m.rows, 4 * m.rows, PETSC_DETERMINE, PETSC_DETERMINE, &m.op, &m.shell));
  } else {
    m.P = wrap_block_matrix(m.matrix);
    HYMESH_PETSC(MatCreateShell(m.comm, 4 * m.rows, 4 * m.rows, 4 * m.rows, 4 * m.rows, &m.op, &m.shell));
  }
  HYMESH_PETSC(MatShellSetOperation(m.shell, MATOP_MULT, reinterpret_cast<void (*)(void)>(shell_multiply)));
  HYMESH_PETSC(MatCreateVecs(m.P, &m.x, &m.b));

  HYMESH_PETSC(KSPCreate(m.comm, &m.ksp));
  HYMESH_PETSC(KSPSetOptionsPrefix(m.ksp, "hymesh_"));
  if (KSPSetType(m.ksp, options.method.c_str()) != 0)
    throw InputError("krylov options", fmt::format("'{}' is not a PETSc Krylov method (KSPType)", options.method));
  HYMESH_PETSC(KSPGMRESSetRestart(m.ksp, options.restart));
  HYMESH_PETSC(KSPSetPCSide(m.ksp, PC_RIGHT));
  HYMESH_PETSC(KSPSetNormType(m.ksp, KSP_NORM_UNPRECONDITIONED));
  HYMESH_PETSC(KSPSetTolerances(m.ksp, options.relative_tolerance, 1e-300, 1e30, options.max_iterations));
  HYMESH_PETSC(KSPSetOperators(m.ksp, m.P, m.P));
  PC pc;
  HYMESH_PETSC(KSPGetPC(m.ksp, &pc));
  if (PCSetType(pc, options.preconditioner.c_str()) != 0)
    throw InputError("krylov options",
                     fmt::format("'{}' is not a PETSc preconditioner (PCType)", options.preconditioner));
  if (m.distributed && (options.preconditioner == "ilu" || options.preconditioner == PCASM ||
                        options.preconditioner == PCBJACOBI)) {
    // PETSc's ILU is sequential: on several ranks "ilu" is the factorisation of each rank's
    // subdomain grown by one layer of cells (ASM of overlap 1, PETSc's default overlap). Block
    // Jacobi (each rank's block alone) drops every coupling across the cut, which makes it
    // depend on where the cut falls: through a viscous layer it doubled the nonlinear iterations
    // (the partition's edge weights now keep such cuts out, partition.hpp).
    if (options.preconditioner == "ilu") HYMESH_PETSC(PCSetType(pc, PCASM));
    default_option("-hymesh_sub_pc_type", "ilu");
    default_option("-hymesh_sub_pc_factor_levels", std::to_string(options.ilu_levels));
    default_option("-hymesh_sub_pc_factor_mat_ordering_type", options.ordering);
  } else if (options.preconditioner == "ilu") {
    set_ilu(pc, options);
  }
  if (options.preconditioner == PCMG) {
    // Krylov smoothers make the V-cycle a nonlinear operator: the outer iteration must be a
    // flexible one.
    if (options.method != KSPFGMRES && options.method != KSPGCR)
      throw InputError("krylov options", fmt::format("the multigrid preconditioner needs a flexible Krylov method "
                                                     "(fgmres or gcr), not '{}'", options.method));
    if (!multigrid.row_weights.empty() && static_cast<Index>(multigrid.row_weights.size()) != m.rows)
      throw std::logic_error("KrylovSolver: one multigrid row weight per block row");
    m.levels = std::move(multigrid.levels);
    m.row_weights = std::move(multigrid.row_weights);
    m.setup_multigrid(pc);
  }
  HYMESH_PETSC(KSPSetFromOptions(m.ksp));
  m.shell_in_use = false;
  m.matrix_changed();
}

KrylovSolver::~KrylovSolver() = default;

void KrylovSolver::Impl::matrix_changed() {
  if (distributed) {
    copy_distributed_blocks(matrix, layout, P);
    return;
  }
  blocks_changed(P, matrix);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    if (k == 0)
      galerkin_sum(matrix, levels[0], coarse[0], row_weights);
    else
      galerkin_sum(coarse[k - 1], levels[k], coarse[k]);
    blocks_changed(coarse_mats[k], coarse[k]);
  }
}

void KrylovSolver::set_matrix(const BlockCsr& P) {
  Impl& m = *impl_;
  if (P.rows() != m.pattern_rows || P.blocks.size() != m.matrix.blocks.size())
    throw std::logic_error("KrylovSolver::set_matrix: another pattern");
  // Copied into the existing blocks: PETSc holds their address.
  std::copy(P.blocks.begin(), P.blocks.end(), m.matrix.blocks.begin());
  m.matrix_changed();
}

BlockCsr& KrylovSolver::matrix() { return impl_->matrix; }

void KrylovSolver::matrix_changed() { impl_->matrix_changed(); }

void KrylovSolver::set_relative_tolerance(double rtol) {
  HYMESH_PETSC(KSPSetTolerances(impl_->ksp, rtol, 1e-300, 1e30, impl_->options.max_iterations));
}

KrylovResult KrylovSolver::run(const LinearOperator* A, bool transpose, std::span<const double> b,
                               std::span<double> x) {
  Impl& m = *impl_;
  if (b.size() != 4 * static_cast<std::size_t>(m.rows) || x.size() != b.size())
    throw std::logic_error("KrylovSolver: vectors of the wrong size");
  const bool matrix_free = A != nullptr && static_cast<bool>(*A);
  if (matrix_free) m.op = *A;
  m.use_operators(matrix_free);
  HYMESH_PETSC(VecPlaceArray(m.b, b.data()));
  HYMESH_PETSC(VecPlaceArray(m.x, x.data()));
  const PetscErrorCode code = transpose ? KSPSolveTranspose(m.ksp, m.b, m.x) : KSPSolve(m.ksp, m.b, m.x);
  VecResetArray(m.b);
  VecResetArray(m.x);
  return m.finish(b, x, code);
}

KrylovResult KrylovSolver::solve(const LinearOperator& A, std::span<const double> b, std::span<double> x) {
  return run(&A, false, b, x);
}

KrylovResult KrylovSolver::solve_transpose(std::span<const double> b, std::span<double> x) {
  return run(nullptr, true, b, x);
}

}  // namespace hymesh
