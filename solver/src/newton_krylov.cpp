#include "hymesh/newton_krylov.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <memory>

#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/jacobian.hpp"
#include "hymesh/petsc_krylov.hpp"
#include "hymesh/pseudo_transient.hpp"
#include "parallel.hpp"

namespace hymesh {

std::array<double, 4> conserved_scales(const Primitive& ref) {
  const double q = std::max(std::hypot(ref.u, ref.v), sound_speed(ref));
  return {ref.rho, ref.rho * q, ref.rho * q, ref.rho * q * q};
}

namespace {

using Clock = std::chrono::steady_clock;

// A trial update is halved this many times at most to keep every cell physical.
constexpr int kPhysicalHalvings = 4;
// Smallest factor of a cell's local time step after one limited update.
constexpr double kLocalCut = 0.1;

// The forces of all ranks (each rank's share is that of its owned cells' wall faces).
Forces global_forces(const EulerProblem& p, const ResidualWorkspace& ws, const ForceReference& ref, RankDomain* dom) {
  Forces f = compute_forces(p, ws, ref);
  if (!dom) return f;
  std::array<double, 5> v{f.cl, f.cd, f.cm, f.cx, f.cy};
  dom->sum(v);
  return Forces{v[0], v[1], v[2], v[3], v[4]};
}

// residual_norm over the owned cells of all ranks.
double global_norm(const FvGeometry& g, std::span<const Conserved> R, RankDomain* dom) {
  if (!dom) return residual_norm(g, R);
  return std::sqrt(dom->sum(residual_sum_squares(g, R)) / static_cast<double>(dom->global_cells()));
}

// The rows of the Krylov unknowns over the ranks of `domain` (none on one process).
std::unique_ptr<DistributedRows> distributed_rows(const RankDomain* domain) {
  if (domain == nullptr) return nullptr;
  auto rows = std::make_unique<DistributedRows>();
  rows->owned_rows = domain->sub().num_owned;
  rows->global_row = domain->global_row();
  return rows;
}

// The iteration of newton_krylov.hpp on one process's whole mesh or, given a RankDomain, on one
// rank's part of it (distributed.hpp): there the per-cell work runs on the local cells, the
// Krylov vectors and every norm, count and update on the owned ones, and the decisions (CFL
// number, acceptance, update fraction) are taken from sums and minima over all ranks, so that
// every rank takes the same ones.
class NewtonKrylov {
 public:
  NewtonKrylov(const EulerProblem& problem, const SolverOptions& opt, RankDomain* domain = nullptr)
      : p_(problem),
        g_(*problem.geometry),
        opt_(opt),
        dom_(domain),
        nc_(g_.num_cells()),
        no_(g_.num_owned()),
        n_(4 * static_cast<std::size_t>(no_)),
        global_cells_(domain ? static_cast<double>(domain->global_cells()) : static_cast<double>(no_)),
        s_(conserved_scales(problem.reference)),
        rows_(distributed_rows(domain)),
        krylov_options_(resolved_krylov_options(opt.krylov, domain != nullptr)),
        krylov_(cell_graph_pattern(g_), krylov_options_,
                preconditioner_levels(g_, krylov_options_.preconditioner, g_.area), rows_.get()),
        pseudo_(opt.pseudo_time) {
    R_.resize(nc_);
    R_trial_.resize(nc_);
    U_trial_.resize(nc_);
    diag_.resize(nc_);
    frac_.assign(nc_, 1.0);
    JdU_.resize(n_);
    cell_mismatch_.assign(nc_, 0.0);
    cell_residual_.assign(nc_, 0.0);
    local_.assign(nc_, 1.0);
    rhs_.resize(n_);
    dU_.resize(n_);
    // One gradient operator for the three workspaces (about 140 bytes per cell each).
    if (p_.disc.order >= 2) ws_.lsq = ws_trial_.lsq = ws_mf_.lsq = gradient_operator(p_);
  }

