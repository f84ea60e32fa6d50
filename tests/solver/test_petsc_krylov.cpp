#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "hymesh/agglomeration.hpp"
#include "hymesh/error.hpp"
#include "hymesh/jacobian.hpp"
#include "hymesh/petsc_krylov.hpp"
#include "solver_test_problems.hpp"

using namespace hymesh;

namespace {

// The first-order Jacobian of a coarse ramp with a pseudo-time diagonal: the kind of matrix the
// solver preconditions with, non-symmetric and block-coupled.
BlockCsr ramp_matrix(const test::RampCase& rc, double cfl) {
  const Index nc = rc.geometry.num_cells();
  std::vector<Conserved> U(nc, to_conserved(rc.problem.reference));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(0.95, 1.05);
  for (auto& u : U)
    for (double& v : u) v *= jitter(rng);
  ResidualWorkspace ws;
  std::vector<Conserved> R(nc);
  compute_residual(rc.problem, U, R, ws);
  std::vector<double> diag(nc);
  for (Index c = 0; c < nc; ++c) diag[c] = ws.spectral[c] / cfl;
  BlockCsr J = cell_graph_pattern(rc.geometry);
  assemble_jacobian(rc.problem, U, diag, J);
  return J;
}

// A right-hand side of normal random numbers for A's unknowns.
std::vector<double> random_rhs(const BlockCsr& A, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d;
  std::vector<double> v(4 * static_cast<std::size_t>(A.rows()));
  for (double& x : v) x = d(rng);
  return v;
}

KrylovOptions to_tolerance(double relative_tolerance, int max_iterations) {
  KrylovOptions o;
  o.relative_tolerance = relative_tolerance;
  o.max_iterations = max_iterations;
  return o;
}

double relative_error(const BlockCsr& A, std::span<const double> x, std::span<const double> b, bool transpose) {
  std::vector<double> Ax(b.size(), 0.0);
  if (!transpose) {
    multiply(A, x, Ax);
  } else {
    for (Index i = 0; i < A.rows(); ++i)
      for (Index k = A.row_offsets[i]; k < A.row_offsets[i + 1]; ++k)
        for (int a = 0; a < 4; ++a)
          for (int c = 0; c < 4; ++c) Ax[4 * A.cols[k] + c] += A.blocks[k](a, c) * x[4 * i + a];
  }
  double e = 0.0, n = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    e += (Ax[i] - b[i]) * (Ax[i] - b[i]);
    n += b[i] * b[i];
  }
  return std::sqrt(e / n);
}

}  // namespace

TEST(PetscKrylov, SolvesTheBlockSystemToItsTolerance) {
  auto rc = test::ramp_case(24, 16, 1);
  const BlockCsr A = ramp_matrix(*rc, 1e3);
  KrylovOptions o = to_tolerance(1e-8, 400);
  KrylovSolver ksp(A, o);
  ksp.set_matrix(A);
  const std::vector<double> b = random_rhs(A, 1);
  std::vector<double> x(b.size());
  const KrylovResult r = ksp.solve({}, b, x);
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.relative_residual, 1e-8);
  EXPECT_LE(relative_error(A, x, b, false), 1e-7);
}

