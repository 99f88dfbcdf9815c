#pragma once
// A one-line progress report for a single run on a terminal: simulated time, share done and
// the time left, rewritten in place. Silent for a short run and off a terminal, so that logs
// and captured stderr stay as they were.

#include <chrono>
#include <ostream>

namespace monovbi {

class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;

  /// `duration`: the simulated end time (s). Nothing is printed unless `terminal`, nor
  /// before `quiet_seconds` of wall time, nor more often than every `interval_seconds`.
  ProgressLine(std::ostream& out, double duration, bool terminal, double quiet_seconds = 3.0,
               double interval_seconds = 0.25);
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { finish(); }

  /// The run has reached simulated time t.
  void update(double t);
  /// Clears the line if one was printed; later updates print nothing.
  void finish();

  /// Whether stderr is a terminal: where ProgressLine is meant to print.
  [[nodiscard]] static bool stderr_is_terminal();

 private:
  std::ostream& out_;
  double duration_;
  bool enabled_;
  double quiet_seconds_, interval_seconds_;
  Clock::time_point start_;
  Clock::time_point last_print_{};
  bool printed_ = false;
};

}  // namespace monovbi
