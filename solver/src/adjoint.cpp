#include "hymesh/adjoint.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "hymesh/error.hpp"
#include "hymesh/jacobian.hpp"
#include "hymesh/petsc_krylov.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh {
namespace {
// Serial: a fixed summation order keeps the stopping decision independent of the thread count.
double norm2(std::span<const double> v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}
}  // namespace

std::vector<Conserved> force_coefficient_gradient(const EulerProblem& problem, std::span<const Conserved> U,
                                                  Vec2 direction, const ForceReference& ref) {
  const FvGeometry& g = *problem.geometry;
  if (static_cast<Index>(U.size()) != g.num_cells())
    throw InputError("adjoint", fmt::format("{} states for {} cells", U.size(), g.num_cells()));
  const double q = dynamic_pressure(problem.reference);
  if (!(q > 0.0) || !(ref.chord > 0.0))
    throw InputError("adjoint", "a force coefficient needs a moving free stream and a positive chord");
  std::vector<Conserved> dc(U.size(), Conserved{0.0, 0.0, 0.0, 0.0});
  for (Index f = g.faces.num_interior; f < g.num_faces(); ++f) {
    if (problem.boundary[g.faces.marker[f]].kind != BcKind::slip_wall) continue;
    const Index c = g.faces.left[f];
    const double k = g.length[f] * dot(g.normal[f], direction) / (q * ref.chord);
    const std::array<double, 4> dp = pressure_gradient(U[c]);
    for (int i = 0; i < 4; ++i) dc[c][i] += k * dp[i];
  }
  return dc;
}

BlockCsr transpose_blocks(const BlockCsr& A) {
  BlockCsr T = A;
  for (Index i = 0; i < A.rows(); ++i)
    for (Index k = A.row_offsets[i]; k < A.row_offsets[i + 1]; ++k) {
      const Index t = A.find(A.cols[k], i);
      if (t < 0)
        throw std::logic_error(fmt::format("transpose_blocks: block ({}, {}) has no mirror", i, A.cols[k]));
      T.blocks[t] = A.blocks[k].transpose();
    }
  return T;
}

AdjointResult solve_adjoint(const EulerProblem& problem, std::span<const Conserved> U,
                            std::span<const Conserved> output_gradient, const AdjointOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_problem(problem);
  const FvGeometry& g = *problem.geometry;
  const Index nc = g.num_cells();
  if (static_cast<Index>(U.size()) != nc)
    throw InputError("adjoint", fmt::format("{} states for {} cells", U.size(), nc));
  if (static_cast<Index>(output_gradient.size()) != nc)
    throw InputError("adjoint", fmt::format("{} output derivatives for {} cells", output_gradient.size(), nc));
  if (const Index bad = first_unphysical_cell(U); bad != kNoCell)
    throw InputError("adjoint state", describe_bad_cell(g, U, bad));
  if (!(opt.cfl > 0.0) || !(opt.drop_orders > 0.0))
    throw InputError("adjoint options", "cfl and drop_orders must be positive");

  // One residual evaluation for the spectral radii of the pseudo-time diagonal.
  ResidualWorkspace ws;
  std::vector<Conserved> R(static_cast<std::size_t>(nc));
  compute_residual(problem, U, R, ws);

  const BlockCsr T = [&] {
    BlockCsr J = cell_graph_pattern(g);
    assemble_jacobian(problem, U, {}, J);
    return transpose_blocks(J);
  }();
  BlockCsr P = T;
  for (Index c = 0; c < nc; ++c) P.blocks[P.diag[c]] += (ws.spectral[c] / opt.cfl) * Block4::Identity();

  const std::size_t n = 4 * static_cast<std::size_t>(nc);
  std::vector<double> rhs(n), psi(n, 0.0);
  for (Index c = 0; c < nc; ++c)
    for (int k = 0; k < 4; ++k) rhs[4 * static_cast<std::size_t>(c) + k] = -output_gradient[c][k];
  AdjointResult result;
  result.psi.assign(static_cast<std::size_t>(nc), Conserved{0.0, 0.0, 0.0, 0.0});
  if (norm2(rhs) == 0.0) {  // an output the state does not change: psi = 0
    result.converged = true;
    result.drop_orders = opt.drop_orders;
    return result;
  }
  KrylovOptions ko = resolved_krylov_options(opt.krylov, false);
  ko.relative_tolerance = std::pow(10.0, -opt.drop_orders);
  KrylovSolver ksp(std::move(P), ko, preconditioner_levels(g, ko.preconditioner));
  const LinearOperator transposed = [&](std::span<const double> x, std::span<double> y) { multiply(T, x, y); };
  const KrylovResult lin = ksp.solve(transposed, rhs, psi);
  result.linear_iterations = lin.iterations;
  result.converged = lin.converged;
  result.drop_orders = lin.relative_residual > 0.0 ? -std::log10(lin.relative_residual) : opt.drop_orders;
  result.message = lin.reason;
  for (Index c = 0; c < nc; ++c)
    for (int k = 0; k < 4; ++k) result.psi[c][k] = psi[4 * static_cast<std::size_t>(c) + k];
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace hymesh