// The solver's own matrix is PETSc's (one copy, petsc_krylov.hpp): after new values are
// written into matrix() and announced, the solver behaves exactly as one built on those values,
// on one level and with the multigrid's coarse levels (the same iterations, the same answer),
// which it does only if the matrix and the preconditioners built on it all took them.
TEST(PetscKrylov, ValuesWrittenIntoItsMatrixAreTheOnesSolved) {
  auto rc = test::ramp_case(24, 16, 1);
  const BlockCsr A = ramp_matrix(*rc, 1e3);
  BlockCsr B = A;  // A with its diagonal blocks tripled: a change no scaling of A reproduces
  for (Index c = 0; c < B.rows(); ++c) B.blocks[B.diag[c]] *= 3.0;
  const std::vector<double> b = random_rhs(A, 3);
  for (const std::string pc : {"ilu", "mg"}) {
    KrylovOptions o = to_tolerance(1e-9, 400);
    o.preconditioner = pc;
    if (pc == "mg") o.method = "fgmres";
    KrylovSolver reused(cell_graph_pattern(rc->geometry), o, preconditioner_levels(rc->geometry, pc));
    EXPECT_TRUE(reused.matrix().blocks.borrowed()) << pc;
    std::vector<double> x(b.size()), y(b.size());
    for (const BlockCsr* M : {&A, static_cast<const BlockCsr*>(&B)}) {
      std::copy(M->blocks.begin(), M->blocks.end(), reused.matrix().blocks.begin());
      reused.matrix_changed();
      ASSERT_TRUE(reused.solve({}, b, x).converged) << pc;
    }
    KrylovSolver fresh(B, o, preconditioner_levels(rc->geometry, pc));
    const KrylovResult rf = fresh.solve({}, b, y);
    const KrylovResult rr = reused.solve({}, b, x);
    ASSERT_TRUE(rf.converged) << pc;
    EXPECT_EQ(rr.iterations, rf.iterations) << pc;
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(x[i], y[i], 1e-12 * (1.0 + std::abs(y[i]))) << pc << " " << i;
    EXPECT_LE(relative_error(B, x, b, false), 1e-7) << pc;
  }
}

TEST(PetscKrylov, AnOperatorIsSolvedWithTheMatrixAsPreconditioner) {
  auto rc = test::ramp_case(24, 16, 1);
  const BlockCsr A = ramp_matrix(*rc, 1e2);
  KrylovOptions o = to_tolerance(1e-9, 400);
  KrylovSolver ksp(A, o);
  // Precondition with a perturbed matrix, solve with the exact one given as an operator: the
  // answer must be the exact matrix's.
  BlockCsr P = A;
  for (Block4& B : P.blocks) B *= 1.1;
  ksp.set_matrix(P);
  int products = 0;
  const LinearOperator op = [&](std::span<const double> in, std::span<double> out) {
    ++products;
    multiply(A, in, out);
  };
  const std::vector<double> b = random_rhs(A, 2);
  std::vector<double> x(b.size());
  const KrylovResult r = ksp.solve(op, b, x);
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_GE(products, r.iterations);
  EXPECT_LE(relative_error(A, x, b, false), 1e-8);
}

TEST(PetscKrylov, TheTransposedSystem) {
  auto rc = test::ramp_case(16, 8, 1);
  const BlockCsr A = ramp_matrix(*rc, 1e2);
  KrylovOptions o = to_tolerance(1e-10, 400);
  KrylovSolver ksp(A, o);
  ksp.set_matrix(A);
  const std::vector<double> b = random_rhs(A, 3);
  std::vector<double> x(b.size());
  ASSERT_TRUE(ksp.solve_transpose(b, x).converged);
  EXPECT_LE(relative_error(A, x, b, true), 1e-9);
  EXPECT_GT(relative_error(A, x, b, false), 1e-3);  // it is not the untransposed solution
}

TEST(PetscKrylov, AnIterationLimitIsReportedNotThrown) {
  auto rc = test::ramp_case(24, 16, 1);
  const BlockCsr A = ramp_matrix(*rc, 1e6);
  KrylovOptions o = to_tolerance(1e-12, 2);
  o.preconditioner = "none";
  KrylovSolver ksp(A, o);
  ksp.set_matrix(A);
  const std::vector<double> b = random_rhs(A, 4);
  std::vector<double> x(b.size());
  const KrylovResult r = ksp.solve({}, b, x);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.failed);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_GT(r.relative_residual, 1e-12);
}

