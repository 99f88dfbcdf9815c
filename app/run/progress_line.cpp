#include "app/run/progress_line.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ostream.h>

namespace monovbi {
namespace {

double seconds_between(ProgressLine::Clock::time_point a, ProgressLine::Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string readable_time(double seconds) {
  if (seconds < 60.0) return fmt::format("{:.0f} s", std::ceil(seconds));
  const auto whole = static_cast<long>(std::ceil(seconds));
  if (whole < 3600) return fmt::format("{}:{:02} min", whole / 60, whole % 60);
  return fmt::format("{}:{:02}:{:02} h", whole / 3600, whole / 60 % 60, whole % 60);
}

}  // namespace

ProgressLine::ProgressLine(std::ostream& out, double duration, bool terminal, double quiet_seconds,
                           double interval_seconds)
    : out_(out), duration_(duration), enabled_(terminal && duration > 0.0), quiet_seconds_(quiet_seconds),
      interval_seconds_(interval_seconds), start_(Clock::now()) {}

bool ProgressLine::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void ProgressLine::update(double t) {
  if (!enabled_) return;
  const Clock::time_point now = Clock::now();
  const double elapsed = seconds_between(start_, now);
  if (elapsed < quiet_seconds_ || (printed_ && seconds_between(last_print_, now) < interval_seconds_)) return;
  const double done = std::clamp(t / duration_, 0.0, 1.0);
  // The rate so far, for the simulated time left: the set-up before the first step is in it.
  const std::string eta = done > 0.0 ? readable_time(elapsed * (1.0 - done) / done) : "…";
  fmt::print(out_, "\r\033[Kt = {:.3f} / {:.3f} s simulated ({:.0f} %), ETA {}", t, duration_, 100.0 * done, eta);
  out_.flush();
  last_print_ = now;
  printed_ = true;
}

void ProgressLine::finish() {
  if (printed_) {
    fmt::print(out_, "\r\033[K");
    out_.flush();
  }
  printed_ = false;
  enabled_ = false;
}

}  // namespace monovbi