  // Iterates from U, numbering the iterations from first_iteration (the iteration limit counts
  // them all) and measuring the residual's drop from reference (<= 0: from U's own residual).
  SolveResult run(std::vector<Conserved>& U, int first_iteration, double reference);

 private:
  double sum(double x) { return dom_ ? dom_->sum(x) : x; }
  void exchange(std::span<Conserved> U) {
    if (dom_) dom_->exchange(U);
  }
  double norm(std::span<const Conserved> R) { return global_norm(g_, R, dom_); }
  Forces forces_of(const ResidualWorkspace& ws);
  Index first_bad_cell(std::span<const Conserved> U);
  std::string describe(std::span<const Conserved> U, Index bad);
  double limit_update(std::span<const Conserved> U);
  double model_mismatch(std::span<const Conserved> U, double a);
  void adapt_local_steps(bool measured);
  double perturb(std::span<const Conserved> U, std::span<const double> x, std::vector<Conserved>& Us,
                 std::vector<Conserved>& Rs, ResidualWorkspace& ws);
  void evaluate(std::span<const Conserved> U, std::span<Conserved> R, ResidualWorkspace& ws);
  void matrix_free_product(std::span<const Conserved> U, std::span<const double> x, std::span<double> y);
  KrylovResult solve_linear(std::span<const Conserved> U);

