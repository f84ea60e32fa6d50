#pragma once
// The convergence controller of the Newton-Krylov solver: the CFL number of the pseudo-time
// step, set like a trust region by how well the linear model predicted the step.
//
// Each step solves (D + J) dU = -R (D the pseudo-time diagonal) and takes the part A dU of it
// that keeps every cell physical (A: a fraction per cell, newton_krylov.cpp). The linear model
// predicts the residual after the step, R + J A dU; the mismatch
//
//     m = || R(U + A dU) - R - J A dU || / || R ||
//
// measures how far the nonlinear residual strayed from that prediction. The mismatch of a step
// grows with the square of its length (the model's first neglected term is quadratic), and the
// step's length with the CFL number until it saturates at the Newton step, so one rule serves
// every step:
//
//     CFL <- CFL * clamp(sqrt(target / m), cut, growth_max)
//
// except that a step whose Krylov solve stopped at l times its tolerance (l > 1: the iteration
// limit came first) takes at most the factor 1 / sqrt(l): the linear solver, not the
// nonlinearity, is then what the step length outran, and GMRES on these systems needs more
// iterations the larger the CFL number.
//
// A step is rejected, and redone from the same state at the smaller CFL number, when it
// cannot be made physical (m counts as infinite), or when m > 1 and it raised the residual by
// more than reject_growth: the model failed and the step made things worse. A step that raised
// the residual less is taken: in a start-up transient the residual rises while shocks form and
// move without any step being wrong (the M 3 ramp's residual doubles and halves for a hundred
// iterations while its shock finds its place). The CFL number is clamped to [cfl_min, cfl_max],
// cfl_max effectively infinite. In Newton's method's region of quadratic convergence m falls
// with the residual, the CFL number grows by growth_max per step and the iteration is Newton's
// method. None of the constants depends on the case (tests/solver/test_pseudo_transient.cpp,
// solver/README.md).
namespace hymesh {

struct PseudoTransientOptions {
  double cfl_initial = 10.0;
  double cfl_min = 1e-2;     // a rejected step at this CFL number ends the solve
  double cfl_max = 1e12;     // effectively infinite: Newton's method
  double target = 0.9;       // the mismatch the CFL number is steered to
  double growth_max = 10.0;  // largest factor per step
  double cut = 0.1;          // smallest factor per step
  double reject_growth = 3.0;  // a step with m > 1 is redone when it raised the residual more
};

// Throws InputError naming the option when the options are inconsistent.
void validate(const PseudoTransientOptions& o);

class PseudoTransientController {
 public:
  explicit PseudoTransientController(const PseudoTransientOptions& options);
  double cfl() const { return cfl_; }
  // Whether a step with this mismatch (infinite: not physical), from residual r_old to r_new,
  // is taken.
  bool acceptable(double r_old, double r_new, double mismatch) const;
  // Sets the CFL number of the next step after one with this mismatch, whose linear solve
  // ended at `linear_excess` times its tolerance (<= 1: converged). Returns false when a
  // rejected step was at cfl_min already: the solve cannot go on.
  bool update(double mismatch, double linear_excess, bool accepted);

 private:
  PseudoTransientOptions o_;
  double cfl_;
};

}  // namespace hymesh
