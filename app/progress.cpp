#include "progress.hpp"

#include <cstdio>
#include <fmt/core.h>
#include <unistd.h>

namespace hymesh::app {

ProgressMode progress_mode(bool quiet) {
  if (quiet) return ProgressMode::quiet;
  return isatty(fileno(stdout)) != 0 ? ProgressMode::terminal : ProgressMode::lines;
}

Progress::Progress(ProgressMode mode, double line_interval_s) : mode_(mode), interval_s_(line_interval_s) {}

Progress::~Progress() { end_open_line(); }

void Progress::end_open_line() {
  if (!open_) return;
  fmt::print("\n");
  std::fflush(stdout);
  open_ = false;
}

void Progress::update(std::string_view text, bool force) {
  if (mode_ == ProgressMode::quiet) return;
  const Clock::time_point now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (mode_ == ProgressMode::terminal) {
    // A tenth of a second between rewrites: faster than that nobody reads it.
    if (shown_ && !force && since < 0.1) return;
    fmt::print("\r{}\x1b[K", text);
    open_ = true;
  } else {
    if (shown_ && !force && since < interval_s_) return;
    fmt::print("{}\n", text);
  }
  std::fflush(stdout);
  shown_ = true;
  last_ = now;
}

void Progress::line(std::string_view text) {
  if (mode_ == ProgressMode::quiet) return;
  end_open_line();
  fmt::print("{}\n", text);
  std::fflush(stdout);
}

}  // namespace hymesh::app
