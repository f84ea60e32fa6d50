#include "hymesh/time_left.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "hymesh/error.hpp"

namespace hymesh {

SolveTimeLeft::SolveTimeLeft(double target_drop_orders, int max_iterations, int window)
    : target_(target_drop_orders), max_iterations_(max_iterations), window_(static_cast<std::size_t>(window)) {
  if (!(target_drop_orders > 0.0)) throw InputError("time left", "the drop asked for must be positive");
  if (max_iterations < 1) throw InputError("time left", "the iteration limit must be positive");
  if (window < 2) throw InputError("time left", "the window must hold at least two iterations");
}

std::optional<double> SolveTimeLeft::update(int iteration, double drop_orders, double elapsed_s) {
  recent_.push_back({iteration, drop_orders, elapsed_s});
  if (recent_.size() > window_) recent_.erase(recent_.begin());
  if (recent_.size() < 2) return std::nullopt;
  const Sample& a = recent_.front();
  const Sample& b = recent_.back();
  const int span = b.iteration - a.iteration;
  if (span <= 0) return std::nullopt;
  const double per_iteration_s = std::max(0.0, (b.time - a.time) / span);
  const double bound = std::max(0, max_iterations_ - 1 - iteration);
  const double rate = (b.drop - a.drop) / span;  // orders per iteration
  double iterations_left = bound;
  if (rate > 0.0) iterations_left = std::min(bound, std::max(0.0, (target_ - drop_orders) / rate));
  return iterations_left * per_iteration_s;
}

std::optional<double> items_time_left(std::size_t done, std::size_t total, double elapsed_s, int workers) {
  if (done > total) throw InputError("time left", fmt::format("{} items done of {}", done, total));
  if (workers < 1) throw InputError("time left", "at least one worker");
  if (done == 0) return std::nullopt;
  // The whole work at the rate so far, less the time spent: with several workers the items under
  // way are partly done.
  const double per_item = elapsed_s * workers / static_cast<double>(done);
  return std::max(0.0, per_item * static_cast<double>(total) / workers - elapsed_s);
}

std::string time_left_text(std::optional<double> seconds) {
  if (!seconds) return {};
  const double s = std::max(0.0, *seconds);
  if (s < 90.0) return fmt::format("{:.0f} s left", s);
  if (s < 5400.0) return fmt::format("{:.1f} min left", s / 60.0);
  return fmt::format("{:.1f} h left", s / 3600.0);
}

}  // namespace hymesh