  EulerProblem p_;
  const FvGeometry& g_;
  const SolverOptions& opt_;
  RankDomain* dom_;
  const Index nc_;               // local cells (all, on one process)
  const Index no_;               // owned cells: the Krylov unknowns' and the norms' cells
  const std::size_t n_;          // Krylov unknowns of this rank
  const double global_cells_;    // over all ranks
  const std::array<double, 4> s_;
  std::unique_ptr<DistributedRows> rows_;
  JacobianWorkspace jac_ws_;
  const KrylovOptions krylov_options_;
  KrylovSolver krylov_;
  PseudoTransientController pseudo_;
  ResidualWorkspace ws_, ws_trial_;
  std::vector<Conserved> R_, R_trial_, U_trial_;
  std::vector<double> diag_, rhs_, dU_;
  std::vector<double> frac_;   // per cell: the fraction of the update taken
  std::vector<double> JdU_;    // J A dU where some cell's update was cut
  std::vector<double> cell_mismatch_, cell_residual_;  // squared, per cell, of the last step
  std::vector<Conserved> U_mf_, R_mf_;
  ResidualWorkspace ws_mf_;
  std::vector<double> local_;  // per cell: local pseudo-time step / the global CFL number's
  double u_rms_ = 0.0;         // RMS of the scaled state of the current step
};

void NewtonKrylov::evaluate(std::span<const Conserved> U, std::span<Conserved> R, ResidualWorkspace& ws) {
  compute_residual(p_, U, R, ws);
}

Forces NewtonKrylov::forces_of(const ResidualWorkspace& ws) { return global_forces(p_, ws, opt_.forces, dom_); }


// The first owned cell of U (in the whole mesh's numbering, over all ranks) whose state is not
// physical; kNoCell when there is none. Every rank gets the same answer.
Index NewtonKrylov::first_bad_cell(std::span<const Conserved> U) {
  const Index bad = first_unphysical_cell(U.first(static_cast<std::size_t>(no_)));
  if (!dom_) return bad;
  return dom_->first_cell(bad == kNoCell ? kNoCell : dom_->sub().global_cell[bad]).first;
}

// describe_bad_cell of the whole mesh's cell `bad`, told by the rank that owns it.
std::string NewtonKrylov::describe(std::span<const Conserved> U, Index bad) {
  if (!dom_) return describe_bad_cell(g_, U, bad);
  const Index local = first_unphysical_cell(U.first(static_cast<std::size_t>(no_)));
  const auto [cell, owner] = dom_->first_cell(local == kNoCell ? kNoCell : dom_->sub().global_cell[local]);
  std::string text;
  if (dom_->rank() == owner) text = describe_bad_cell(g_, U, local, cell);
  return dom_->broadcast(text, owner);
}

// Per cell, the largest fraction a_c <= 1 of the update that lowers neither density nor
// pressure by more than max_update_fraction of its value (into frac_); the smallest of them.
double NewtonKrylov::limit_update(std::span<const Conserved> U) {
  const double f = opt_.max_update_fraction;
  double a_min = 1.0;
#pragma omp parallel for reduction(min : a_min) schedule(static) if (no_ > kMinParallelLoop)
  for (Index c = 0; c < no_; ++c) {
    const double* d = dU_.data() + 4 * static_cast<std::size_t>(c);
    double a = 1.0;
    const double drop_rho = -d[0];
    if (drop_rho > f * U[c][0]) a = std::min(a, f * U[c][0] / drop_rho);
    const std::array<double, 4> dp_dU = pressure_gradient(U[c]);
    const double drop_p = -(dp_dU[0] * d[0] + dp_dU[1] * d[1] + dp_dU[2] * d[2] + dp_dU[3] * d[3]);
    const double p = pressure(U[c]);
    if (drop_p > f * p) a = std::min(a, f * p / drop_p);
    frac_[c] = a;
    a_min = std::min(a_min, a);
  }
  return dom_ ? dom_->min(a_min) : a_min;
}

// || R(U + a A dU) - R(U) - J a A dU || / || R(U) || (pseudo_transient.hpp), R_trial_ holding
// R(U + a A dU), A = frac_, in the norm of the rates R / (A_c s_k). Where no cell was cut, the
// linear system gives J a dU = -a (R + D dU) up to the Krylov residual; otherwise J a A dU takes
// one more matrix-free product.
double NewtonKrylov::model_mismatch(std::span<const Conserved> U, double a) {
  const bool cut = sum(std::any_of(frac_.begin(), frac_.begin() + no_, [](double x) { return x < 1.0; }) ? 1.0 : 0.0) > 0.0;
  if (cut) {
    std::vector<double>& step = rhs_;  // free after the linear solve; scaled like the Krylov unknowns
    for (Index c = 0; c < no_; ++c)
      for (int k = 0; k < 4; ++k) {
        const std::size_t i = 4 * static_cast<std::size_t>(c) + k;
        step[i] = a * frac_[c] * dU_[i] / s_[k];
      }
    const double e = perturb(U, step, U_mf_, R_mf_, ws_mf_);
    for (Index c = 0; c < no_; ++c)
      for (int k = 0; k < 4; ++k)
        JdU_[4 * static_cast<std::size_t>(c) + k] = e == 0.0 ? 0.0 : (R_mf_[c][k] - R_[c][k]) / e;
  }
#pragma omp parallel for schedule(static) if (no_ > kMinParallelLoop)
  for (Index c = 0; c < no_; ++c) {
    double ec = 0.0, rc = 0.0;
    for (int k = 0; k < 4; ++k) {
      const std::size_t i = 4 * static_cast<std::size_t>(c) + k;
      const double predicted = cut ? R_[c][k] + JdU_[i] : (1.0 - a) * R_[c][k] - a * diag_[c] * dU_[i];
      const double w = 1.0 / (g_.area[c] * s_[k]);
      ec += (R_trial_[c][k] - predicted) * (R_trial_[c][k] - predicted) * w * w;
      rc += R_[c][k] * R_[c][k] * w * w;
    }
    cell_mismatch_[c] = ec;
    cell_residual_[c] = rc;
  }
  // Summed serially: a fixed order keeps the CFL decisions independent of the thread count.
  std::array<double, 2> er{0.0, 0.0};
  for (Index c = 0; c < no_; ++c) {
    er[0] += cell_mismatch_[c];
    er[1] += cell_residual_[c];
  }
  if (dom_) dom_->sum(er);
  const double e2 = er[0], r2 = er[1];
  return r2 > 0.0 ? std::sqrt(e2 / r2) : 0.0;
}

// Local pseudo-time steps: a cell whose own mismatch exceeds the larger of its residual and the
// mesh's mean has its step shortened for the next iteration (by sqrt(target / ratio), the
// mismatch growing with the square of the step), and so does one whose update was cut to stay
// physical (by its fraction); every other cell's step is lengthened back by 2, up to the global
// CFL number's. A shock moving through a few cells then slows down those cells alone, and the
// rest of the mesh goes on at the CFL number the controller chose.
void NewtonKrylov::adapt_local_steps(bool measured) {
  double r_mean = 0.0;
  for (Index c = 0; c < no_; ++c) r_mean += cell_residual_[c];
  r_mean = sum(r_mean) / global_cells_;
  const double target = opt_.pseudo_time.target;
#pragma omp parallel for schedule(static) if (no_ > kMinParallelLoop)
  for (Index c = 0; c < no_; ++c) {
    double factor = 2.0;
    if (frac_[c] < 1.0) factor = std::max(frac_[c], kLocalCut);
    if (measured) {
      const double ratio = std::sqrt(cell_mismatch_[c] / std::max(cell_residual_[c], r_mean));
      if (ratio > 1.0) factor = std::min(factor, std::max(kLocalCut, std::sqrt(target / ratio)));
    }
    local_[c] = std::min(1.0, local_[c] * factor);
  }
}



// Us = U + e S x and Rs = R(Us) for the scaled direction x, e about sqrt(machine epsilon)
// relative to the scaled state (Knoll and Keyes 2004, eq. 11); returns e, 0 when x = 0 (nothing
// evaluated). u_rms_ is U's, set once per step.
double NewtonKrylov::perturb(std::span<const Conserved> U, std::span<const double> x, std::vector<Conserved>& Us,
                             std::vector<Conserved>& Rs, ResidualWorkspace& ws) {
  double x2 = 0.0;
  for (std::size_t i = 0; i < n_; ++i) x2 += x[i] * x[i];
  x2 = sum(x2);
  if (x2 == 0.0) return 0.0;
  const double e = 1e-7 * (1.0 + u_rms_) / std::sqrt(x2 / (4.0 * global_cells_));
  Us.resize(nc_);
  Rs.resize(nc_);
#pragma omp parallel for schedule(static) if (no_ > kMinParallelLoop)
  for (Index c = 0; c < no_; ++c)
    for (int k = 0; k < 4; ++k) Us[c][k] = U[c][k] + e * s_[k] * x[4 * static_cast<std::size_t>(c) + k];
  exchange(Us);
  evaluate(Us, Rs, ws);
  return e;
}

// y = (A S)^-1 (D + dR/dU) S x, D the pseudo-time diagonal, S the scales, A the cell areas:
// one residual evaluation (into the trial workspace, free during the linear solve).
void NewtonKrylov::matrix_free_product(std::span<const Conserved> U, std::span<const double> x,
                                       std::span<double> y) {
  const double e = perturb(U, x, U_trial_, R_trial_, ws_trial_);
  if (e == 0.0) {
    std::fill(y.begin(), y.end(), 0.0);
    return;
  }
#pragma omp parallel for schedule(static) if (no_ > kMinParallelLoop)
  for (Index c = 0; c < no_; ++c)
    for (int k = 0; k < 4; ++k) {
      const std::size_t i = 4 * static_cast<std::size_t>(c) + k;
      y[i] = (diag_[c] * x[i] + (R_trial_[c][k] - R_[c][k]) / (e * s_[k])) / g_.area[c];
    }
}

// Assembles the preconditioner at the current CFL number and solves for the update dU_.
KrylovResult NewtonKrylov::solve_linear(std::span<const Conserved> U) {
  const double cfl = pseudo_.cfl();
  double u2 = 0.0;
  for (Index c = 0; c < no_; ++c)
    for (int k = 0; k < 4; ++k) u2 += (U[c][k] / s_[k]) * (U[c][k] / s_[k]);
  u_rms_ = std::sqrt(sum(u2) / (4.0 * global_cells_));
#pragma omp parallel for schedule(static) if (nc_ > kMinParallelLoop)
  for (Index c = 0; c < nc_; ++c) diag_[c] = ws_.spectral[c] / (cfl * local_[c]);
  // Assembled into the Krylov solver's own matrix, whose blocks are PETSc's.
  BlockCsr& J = krylov_.matrix();
  assemble_jacobian(p_, U, diag_, J, jac_ws_);
  // Scaled blocks (A_row S)^-1 B S: entry (a, b) times s_b / (A_row s_a).
#pragma omp parallel for schedule(static) if (nc_ > kMinParallelLoop)
  for (Index row = 0; row < nc_; ++row)
    for (Index k = J.row_offsets[row]; k < J.row_offsets[row + 1]; ++k)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) J.blocks[k](a, b) *= s_[b] / (g_.area[row] * s_[a]);
  krylov_.matrix_changed();
  for (Index c = 0; c < no_; ++c)
    for (int k = 0; k < 4; ++k) rhs_[4 * static_cast<std::size_t>(c) + k] = -R_[c][k] / (g_.area[c] * s_[k]);
  const LinearOperator A = [&](std::span<const double> x, std::span<double> y) { matrix_free_product(U, x, y); };
  KrylovResult lin = krylov_.solve(A, rhs_, dU_);
#pragma omp parallel for schedule(static) if (no_ > kMinParallelLoop)
  for (Index c = 0; c < no_; ++c)
    for (int k = 0; k < 4; ++k) dU_[4 * static_cast<std::size_t>(c) + k] *= s_[k];
  return lin;
}

SolveResult NewtonKrylov::run(std::vector<Conserved>& U, int first_iteration, double reference) {
  const auto t0 = Clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  SolveResult result;
  exchange(U);
  Forces forces = evaluate_at_own_lift(p_, opt_.forces, U, R_, ws_, dom_);
  const bool vortex = has_vortex_correction(p_);
  double res = norm(R_);
  const double res0 = reference > 0.0 ? reference : res;
  result.initial_residual = res0;
  const auto drop_of = [&](double r) { return res0 > 0.0 && r > 0.0 ? std::log10(res0 / r) : (r == 0.0 ? 16.0 : 0.0); };
  for (int it = first_iteration;; ++it) {
    const Forces at_start = forces;
    IterationRecord rec = IterationRecord::at(it, res, forces, pseudo_.cfl(), p_.disc.order);
    result.iterations = it;
    result.final_residual = res;
    result.drop_orders = drop_of(res);
    result.forces = forces;
    if (!std::isfinite(res)) {
      result.diverged = true;
      result.message = fmt::format("residual is not finite at iteration {}", it);
      break;
    }
    if (result.drop_orders >= opt_.residual_drop_orders || res == 0.0) {
      result.converged = true;
      result.message = fmt::format("converged: residual dropped {:.2f} orders in {} iterations", result.drop_orders, it);
      rec.time_s = seconds();
      result.history.push_back(rec);
      if (opt_.on_iteration) opt_.on_iteration(it, res, result.drop_orders, rec.cfl, forces);
      break;
    }
    if (it >= opt_.max_iterations) {
      result.message = fmt::format("NOT converged: stopped at the iteration limit {} with the residual {:.2f} "
                                   "orders down (asked for {:.2f})",
                                   it, result.drop_orders, opt_.residual_drop_orders);
      rec.time_s = seconds();
      result.history.push_back(rec);
      if (opt_.on_iteration) opt_.on_iteration(it, res, result.drop_orders, rec.cfl, forces);
      break;
    }

    const KrylovResult lin = solve_linear(U);
    rec.linear_iterations = lin.iterations;
    rec.linear_residual = lin.relative_residual;
    if (lin.failed) {
      // No update to try: the same step again at a smaller CFL number, whose larger diagonal
      // makes the preconditioner's factorisation better posed.
      rec.rejected = true;
      rec.time_s = seconds();
      result.history.push_back(rec);
      if (!pseudo_.update(std::numeric_limits<double>::infinity(), 1.0, false)) {
        result.diverged = true;
        result.message = fmt::format("diverged at iteration {}: the linear solve failed ({}) even at CFL {:.3g}", it,
                                     lin.reason, pseudo_.cfl());
        break;
      }
      continue;
    }
    const double a_min = limit_update(U);
    Index bad = kNoCell;
    double a = 1.0;
    for (int h = 0; h <= kPhysicalHalvings; ++h, a *= 0.5) {
#pragma omp parallel for schedule(static) if (no_ > kMinParallelLoop)
      for (Index c = 0; c < no_; ++c)
        for (int k = 0; k < 4; ++k)
          U_trial_[c][k] = U[c][k] + a * frac_[c] * dU_[4 * static_cast<std::size_t>(c) + k];
      bad = first_bad_cell(U_trial_);
      if (bad == kNoCell) break;
    }
    exchange(U_trial_);
    rec.update_fraction = a * a_min;
    const Index limited = static_cast<Index>(
        std::count_if(frac_.begin(), frac_.begin() + no_, [](double x) { return x < 1.0; }));
    rec.limited_cells = dom_ ? dom_->sum(limited) : limited;
    double res_trial = std::numeric_limits<double>::infinity();
    double mismatch = std::numeric_limits<double>::infinity();
    if (bad == kNoCell) {
      evaluate(U_trial_, R_trial_, ws_trial_);
      res_trial = norm(R_trial_);
      mismatch = model_mismatch(U, a);
    }
    rec.model_mismatch = mismatch;
    const bool take = bad == kNoCell && pseudo_.acceptable(res, res_trial, mismatch);
    const bool go_on = pseudo_.update(mismatch, lin.relative_residual / krylov_options_.relative_tolerance, take);
    adapt_local_steps(bad == kNoCell);
    if (take) {
      U.swap(U_trial_);
      R_.swap(R_trial_);
      std::swap(ws_, ws_trial_);
      forces = forces_of(ws_);
      if (vortex) {
        set_vortex_lift(p_, forces.cl);
        evaluate(U, R_, ws_);
      }
      res = norm(R_);
    } else {
      rec.rejected = true;
      if (!go_on) {
        result.diverged = true;
        result.bad_cell = bad;
        result.message =
            bad != kNoCell
                ? fmt::format("diverged at iteration {}: {} even at CFL {:.3g}", it, describe(U_trial_, bad),
                              pseudo_.cfl())
                : fmt::format("diverged at iteration {}: every step raises the residual, even at CFL {:.3g}", it,
                              pseudo_.cfl());
        rec.time_s = seconds();
        result.history.push_back(rec);
        break;
      }
    }
    rec.time_s = seconds();
    result.history.push_back(rec);
    if (opt_.on_iteration) opt_.on_iteration(it, rec.residual, drop_of(rec.residual), rec.cfl, at_start);
  }
  result.time_s = seconds();
  return result;
}

// The second-order problem solved from the converged first-order solution (newton_krylov.hpp):
// both phases share the iteration limit and are numbered as one run; the drop is measured from
// the second-order residual of the initial state, as a solve without the first phase would.
SolveResult solve_from_first_order(const EulerProblem& problem, const SolverOptions& options,
                                   std::vector<Conserved>& U, RankDomain* dom) {
  double reference = 0.0;
  {
    EulerProblem second = problem;
    std::vector<Conserved> R(U.size());
    ResidualWorkspace ws;
    evaluate_at_own_lift(second, options.forces, U, R, ws, dom);
    reference = global_norm(*problem.geometry, R, dom);
  }
  const std::vector<Conserved> initial = U;
  SolveResult first;
  {
    EulerProblem first_order = problem;
    first_order.disc.order = 1;
    NewtonKrylov nk(first_order, options, dom);
    first = nk.run(U, 0, 0.0);
  }
  if (!first.converged && !first.diverged) {
    const std::string outcome = "NOT converged: ";
    first.message = first.message.starts_with(outcome)
                        ? outcome + "first-order start: " + first.message.substr(outcome.size())
                        : "first-order start: " + first.message;
    return first;
  }
  // A first-order solve that cannot be kept physical leaves no start worth having: the second
  // order then starts from the initial state, with what is left of the iteration limit.
  if (first.diverged) U = initial;
  SolveResult result;
  {
    NewtonKrylov nk(problem, options, dom);
    result = nk.run(U, first.iterations, reference);
  }
  for (IterationRecord& h : result.history) h.time_s += first.time_s;
  result.history.insert(result.history.begin(), first.history.begin(), first.history.end());
  result.first_order_iterations = first.iterations;
  result.time_s += first.time_s;
  if (first.diverged) result.message += fmt::format(" (the first-order start diverged: {})", first.message);
  return result;
}

}  // namespace

