#include "hymesh/steady_solver.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "hymesh/error.hpp"
#include "hymesh/newton_krylov.hpp"
#include "parallel.hpp"

namespace hymesh {

Index first_unphysical_cell(std::span<const Conserved> U) {
  const Index n = static_cast<Index>(U.size());
  Index bad = n;
#pragma omp parallel for reduction(min : bad) schedule(static) if (n > kMinParallelLoop)
  for (Index c = 0; c < n; ++c)
    if (!is_physical(U[c]) && c < bad) bad = c;
  return bad == n ? kNoCell : bad;
}

std::string describe_bad_cell(const FvGeometry& g, std::span<const Conserved> U, Index c, Index shown_as) {
  const Conserved& u = U[c];
  std::string what;
  if (!std::isfinite(u[0]) || !std::isfinite(u[1]) || !std::isfinite(u[2]) || !std::isfinite(u[3]))
    what = "state is not a number";
  else if (!(u[0] > 0.0))
    what = fmt::format("negative density {:.4g}", u[0]);
  else
    what = fmt::format("negative pressure {:.4g}", pressure(u));
  return fmt::format("cell {} at ({:.6g}, {:.6g}): {}", shown_as == kNoCell ? c : shown_as, g.centroid[c].x, g.centroid[c].y, what);
}

void write_iteration_history(std::ostream& os, std::span<const IterationRecord> history) {
  os << "iteration,order,residual,cl,cd,cm,cfl,linear_iterations,time_s,linear_residual,update_fraction,"
        "limited_cells,model_mismatch,rejected\n";
  for (const IterationRecord& h : history)
    os << fmt::format("{},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.6g},{},{:.6g},{:.3g},{:.3g},{},{:.3g},{}\n", h.iteration,
                      h.order, h.residual, h.cl, h.cd, h.cm, h.cfl, h.linear_iterations, h.time_s, h.linear_residual,
                      h.update_fraction, h.limited_cells, h.model_mismatch, h.rejected ? 1 : 0);
}

int SolveResult::linear_iterations() const {
  int n = 0;
  for (const IterationRecord& h : history) n += h.linear_iterations;
  return n;
}

int SolveResult::rejected_steps() const {
  return static_cast<int>(std::count_if(history.begin(), history.end(), [](const IterationRecord& h) { return h.rejected; }));
}

namespace {

using Clock = std::chrono::steady_clock;

// U_out = a U0 + b (U1 - dt/A R1) per cell: one SSP Runge-Kutta combination.
void rk_combine(const FvGeometry& g, double cfl, std::span<const double> spectral, double a,
                std::span<const Conserved> U0, double b, std::span<const Conserved> U1,
                std::span<const Conserved> R1, std::span<Conserved> out) {
  const Index nc = g.num_cells();
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    const double dt_over_a = cfl / spectral[c];
    for (int k = 0; k < 4; ++k) out[c][k] = a * U0[c][k] + b * (U1[c][k] - dt_over_a * R1[c][k]);
  }
}

// Shu-Osher SSP forms: RK2 (1/2, 1/2), RK3 (3/4, 1/4), (1/3, 2/3). Returns the first cell
// left unphysical by a stage, or kNoCell; R holds R(U) on entry.
Index rk_step(const EulerProblem& problem, const SolverOptions& opt, std::vector<Conserved>& U,
              const std::vector<Conserved>& R, ResidualWorkspace& ws) {
  const FvGeometry& g = *problem.geometry;
  const std::vector<double> spectral = ws.spectral;  // dt from the first stage, as usual
  const std::vector<Conserved> U0 = U;
  std::vector<Conserved> U1, R1(U.size());
  rk_combine(g, opt.cfl, spectral, 0.0, U0, 1.0, U0, R, U);
  Index bad = first_unphysical_cell(U);
  const double stage[3][2] = {{0.0, 1.0}, {opt.rk_stages == 2 ? 0.5 : 0.75, opt.rk_stages == 2 ? 0.5 : 0.25},
                              {1.0 / 3.0, 2.0 / 3.0}};
  for (int s = 1; s < opt.rk_stages && bad == kNoCell; ++s) {
    compute_residual(problem, U, R1, ws);
    U1 = U;
    rk_combine(g, opt.cfl, spectral, stage[s][0], U0, stage[s][1], U1, R1, U);
    bad = first_unphysical_cell(U);
  }
  if (bad != kNoCell) U = U0;
  return bad;
}

SolveResult solve_explicit(const EulerProblem& problem_in, const SolverOptions& opt, std::vector<Conserved>& U) {
  EulerProblem problem = problem_in;  // the vortex correction updates the far field's lift
  const FvGeometry& g = *problem.geometry;
  const auto t0 = Clock::now();
  SolveResult result;
  ResidualWorkspace ws;
  std::vector<Conserved> R(U.size());
  double res0 = 0.0;
  for (int it = 0;; ++it) {
    compute_residual(problem, U, R, ws);
    const double res = residual_norm(g, R);
    if (it == 0) res0 = res;
    const double drop = res0 > 0.0 && res > 0.0 ? std::log10(res0 / res) : (res == 0.0 ? 16.0 : 0.0);
    const Forces forces = compute_forces(problem, ws, opt.forces);
    for (auto& bc : problem.boundary)
      if (bc.kind == BcKind::farfield && bc.vortex_correction) bc.vortex_cl = forces.cl;
    IterationRecord rec = IterationRecord::at(it, res, forces, opt.cfl, problem.disc.order);
    rec.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    result.history.push_back(rec);
    result.iterations = it;
    result.final_residual = res;
    result.drop_orders = drop;
    result.forces = forces;
    if (opt.on_iteration) opt.on_iteration(it, res, drop, opt.cfl, forces);
    if (!std::isfinite(res)) {
      result.diverged = true;
      result.message = fmt::format("residual is not finite at iteration {}", it);
      break;
    }
    if (drop >= opt.residual_drop_orders || res == 0.0) {
      result.converged = true;
      result.message = fmt::format("converged: residual dropped {:.2f} orders in {} iterations", drop, it);
      break;
    }
    if (it >= opt.max_iterations) {
      result.message = fmt::format("NOT converged: stopped at the iteration limit {} with the residual {:.2f} "
                                   "orders down (asked for {:.2f})", it, drop, opt.residual_drop_orders);
      break;
    }
    if (const Index bad = rk_step(problem, opt, U, R, ws); bad != kNoCell) {
      result.diverged = true;
      result.bad_cell = bad;
      result.message = fmt::format("diverged at iteration {}: {}", it, describe_bad_cell(g, U, bad));
      break;
    }
  }
  result.initial_residual = res0;
  result.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

}  // namespace

SolveResult solve_steady(const EulerProblem& problem, const SolverOptions& opt, std::vector<Conserved>& U) {
  validate_problem(problem);
  const FvGeometry& g = *problem.geometry;
  const Index nc = g.num_cells();
  if (U.size() != static_cast<std::size_t>(nc))
    throw InputError("initial state", fmt::format("{} states for {} cells", U.size(), nc));
  if (const Index bad = first_unphysical_cell(U); bad != kNoCell)
    throw InputError("initial state", describe_bad_cell(g, U, bad));
  if (opt.max_iterations < 0) throw InputError("solver options", "max_iterations must not be negative");
  if (!(opt.residual_drop_orders > 0.0)) throw InputError("solver options", "residual_drop_orders must be positive");
  SolveResult result;
  if (opt.scheme == TimeScheme::explicit_rk) {
    if (opt.rk_stages < 1 || opt.rk_stages > 3)
      throw InputError("solver options", fmt::format("rk_stages must be 1, 2 or 3, not {}", opt.rk_stages));
    if (!(opt.cfl > 0.0)) throw InputError("solver options", "cfl must be positive");
    result = solve_explicit(problem, opt, U);
  } else {
    result = solve_newton_krylov(problem, opt, U);
  }
  // Wall data at the returned state (with the far field's lift of that state).
  EulerProblem at_end = problem;
  for (auto& bc : at_end.boundary)
    if (bc.kind == BcKind::farfield && bc.vortex_correction) bc.vortex_cl = result.forces.cl;
  ResidualWorkspace ws;
  std::vector<Conserved> R(U.size());
  compute_residual(at_end, U, R, ws);
  result.forces = compute_forces(at_end, ws, opt.forces);
  result.wall_cp = wall_pressure_coefficients(at_end, ws);
  return result;
}

}  // namespace hymesh
