#include "hymesh/steady_solver.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "hymesh/cfl_ceiling.hpp"
#include "hymesh/error.hpp"
#include "hymesh/jacobian.hpp"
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

std::string describe_bad_cell(const FvGeometry& g, std::span<const Conserved> U, Index c) {
  const Conserved& u = U[c];
  std::string what;
  if (!std::isfinite(u[0]) || !std::isfinite(u[1]) || !std::isfinite(u[2]) || !std::isfinite(u[3]))
    what = "state is not a number";
  else if (!(u[0] > 0.0))
    what = fmt::format("negative density {:.4g}", u[0]);
  else
    what = fmt::format("negative pressure {:.4g}", pressure(u));
  return fmt::format("cell {} at ({:.6g}, {:.6g}): {}", c, g.centroid[c].x, g.centroid[c].y, what);
}

namespace {

using Clock = std::chrono::steady_clock;

// End game: iterations without a new residual minimum before its CFL ceiling is halved.
constexpr int kEndGameStall = 10;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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

// Whether CL, CD and CM stayed within `tolerance` (max - min) over the last `window`
// iterations, the current one included (tolerance <= 0: always).
bool forces_settled(const std::vector<IterationRecord>& history, const Forces& now, int window, double tolerance) {
  if (!(tolerance > 0.0)) return true;
  if (static_cast<int>(history.size()) < window) return false;
  double lo[3] = {now.cl, now.cd, now.cm}, hi[3] = {now.cl, now.cd, now.cm};
  for (std::size_t k = history.size() - static_cast<std::size_t>(window); k < history.size(); ++k) {
    const double v[3] = {history[k].cl, history[k].cd, history[k].cm};
    for (int q = 0; q < 3; ++q) {
      lo[q] = std::min(lo[q], v[q]);
      hi[q] = std::max(hi[q], v[q]);
    }
  }
  for (int q = 0; q < 3; ++q)
    if (hi[q] - lo[q] > tolerance) return false;
  return true;
}

// Whether the smallest residual of the last `window` iterations (the current one included) is
// below `start` and within 10 % of the smallest of the `window` before them: no progress over a
// window.
bool ringing_below(const std::vector<IterationRecord>& history, double now, int window, double start) {
  const std::size_t w = static_cast<std::size_t>(window);
  if (history.size() + 1 < 2 * w) return false;
  double recent = now, before = history[history.size() + 1 - 2 * w].residual;
  for (std::size_t k = history.size() + 1 - w; k < history.size(); ++k) recent = std::min(recent, history[k].residual);
  for (std::size_t k = history.size() + 1 - 2 * w; k < history.size() + 1 - w; ++k)
    before = std::min(before, history[k].residual);
  return recent < start && recent > 0.9 * before;
}

// Recomputes a frozen limiter from U and freezes it again, blended with the values it had:
// phi = w phi(U) + (1 - w) phi(before). Leaves R and ws at the new limiter. `before` is scratch.
void refresh_frozen_limiter(const EulerProblem& problem, std::span<const Conserved> U,
                            std::vector<Conserved>& R, ResidualWorkspace& ws, double w,
                            std::vector<LimiterValues>& before) {
  before = ws.phi;
  ws.freeze_limiter = false;
  compute_residual(problem, U, R, ws);
  ws.freeze_limiter = true;
  if (w < 1.0) {
    for (std::size_t c = 0; c < ws.phi.size(); ++c)
      for (int v = 0; v < 4; ++v) ws.phi[c][v] = w * ws.phi[c][v] + (1.0 - w) * before[c][v];
    compute_residual(problem, U, R, ws);
  }
}

}  // namespace

