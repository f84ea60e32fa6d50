#pragma once
// Progress of a long command on stdout. On a terminal one line is rewritten in place; piped or
// redirected, plain lines at a steady rate, so that a log shows the run's course without one line
// per iteration; with --quiet nothing (errors still go to stderr).
#include <chrono>
#include <string>
#include <string_view>

namespace hymesh::app {

enum class ProgressMode { quiet, lines, terminal };

// quiet when asked, else terminal when stdout is one, else lines.
ProgressMode progress_mode(bool quiet);

class Progress {
 public:
  explicit Progress(ProgressMode mode, double line_interval_s = 2.0);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Where the work is. A terminal shows it over the previous one; a pipe gets it as a line when
  // line_interval_s has passed since the last one, or at once with `force` (a new stage, the
  // first iteration).
  void update(std::string_view text, bool force = false);
  // A line that stays (a summary, the outcome): ends the terminal's updating line first.
  void line(std::string_view text);
  bool quiet() const { return mode_ == ProgressMode::quiet; }

 private:
  using Clock = std::chrono::steady_clock;
  void end_open_line();

  ProgressMode mode_;
  double interval_s_;
  bool open_ = false;  // a terminal line not yet ended by a newline
  bool shown_ = false;
  Clock::time_point last_{};
};

}  // namespace hymesh::app
