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
    if (started_here) PetscFinalize();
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

struct KrylovSolver::Impl {
  PetscInt rows = 0;  // block rows
  Mat P = nullptr;
  Mat shell = nullptr;
  KSP ksp = nullptr;
  Vec b = nullptr, x = nullptr;
  LinearOperator op;
  bool shell_in_use = false;
  KrylovOptions options;

  ~Impl() {
    if (b) VecDestroy(&b);
    if (x) VecDestroy(&x);
    if (ksp) KSPDestroy(&ksp);
    if (shell) MatDestroy(&shell);
    if (P) MatDestroy(&P);
  }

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
    bn = std::sqrt(bn);
    r.relative_residual = bn > 0.0 ? rn / bn : 0.0;
    // A failed preconditioner (a zero pivot) or a breakdown can leave x unusable.
    if (!std::all_of(xv.begin(), xv.end(), [](double v) { return std::isfinite(v); }) || !std::isfinite(rn)) {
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

KrylovSolver::KrylovSolver(const BlockCsr& pattern, const KrylovOptions& options) : impl_(std::make_unique<Impl>()) {
  ensure_petsc();
  Impl& m = *impl_;
  m.options = options;
  m.rows = pattern.rows();
  if (options.restart < 1 || options.max_iterations < 1 || !(options.relative_tolerance > 0.0) ||
      options.ilu_levels < 0)
    throw InputError("krylov options", "restart, max_iterations and relative_tolerance must be positive, "
                                       "ilu_levels not negative");
  if (pattern.diag.size() != static_cast<std::size_t>(m.rows))
    throw InputError("krylov options", "the matrix pattern has no diagonal positions");
  std::vector<PetscInt> ia(pattern.row_offsets.begin(), pattern.row_offsets.end());
  std::vector<PetscInt> ja(pattern.cols.begin(), pattern.cols.end());
  HYMESH_PETSC(MatCreate(PETSC_COMM_SELF, &m.P));
  HYMESH_PETSC(MatSetSizes(m.P, 4 * m.rows, 4 * m.rows, 4 * m.rows, 4 * m.rows));
  HYMESH_PETSC(MatSetType(m.P, MATSEQBAIJ));
  HYMESH_PETSC(MatSeqBAIJSetPreallocationCSR(m.P, 4, ia.data(), ja.data(), nullptr));
  HYMESH_PETSC(MatSetOption(m.P, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));

  HYMESH_PETSC(MatCreateShell(PETSC_COMM_SELF, 4 * m.rows, 4 * m.rows, 4 * m.rows, 4 * m.rows, &m.op, &m.shell));
  HYMESH_PETSC(MatShellSetOperation(m.shell, MATOP_MULT, reinterpret_cast<void (*)(void)>(shell_multiply)));
  HYMESH_PETSC(MatCreateVecs(m.P, &m.x, &m.b));

  HYMESH_PETSC(KSPCreate(PETSC_COMM_SELF, &m.ksp));
  HYMESH_PETSC(KSPSetOptionsPrefix(m.ksp, "hymesh_"));
  if (KSPSetType(m.ksp, options.method.c_str()) != 0)
    throw InputError("krylov options", fmt::format("'{}' is not a PETSc Krylov method (KSPType)", options.method));
  HYMESH_PETSC(KSPGMRESSetRestart(m.ksp, options.restart));
  HYMESH_PETSC(KSPSetPCSide(m.ksp, PC_RIGHT));
  HYMESH_PETSC(KSPSetNormType(m.ksp, KSP_NORM_UNPRECONDITIONED));
  HYMESH_PETSC(KSPSetTolerances(m.ksp, options.relative_tolerance, 1e-300, 1e30, options.max_iterations));
  PC pc;
  HYMESH_PETSC(KSPGetPC(m.ksp, &pc));
  if (PCSetType(pc, options.preconditioner.c_str()) != 0)
    throw InputError("krylov options",
                     fmt::format("'{}' is not a PETSc preconditioner (PCType)", options.preconditioner));
  if (options.preconditioner == "ilu") {
    HYMESH_PETSC(PCFactorSetLevels(pc, options.ilu_levels));
    HYMESH_PETSC(PCFactorSetMatOrderingType(pc, options.ordering.c_str()));
  }
  HYMESH_PETSC(KSPSetFromOptions(m.ksp));
  m.shell_in_use = false;
  HYMESH_PETSC(KSPSetOperators(m.ksp, m.P, m.P));
}

KrylovSolver::~KrylovSolver() = default;

void KrylovSolver::set_matrix(const BlockCsr& P) {
  Impl& m = *impl_;
  if (P.rows() != m.rows) throw std::logic_error("KrylovSolver::set_matrix: another pattern");
  PetscScalar* a = nullptr;
  HYMESH_PETSC(MatSeqBAIJGetArray(m.P, &a));
  // PETSc keeps BAIJ blocks column-major in CSR order; ours are row-major in the same order.
  const Index nb = static_cast<Index>(P.blocks.size());
#pragma omp parallel for schedule(static) if (nb > kMinParallelLoop)
  for (Index k = 0; k < nb; ++k) {
    const Block4& B = P.blocks[k];
    PetscScalar* d = a + 16 * static_cast<std::size_t>(k);
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) d[4 * j + i] = B(i, j);
  }
  HYMESH_PETSC(MatSeqBAIJRestoreArray(m.P, &a));
  // Assembly marks the matrix changed, so that the next solve rebuilds the preconditioner.
  HYMESH_PETSC(MatAssemblyBegin(m.P, MAT_FINAL_ASSEMBLY));
  HYMESH_PETSC(MatAssemblyEnd(m.P, MAT_FINAL_ASSEMBLY));
}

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