// Iterations to 1e-8 on the ramp's matrix at M 0.5 and CFL 1e3 with the given preconditioner:
// subsonic, so that information travels both ways and a coarse level has something to carry.
static KrylovResult iterations_on_ramp(int nx, int ny, const std::string& preconditioner, bool transpose = false) {
  auto rc = test::ramp_case(nx, ny, 1, 0.5);
  const BlockCsr A = ramp_matrix(*rc, 1e3);
  KrylovOptions o = to_tolerance(1e-8, 1000);
  o.restart = 100;
  o.preconditioner = preconditioner;
  if (preconditioner == "mg") o.method = "fgmres";
  KrylovSolver ksp(A, o, preconditioner_levels(rc->geometry, preconditioner));
  ksp.set_matrix(A);
  const std::vector<double> b = random_rhs(A, 5);
  std::vector<double> x(b.size());
  const KrylovResult r = transpose ? ksp.solve_transpose(b, x) : ksp.solve({}, b, x);
  EXPECT_TRUE(r.converged) << preconditioner << " on " << nx << " x " << ny << ": " << r.reason;
  EXPECT_LE(relative_error(A, x, b, transpose), 1e-7);
  return r;
}

TEST(PetscKrylov, MultigridSolvesTheSystemAndItsTranspose) {
  iterations_on_ramp(48, 24, "mg");
  iterations_on_ramp(48, 24, "mg", true);
}

TEST(PetscKrylov, MultigridIterationsGrowLessWithTheMeshThanIlus) {
  const int mg_coarse = iterations_on_ramp(32, 16, "mg").iterations;
  const int mg_fine = iterations_on_ramp(128, 64, "mg").iterations;
  const int ilu_coarse = iterations_on_ramp(32, 16, "ilu").iterations;
  const int ilu_fine = iterations_on_ramp(128, 64, "ilu").iterations;
  std::cout << "ramp 32x16 / 128x64 to 1e-8: mg " << mg_coarse << " / " << mg_fine << ", ilu " << ilu_coarse
            << " / " << ilu_fine << " iterations\n";
  EXPECT_LT(mg_fine, ilu_fine);
  EXPECT_LT(static_cast<double>(mg_fine) / mg_coarse, static_cast<double>(ilu_fine) / ilu_coarse);
}

TEST(PetscKrylov, MultigridNeedsAFlexibleMethod) {
  auto rc = test::ramp_case(8, 4, 1);
  const BlockCsr A = ramp_matrix(*rc, 1.0);
  KrylovOptions o;
  o.preconditioner = "mg";
  o.method = "gmres";
  EXPECT_THROW(KrylovSolver(A, o, preconditioner_levels(rc->geometry, "mg")), InputError);
  o.method = "fgmres";
  EXPECT_NO_THROW(KrylovSolver(A, o, preconditioner_levels(rc->geometry, "mg")));
}

TEST(PetscKrylov, AutoIsTheMultigridOnOneProcessAndIluOnRanks) {
  KrylovOptions o;
  o.preconditioner = "auto";
  const KrylovOptions one = resolved_krylov_options(o, false);
  EXPECT_EQ(one.preconditioner, "mg");
  EXPECT_EQ(one.method, "fgmres");
  const KrylovOptions ranks = resolved_krylov_options(o, true);
  EXPECT_EQ(ranks.preconditioner, "ilu");
  EXPECT_EQ(ranks.method, "gmres");
  o.method = "gcr";  // a flexible method the caller chose stays
  EXPECT_EQ(resolved_krylov_options(o, false).method, "gcr");
  o.preconditioner = "asm";  // a concrete choice is kept, on ranks or not
  EXPECT_EQ(resolved_krylov_options(o, false).preconditioner, "asm");
  EXPECT_EQ(resolved_krylov_options(o, true).preconditioner, "asm");
  // Unresolved, "auto" is no PETSc preconditioner.
  auto rc = test::ramp_case(8, 4, 1);
  o.preconditioner = "auto";
  EXPECT_THROW(KrylovSolver(ramp_matrix(*rc, 1.0), o), InputError);
}

TEST(PetscKrylov, UnknownMethodsAreInputErrors) {
  auto rc = test::ramp_case(8, 4, 1);
  const BlockCsr A = ramp_matrix(*rc, 1.0);
  KrylovOptions o;
  o.method = "nonsense";
  EXPECT_THROW(KrylovSolver(A, o), InputError);
  o = KrylovOptions{};
  o.preconditioner = "nonsense";
  EXPECT_THROW(KrylovSolver(A, o), InputError);
  o = KrylovOptions{};
  o.restart = 0;
  EXPECT_THROW(KrylovSolver(A, o), InputError);
}
