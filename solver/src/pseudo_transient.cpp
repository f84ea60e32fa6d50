#include "hymesh/pseudo_transient.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hymesh/error.hpp"

namespace hymesh {

void validate(const PseudoTransientOptions& o) {
  const auto fail = [](const char* what) { throw InputError("pseudo-time options", what); };
  if (!(o.cfl_min > 0.0)) fail("cfl_min must be positive");
  if (!(o.cfl_initial >= o.cfl_min && o.cfl_initial <= o.cfl_max)) fail("cfl_initial must lie in [cfl_min, cfl_max]");
  if (!(o.target > 0.0 && o.target < 1.0)) fail("target must lie in (0, 1)");
  if (!(o.growth_max > 1.0)) fail("growth_max must exceed 1");
  if (!(o.cut > 0.0 && o.cut < 1.0)) fail("cut must lie in (0, 1)");
  if (!(o.reject_growth >= 1.0)) fail("reject_growth must be at least 1");
}

PseudoTransientController::PseudoTransientController(const PseudoTransientOptions& options)
    : o_(options), cfl_(options.cfl_initial) {
  validate(o_);
}

bool PseudoTransientController::acceptable(double r_old, double r_new, double mismatch) const {
  if (!std::isfinite(r_new) || !std::isfinite(mismatch)) return false;
  return mismatch <= 1.0 || r_new <= o_.reject_growth * r_old;
}

bool PseudoTransientController::update(double mismatch, double linear_excess, bool accepted) {
  if (!accepted && cfl_ <= o_.cfl_min) return false;
  double factor = o_.growth_max;
  if (!(mismatch < std::numeric_limits<double>::infinity()))
    factor = o_.cut;
  else if (mismatch > 0.0)
    factor = std::clamp(std::sqrt(o_.target / mismatch), o_.cut, o_.growth_max);
  if (linear_excess > 1.0) factor = std::min(factor, std::max(o_.cut, 1.0 / std::sqrt(linear_excess)));
  cfl_ = std::clamp(cfl_ * factor, o_.cfl_min, o_.cfl_max);
  return true;
}

}  // namespace hymesh
