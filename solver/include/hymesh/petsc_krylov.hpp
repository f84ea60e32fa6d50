#pragma once
// The implicit solver's linear algebra, on PETSc: a 4x4-block sparse preconditioning matrix
// (BAIJ) on the cell graph, and a Krylov solver (KSP) for A x = b where A is either that matrix
// or an operator given as a function (the matrix-free Jacobian of the full second-order
// residual, newton_krylov.hpp).
//
// PETSc and MPI are started once per process, on first use, and stopped at exit. PETSc's
// options database is read from the PETSC_OPTIONS environment variable: any KSP or PC setting
// can be changed there under the prefix `hymesh_` (PETSC_OPTIONS="-hymesh_ksp_type fgmres
// -hymesh_pc_type asm"), on top of the KrylovOptions below. PETSc's headers stay out of this
// one.
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "hymesh/agglomeration.hpp"
#include "hymesh/block_sparse.hpp"

namespace hymesh {

// Starts PETSc (and MPI, when not yet started) for this process; later calls do nothing.
// Throws std::runtime_error when PETSc cannot start.
void ensure_petsc();

struct KrylovOptions {
  // A PETSc KSPType: gmres, fgmres, bcgs, ... With the multigrid preconditioner a flexible
  // method (fgmres, gcr): its smoothers are Krylov iterations, so it changes from one
  // application to the next.
  std::string method = "gmres";
  int restart = 30;                    // Krylov space size of (f)gmres
  int max_iterations = 100;
  double relative_tolerance = 1e-2;    // on the unpreconditioned residual (right preconditioning)
  // A PETSc PCType: ilu, asm, bjacobi, none, ..., or mg: agglomeration multigrid on the cell
  // graph (agglomeration.hpp), V-cycles smoothed by mg_smoothing iterations of GMRES on
  // ILU(ilu_levels) before and after the coarse correction, LU on the coarsest level; or auto
  // (the cases' default, resolved_krylov_options): mg on one process, ilu over MPI ranks.
  std::string preconditioner = "ilu";
  int ilu_levels = 1;                  // fill levels of ILU(k)
  // Ordering of the ILU factorisation (a PETSc MatOrderingType): how much fill ILU(k) drops
  // depends on it, and cells arrive from a mesh file in no banded order (block_sparse.hpp).
  std::string ordering = "rcm";
  int mg_smoothing = 2;
};

// The options with preconditioner "auto" made concrete: on one process the multigrid with a
// flexible outer method (gmres becomes fgmres), whose cost per cell does not grow with the
// mesh; over MPI ranks (distributed) ilu, the multigrid running on one rank only. Any other
// preconditioner is returned as it is.
KrylovOptions resolved_krylov_options(const KrylovOptions& options, bool distributed);

struct KrylovResult {
  int iterations = 0;
  double relative_residual = 1.0;  // ||b - A x|| / ||b|| reached
  bool converged = false;          // relative_tolerance reached
  bool failed = false;             // no usable solution (a failed preconditioner, a PETSc error): x = 0
  std::string reason;              // PETSc's KSPConvergedReason, spelled out
};

// The rows of a matrix distributed over MPI ranks (distributed.hpp): this rank's rows are the
// pattern's first owned_rows rows, whose columns may also reach the halo rows after them;
// global_row numbers every row of the pattern in PETSc's global order (each rank's own rows a
// contiguous range). On several ranks the preconditioners "ilu" and "asm" are the additive
// Schwarz method of overlap 1 with ILU(k) on each rank's grown subdomain, "bjacobi" block Jacobi
// with ILU(k) on each rank's block; "mg" is refused.
struct DistributedRows {
  Index owned_rows = 0;
  std::vector<Index> global_row;
};

class KrylovSolver {
 public:
  // The preconditioning matrix is `matrix`, its sparsity and values (square, 4x4 blocks,
  // sorted columns, every row holding its diagonal block; pass it moved to keep one copy).
  // `multigrid` holds the agglomerations of the
  // multigrid preconditioner, from the matrix's rows down, and the rows' weights
  // (preconditioner_levels; with no levels, "mg" is LU); other preconditioners ignore it.
  // Throws InputError for unknown methods or a malformed pattern.
  // With `rows`, the matrix and vectors are distributed over PETSc's world communicator (a
  // collective call), and solve's vectors are this rank's part (4 owned_rows values).
  KrylovSolver(BlockCsr matrix, const KrylovOptions& options, MultigridLevels multigrid = {},
               const DistributedRows* rows = nullptr);
  ~KrylovSolver();
  KrylovSolver(const KrylovSolver&) = delete;
  KrylovSolver& operator=(const KrylovSolver&) = delete;

  // New values of the preconditioning matrix (same pattern as at construction); the
  // preconditioner is rebuilt from them at the next solve.
  void set_matrix(const BlockCsr& P);
  // The preconditioning matrix itself, to assemble into without a copy (on one process PETSc
  // reads its blocks in place): change its values, never its pattern or its arrays' sizes, then
  // call matrix_changed before the next solve.
  BlockCsr& matrix();
  void matrix_changed();
  void set_relative_tolerance(double rtol);

  // Solves A x = b from x = 0: A the operator when given, else the matrix itself. Never
  // throws for a solve that does not converge: the result says so.
  KrylovResult solve(const LinearOperator& A, std::span<const double> b, std::span<double> x);
  // Solves P^T x = b with the matrix (the adjoint system).
  KrylovResult solve_transpose(std::span<const double> b, std::span<double> x);

 private:
  KrylovResult run(const LinearOperator* A, bool transpose, std::span<const double> b, std::span<double> x);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hymesh