SolveResult solve_steady(const EulerProblem& problem_in, const SolverOptions& opt,
                         std::vector<Conserved>& U) {
  validate_problem(problem_in);
  const FvGeometry& g = *problem_in.geometry;
  const Index nc = g.num_cells();
  if (U.size() != static_cast<std::size_t>(nc))
    throw InputError("initial state", fmt::format("{} states for {} cells", U.size(), nc));
  if (const Index bad = first_unphysical_cell(U); bad != kNoCell)
    throw InputError("initial state", describe_bad_cell(g, U, bad));
  if (opt.scheme == TimeScheme::explicit_rk && (opt.rk_stages < 1 || opt.rk_stages > 3))
    throw InputError("solver options", fmt::format("rk_stages must be 1, 2 or 3, not {}", opt.rk_stages));
  if (!(opt.cfl > 0.0)) throw InputError("solver options", "cfl must be positive");

  // The vortex correction needs the current lift inside the boundary conditions: work on a copy.
  bool vortex = false;
  for (const auto& bc : problem_in.boundary) vortex = vortex || (bc.kind == BcKind::farfield && bc.vortex_correction);
  EulerProblem local;
  if (vortex) local = problem_in;
  const EulerProblem& problem = vortex ? local : problem_in;

  const auto t0 = Clock::now();
  SolveResult result;
  ResidualWorkspace ws;
  std::vector<Conserved> R(nc), U0(nc), U1(nc), R1(nc);
  std::vector<double> diag(nc), rhs(4 * static_cast<std::size_t>(nc)), dU(rhs.size());
  BlockCsr J;
  BlockIlu0 ilu;
  JacobianWorkspace jac_ws;
  GmresWorkspace gmres_ws;
  if (opt.scheme == TimeScheme::implicit_euler) J = cell_graph_pattern(g);
  double cfl = opt.cfl;
  bool newton = false;
  // The end game (steady_solver.hpp): the discretization is fixed and the transient is over.
  bool end_game = false;
  CflCeiling end_game_ceiling(opt.cfl_max, std::max(opt.cfl_max, opt.cfl_max_end_game), kEndGameStall);
  double cfl_assembled = -1.0;  // CFL number of the Jacobian and ILU(0) in J / ilu (-1: none)
  int since_assembly = 0;
  ResidualWorkspace ws_nk;  // matrix-free products: frozen limiter copied at the switch
  std::vector<Conserved> U_nk(nc), R_nk(nc);
  double res0 = 0.0, res_prev = 0.0, res_best = 0.0;
  int since_best = 0;
  const bool limited = problem.disc.order >= 2 && problem.disc.limiter;
  const bool implicit = opt.scheme == TimeScheme::implicit_euler;
  double stall_cap = opt.cfl_max;  // implicit CFL ceiling before the end game, halved on stalls
  // With the limiter frozen before the end game a stall is the first-order Jacobian failing to
  // support the CFL number: its ceiling (cfl_ceiling.hpp) is halved then, down to cfl.
  CflCeiling frozen_ceiling(std::min(opt.cfl, opt.cfl_max), opt.cfl_max, std::max(1, opt.freeze_limiter_stall));
  // A frozen limiter can belong to a transient the solve has since left (the loop's adapted
  // cycles freeze it 80 iterations after a transferred start): the frozen problem then creeps
  // at the floor CFL number (cfl_ceiling.hpp), and it is recomputed from the state, unblended
  // (the old one is the problem), as one of the limiter_refreshes.
  bool stall_refresh = false;

  // The residual of the first evaluation with the limiter frozen as it is now (at the freeze or
  // the last refresh); refresh points are limiter_refresh_orders below it. Relative to this and
  // not to the start: a free-stream start on fine O-grid cells can begin 2 orders above the
  // level where the transient ends, and 6 orders from there left CL drifting 5e-6 per iteration.
  double frozen_residual = -1.0;
  std::vector<LimiterValues> phi_before;
  if (!(opt.limiter_refresh_weight > 0.0 && opt.limiter_refresh_weight <= 1.0))
    throw InputError("solver options",
                     fmt::format("limiter_refresh_weight must be in (0, 1], not {}", opt.limiter_refresh_weight));
  const auto drop_from_start = [&](double r) {
    return res0 > 0.0 && r > 0.0 ? std::log10(res0 / r) : (r == 0.0 ? 16.0 : 0.0);
  };

  for (int it = 0;; ++it) {
    compute_residual(problem, U, R, ws);
    double res = residual_norm(g, R);
    if (it == 0) res0 = res;
    double drop = drop_from_start(res);
    Forces forces = compute_forces(problem, ws, opt.forces);
    bool refreshed = false;
    if (limited && ws.freeze_limiter && frozen_residual < 0.0) {
      frozen_residual = res;
      frozen_ceiling.reset(res);
    }
    if (limited && ws.freeze_limiter && opt.limiter_refreshes > 0 && !result.limiter_settled &&
        (stall_refresh || res <= frozen_residual * std::pow(10.0, -opt.limiter_refresh_orders) ||
         drop >= opt.residual_drop_orders)) {
      // A stall refresh says nothing about a fixed point: the forces are compared only at the
      // points where the frozen problem has converged its orders.
      if (result.limiter_refreshes > 0 && !stall_refresh) {
        const Forces& last = result.refresh_points.back();
        result.refresh_force_change = std::max({std::abs(forces.cl - last.cl), std::abs(forces.cd - last.cd),
                                                std::abs(forces.cm - last.cm)});
        result.limiter_settled = result.refresh_force_change <= opt.refresh_force_tolerance;
      }
      if (!result.limiter_settled && result.limiter_refreshes < opt.limiter_refreshes) {
        result.refresh_points.push_back(forces);
        refresh_frozen_limiter(problem, U, R, ws, stall_refresh ? 1.0 : opt.limiter_refresh_weight, phi_before);
        ++result.limiter_refreshes;
        if (stall_refresh) ++result.stall_refreshes;
        res = residual_norm(g, R);
        drop = drop_from_start(res);
        forces = compute_forces(problem, ws, opt.forces);
        refreshed = true;
        frozen_residual = res;
        // The jump is the new limiter's, not a CFL number too high: no back-off, and the stall
        // rules count from here, the end game's ceiling back at its maximum (the transient after
        // a refresh halved it to cfl_max on the 131k-cell M 0.8 O-grid, and the rest of the
        // drop then took 700 iterations).
        res_prev = res;
        res_best = res;
        since_best = 0;
        end_game_ceiling.reset(res);
        frozen_ceiling.reset(res);
        if (newton) {
          ws_nk = ws;
          ws_nk.freeze_limiter = true;
        }
      }
    }
    stall_refresh = false;
    // A residual that jumps up means the CFL number outran what the first-order linearisation
    // of the (second-order) residual supports: back off, then ramp again.
    if (opt.scheme == TimeScheme::implicit_euler && it > 0 && !refreshed && res > opt.cfl_backoff_ratio * res_prev)
      cfl = std::max(opt.cfl, 0.25 * cfl);
    const double res_before = it > 0 ? res_prev : res;
    res_prev = res;
    if (vortex)
      for (auto& bc : local.boundary)
        if (bc.kind == BcKind::farfield && bc.vortex_correction) bc.vortex_cl = forces.cl;
    IterationRecord rec;
    rec.iteration = it;
    rec.residual = res;
    rec.cl = forces.cl;
    rec.cd = forces.cd;
    rec.cm = forces.cm;
    rec.cfl = cfl;
    result.iterations = it;
    result.final_residual = res;
    result.drop_orders = drop;
    result.forces = forces;
    if (!std::isfinite(res)) {
      result.diverged = true;
      result.message = fmt::format("residual is not finite at iteration {}", it);
      break;
    }
    if (drop >= opt.residual_drop_orders || res == 0.0) {
      result.converged = true;
      result.message = fmt::format("converged: residual dropped {:.2f} orders in {} iterations", drop, it);
      if (result.limiter_refreshes > 0)
        result.message += fmt::format("; limiter refreshed {} times, forces {} by {:.2g} between the last two",
                                      result.limiter_refreshes,
                                      result.limiter_settled ? "settled" : "NOT settled",
                                      result.refresh_force_change);
      rec.time_s = seconds_since(t0);
      result.history.push_back(rec);
      if (opt.on_iteration) opt.on_iteration(it, res, drop, cfl, forces);
      break;
    }
    if (it >= opt.max_iterations) {
      result.message = fmt::format("stopped at the iteration limit {}: residual dropped {:.2f} orders", it, drop);
      rec.time_s = seconds_since(t0);
      result.history.push_back(rec);
      if (opt.on_iteration) opt.on_iteration(it, res, drop, cfl, forces);
      break;
    }
    if (it == 0 || res < res_best) {
      res_best = res;
      since_best = 0;
    } else {
      ++since_best;
    }
    if (opt.freeze_limiter_orders > 0.0 && drop >= opt.freeze_limiter_orders) ws.freeze_limiter = true;
    if (limited && !ws.freeze_limiter && opt.freeze_limiter_stall > 0 && since_best >= opt.freeze_limiter_stall) {
      // A stall with the limiter live is limiter ringing. Past one order of drop, and once the
      // forces have settled, freeze. The forces matter: a limiter frozen while a shock still
      // moves keeps limiting where the shock was, and the converged solution then depends on
      // when that happened (a 33k-cell M 0.8 O-grid frozen at iteration ~60 converged to CL
      // 0.3252; its live limiter rings about the settled CL 0.3221 +- 1e-4). Past one order with
      // the forces still moving, the CFL number stays: on our hybrid NACA 0012 meshes that is
      // the circulation building up, and lower CFL numbers only slow it.
      // Before one order the ringing comes from a CFL number the live limiter does not support
      // (a first-order Jacobian stepping a shock through a switching limiter): on the M 3 ramp's
      // triangles CFL 300 left cells at Mach 8 ahead of the shock, which a freeze would have
      // kept and CFL 20 heals. So the implicit scheme halves its live ceiling, and freezes once
      // it is down to the starting CFL number. "No new minimum" alone is not ringing there: a
      // start-up transient raises the residual above its first value (the M 3 ramp's 192 x 160
      // quads: 14 -> 112 by iteration 20, below 14 again by 55, then falling steadily at CFL
      // 300); ringing is a residual below its start that stopped falling.
      const bool past_one_order = std::log10(res0 / res_best) >= 1.0;
      const bool ringing = !past_one_order && implicit &&
                           ringing_below(result.history, res, opt.freeze_limiter_stall, res0);
      if ((past_one_order && forces_settled(result.history, forces, opt.freeze_limiter_stall,
                                            opt.freeze_force_tolerance)) ||
          (ringing && stall_cap <= opt.cfl)) {
        ws.freeze_limiter = true;
        stall_cap = opt.cfl_max;
        since_best = 0;
      } else if (ringing) {
        stall_cap = std::max(opt.cfl, 0.5 * std::min(stall_cap, cfl));
        cfl = std::min(cfl, stall_cap);
        since_best = 0;
      }
    } else if (implicit && limited && ws.freeze_limiter && !end_game && opt.freeze_limiter_stall > 0) {
      stall_cap = frozen_ceiling.update(res, cfl);
      cfl = std::min(cfl, stall_cap);
      stall_refresh = frozen_ceiling.creeping_at_floor();
    }

    if (opt.scheme == TimeScheme::explicit_rk) {
      U0 = U;
      const std::vector<double> spectral = ws.spectral;  // dt from the first stage, as usual
      Index bad = kNoCell;
      // Shu-Osher SSP forms: RK2 (1/2, 1/2), RK3 (3/4, 1/4), (1/3, 2/3).
      rk_combine(g, cfl, spectral, 0.0, U0, 1.0, U0, R, U);
      bad = first_unphysical_cell(U);
      if (bad == kNoCell && opt.rk_stages >= 2) {
        compute_residual(problem, U, R1, ws);
        U1 = U;
        if (opt.rk_stages == 2)
          rk_combine(g, cfl, spectral, 0.5, U0, 0.5, U1, R1, U);
        else
          rk_combine(g, cfl, spectral, 0.75, U0, 0.25, U1, R1, U);
        bad = first_unphysical_cell(U);
      }
      if (bad == kNoCell && opt.rk_stages == 3) {
        compute_residual(problem, U, R1, ws);
        U1 = U;
        rk_combine(g, cfl, spectral, 1.0 / 3.0, U0, 2.0 / 3.0, U1, R1, U);
        bad = first_unphysical_cell(U);
      }
      if (bad != kNoCell) {
        result.diverged = true;
        result.bad_cell = bad;
        result.message = fmt::format("diverged at iteration {}: {}", it, describe_bad_cell(g, U, bad));
        U = U0;
        break;
      }
    } else {
      for (Index c = 0; c < nc; ++c)
        for (int k = 0; k < 4; ++k) rhs[4 * static_cast<std::size_t>(c) + k] = -R[c][k];
      const bool smooth = problem.disc.order < 2 || !problem.disc.limiter || ws.freeze_limiter;
      if (!newton && opt.newton_krylov_orders > 0.0 && smooth && drop >= opt.newton_krylov_orders) {
        newton = true;
        ws_nk = ws;
        ws_nk.freeze_limiter = true;
      }
      rec.newton_krylov = newton;
      double cfl_cap = newton ? std::max(opt.cfl_max, opt.cfl_max_newton) : opt.cfl_max;
      if (limited && !end_game) cfl_cap = std::min(cfl_cap, stall_cap);
      if (!end_game && smooth && drop >= opt.end_game_orders) {
        end_game = true;
        end_game_ceiling.reset(res);
      }
      GmresOptions gopt = opt.gmres;
      if (end_game && !newton) {
        // A ceiling the defect correction does not support shows as a residual that stops
        // reaching new minima (on our hybrid NACA 0012 meshes above CFL ~1000).
        cfl_cap = std::max(cfl_cap, end_game_ceiling.update(res, cfl));
        cfl = std::min(cfl, cfl_cap);
        rec.cfl = cfl;
        if (opt.linear_tolerance_end_game > 0.0) gopt.relative_tolerance = opt.linear_tolerance_end_game;
      }
      // A lagged Jacobian is only kept while the residual falls.
      const int reuse = end_game && !newton && res <= res_before ? opt.jacobian_reuse : 0;
      double u_rms = 0.0;
      if (newton) {
        for (Index c = 0; c < nc; ++c)
          for (int k = 0; k < 4; ++k) u_rms += U[c][k] * U[c][k];
        u_rms = std::sqrt(u_rms / (4.0 * nc));
      }
      const LinearOperator exact_jacobian = [&](std::span<const double> v, std::span<double> out) {
        double v_rms = 0.0;
        for (double x : v) v_rms += x * x;
        v_rms = std::sqrt(v_rms / static_cast<double>(v.size()));
        if (v_rms == 0.0) {
          std::fill(out.begin(), out.end(), 0.0);
          return;
        }
        // Step of about sqrt(machine epsilon) relative to the state (Knoll and Keyes 2004, eq. 11).
        const double e = 1e-7 * (1.0 + u_rms) / v_rms;
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
        for (Index c = 0; c < nc; ++c)
          for (int k = 0; k < 4; ++k) U_nk[c][k] = U[c][k] + e * v[4 * static_cast<std::size_t>(c) + k];
        compute_residual(problem, U_nk, R_nk, ws_nk);
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
        for (Index c = 0; c < nc; ++c)
          for (int k = 0; k < 4; ++k) {
            const std::size_t i = 4 * static_cast<std::size_t>(c) + k;
            out[i] = diag[c] * v[i] + (R_nk[c][k] - R[c][k]) / e;
          }
      };
      bool accepted = false;
      Index bad = kNoCell;
      for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
        if (attempt > 0 || cfl != cfl_assembled || since_assembly >= reuse) {
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
          for (Index c = 0; c < nc; ++c) diag[c] = ws.spectral[c] / cfl;
          assemble_jacobian(problem, U, diag, J, jac_ws);
          factorize_ilu0(J, ilu);
          cfl_assembled = cfl;
          since_assembly = 0;
        } else {
          ++since_assembly;  // the end game's operator changes little: keep J and its ILU(0)
        }
        const GmresResult lin = newton ? gmres(exact_jacobian, ilu, rhs, dU, gopt, gmres_ws)
                                       : gmres(J, ilu, rhs, dU, gopt, gmres_ws);
        rec.linear_iterations += lin.iterations;
        rec.linear_residual = lin.relative_residual;
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
        for (Index c = 0; c < nc; ++c)
          for (int k = 0; k < 4; ++k) U1[c][k] = U[c][k] + dU[4 * static_cast<std::size_t>(c) + k];
        bad = first_unphysical_cell(U1);
        if (bad == kNoCell) {
          accepted = true;
        } else {
          cfl = std::max(0.5 * cfl, 1e-3);
        }
      }
      if (!accepted) {
        result.diverged = true;
        result.bad_cell = bad;
        result.message = fmt::format("diverged at iteration {}: {} even with CFL reduced to {:.3g}", it,
                                     describe_bad_cell(g, U1, bad), cfl);
        break;
      }
      U.swap(U1);
      cfl = std::min(cfl * opt.cfl_growth, cfl_cap);
    }
    rec.time_s = seconds_since(t0);
    result.history.push_back(rec);
    if (opt.on_iteration) opt.on_iteration(it, res, drop, rec.cfl, forces);
  }
  result.initial_residual = res0;
  result.time_s = seconds_since(t0);
  // Wall data at the returned state.
  compute_residual(problem, U, R, ws);
  result.forces = compute_forces(problem, ws, opt.forces);
  result.wall_cp = wall_pressure_coefficients(problem, ws);
  return result;
}

}  // namespace hymesh