void set_vortex_lift(EulerProblem& p, double cl) {
  for (auto& bc : p.boundary)
    if (bc.kind == BcKind::farfield && bc.vortex_correction) bc.vortex_cl = cl;
}

bool has_vortex_correction(const EulerProblem& p) {
  return std::any_of(p.boundary.begin(), p.boundary.end(),
                     [](const BoundaryCondition& bc) { return bc.kind == BcKind::farfield && bc.vortex_correction; });
}

Forces evaluate_at_own_lift(EulerProblem& p, const ForceReference& ref, std::span<const Conserved> U,
                            std::span<Conserved> R, ResidualWorkspace& ws, RankDomain* domain) {
  compute_residual(p, U, R, ws);
  const Forces forces = global_forces(p, ws, ref, domain);
  if (has_vortex_correction(p)) {
    set_vortex_lift(p, forces.cl);
    compute_residual(p, U, R, ws);
  }
  return forces;
}

namespace {

SolveResult solve_here(const EulerProblem& problem, const SolverOptions& options, std::vector<Conserved>& U,
                       RankDomain* dom) {
  if (options.first_order_start && problem.disc.order >= 2) return solve_from_first_order(problem, options, U, dom);
  NewtonKrylov nk(problem, options, dom);
  return nk.run(U, 0, 0.0);
}

// Every rank holds the whole problem and U; each solves its part of the partitioned mesh, and
// the converged owned states are gathered back into U on every rank.
SolveResult solve_on_ranks(const EulerProblem& problem, const SolverOptions& options, std::vector<Conserved>& U) {
  const FvGeometry& g = *problem.geometry;
  const CellPartition part = partition_cells(g, world_size());
  RankDomain dom(build_subdomain(g, part.part, world_rank()), part);
  const Subdomain& sub = dom.sub();
  const EulerProblem local = localize_problem(problem, sub);
  std::vector<Conserved> Ul(static_cast<std::size_t>(sub.geometry.num_cells()));
  for (Index c = 0; c < sub.geometry.num_cells(); ++c) Ul[c] = U[sub.global_cell[c]];
  SolveResult r = solve_here(local, options, Ul, &dom);
  dom.gather(Ul, U);
  r.ranks.ranks = dom.size();
  r.ranks.edge_cut = part.edge_cut;
  r.ranks.imbalance = part.imbalance;
  r.ranks.halo_cells_max = static_cast<Index>(-dom.min(-static_cast<double>(sub.num_halo())));
  r.ranks.communication_s = -dom.min(-dom.communication_s());
  return r;
}

}  // namespace

SolveResult solve_newton_krylov(const EulerProblem& problem, const SolverOptions& options, std::vector<Conserved>& U) {
  if (!(options.max_update_fraction > 0.0))
    throw InputError("solver options", "max_update_fraction must be positive");
  if (world_size() > 1) return solve_on_ranks(problem, options, U);
  return solve_here(problem, options, U, nullptr);
}

}  // namespace hymesh
