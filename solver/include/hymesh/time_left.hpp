#pragma once
// Estimates of the time a long run has left, for its progress lines.
//
// A steady solve: the residual's drop (orders below the first iteration's) is extrapolated
// linearly from its rate of fall over the last few iterations to the drop asked for, at the
// recent time per iteration, and bounded by the iteration limit. Newton-Krylov's fall steepens
// as it converges, so the estimate errs long near the end; a residual that is not falling gives
// the limit's bound. Work of like items (an adaptation loop's cycles, a polar's angles): the
// whole work at the mean rate of the items done over the workers, less the time spent.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace hymesh {

class SolveTimeLeft {
 public:
  // InputError for a non-positive target or iteration limit.
  SolveTimeLeft(double target_drop_orders, int max_iterations, int window = 5);
  // After `iteration` (counted from 0) at `drop_orders`, `elapsed_s` seconds since the start.
  // Seconds left, or none before two iterations have been seen.
  std::optional<double> update(int iteration, double drop_orders, double elapsed_s);

 private:
  struct Sample {
    int iteration;
    double drop, time;
  };
  double target_;
  int max_iterations_;
  std::size_t window_;
  std::vector<Sample> recent_;
};

// The time of all `total` items at the mean rate of the done ones over `workers` running at once,
// less the time spent (for one worker: the items left at the mean time of those done); none
// before the first is done. InputError for done > total or workers < 1.
std::optional<double> items_time_left(std::size_t done, std::size_t total, double elapsed_s, int workers = 1);

// "12 s left", "3.5 min left", "1.2 h left"; empty for none.
std::string time_left_text(std::optional<double> seconds);

}  // namespace hymesh
