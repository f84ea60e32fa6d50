#include "hymesh/cfl_ceiling.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "hymesh/error.hpp"

namespace hymesh {

CflCeiling::CflCeiling(double floor, double top, int stall_iterations)
    : floor_(floor), top_(top), cap_(top), stall_iterations_(stall_iterations) {
  if (!(floor <= top) || stall_iterations < 1)
    throw InputError("solver options",
                     fmt::format("CFL ceiling: need floor <= top and stall iterations >= 1, got floor {}, top {}, {} "
                                 "iterations",
                                 floor, top, stall_iterations));
}

void CflCeiling::reset(double res) {
  cap_ = top_;
  best_ = window_best_ = res;
  stall_ = window_its_ = wait_ = floor_its_ = 0;
  probing_ = creeping_ = false;
}

void CflCeiling::watch_floor() {
  creeping_ = false;
  if (cap_ > floor_ || floor_ >= top_) {
    floor_its_ = 0;
  } else if (floor_its_++ == 0) {
    floor_best_ = best_;
  } else if (floor_its_ >= kFloorWindow) {
    creeping_ = std::log10(floor_best_ / best_) < kFloorRate * floor_its_;
    floor_its_ = 0;
  }
}

double CflCeiling::update(double res, double cfl) {
  step_ceiling(res, cfl);
  watch_floor();
  return cap_;
}

void CflCeiling::step_ceiling(double res, double cfl) {
  if (res < best_) {
    best_ = res;
    stall_ = 0;
  } else if (++stall_ >= stall_iterations_) {
    cap_ = std::max(floor_, 0.5 * std::min(cap_, cfl));
    stall_ = 0;
    if (probing_) fail_probe();
    start_window();
    return;
  }
  if (++window_its_ < kWindow) return;
  // Measured on the best residual, not the last: the end game's residual ripples.
  const double rate = std::log10(window_best_ / best_) / window_its_;
  if (probing_) {
    probing_ = false;
    if (rate <= rate_before_) {
      cap_ = cap_before_;
      fail_probe();
    }
  } else if (wait_ > 0) {
    --wait_;
  } else if (cap_ < top_ && rate < kSlowRate) {
    rate_before_ = rate;
    cap_before_ = cap_;
    cap_ = std::min(top_, 2.0 * cap_);
    probing_ = true;
  }
  start_window();
}

void CflCeiling::start_window() {
  window_best_ = best_;
  window_its_ = 0;
}

void CflCeiling::fail_probe() {
  probing_ = false;
  wait_ = kBackoff;
}

}  // namespace hymesh
