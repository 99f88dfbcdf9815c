#include "model/vehicle/motion_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace monovbi {

namespace {

void require(bool condition, const std::string& why) {
  if (!condition) throw std::invalid_argument(why);
}

}  // namespace

MotionLaw::MotionLaw() : MotionLaw({{0.0, 0.0, 0.0, 0.0}}, "standing") {}

MotionLaw::MotionLaw(std::vector<Knot> knots, std::string description)
    : knots_(std::move(knots)), description_(std::move(description)) {}

MotionLaw MotionLaw::constant(double speed, double start_station) {
  require(std::isfinite(speed) && speed >= 0.0, fmt::format("speed {} m/s must be zero or positive", speed));
  require(std::isfinite(start_station), "the start station must be finite");
  return MotionLaw({{0.0, start_station, speed, 0.0}}, fmt::format("constant {:g} m/s", speed));
}

namespace {

/// The state `d` after a knot.
MotionLaw::Knot advanced(const MotionLaw::Knot& k, double d) {
  return {k.t + d, k.s + k.v * d + 0.5 * k.a * d * d + k.j * d * d * d / 6, k.v + k.a * d + 0.5 * k.j * d * d,
          k.a + k.j * d, 0.0};
}

}  // namespace

MotionLaw MotionLaw::uniform(double speed, double acceleration, double target_speed, double start_station,
                             double jerk) {
  require(std::isfinite(speed) && speed >= 0.0, fmt::format("speed {} m/s must be zero or positive", speed));
  require(std::isfinite(target_speed) && target_speed >= 0.0,
          fmt::format("target speed {} m/s must be zero or positive", target_speed));
  require(std::isfinite(acceleration) && acceleration != 0.0, "the acceleration must be nonzero");
  require((target_speed - speed) * acceleration > 0.0,
          fmt::format("an acceleration of {} m/s² does not lead from {} m/s to the target {} m/s", acceleration, speed,
                      target_speed));
  require(jerk > 0.0 && !std::isnan(jerk), fmt::format("the jerk {} m/s³ must be positive", jerk));
  const std::string description =
      fmt::format("uniform from {:g} m/s at {:g} m/s² to {:g} m/s", speed, acceleration, target_speed) +
      (std::isinf(jerk) ? "" : fmt::format(", jerk {:g} m/s³", jerk));
  if (std::isinf(jerk)) {
    const double duration = (target_speed - speed) / acceleration;
    const double reached = start_station + (speed + target_speed) / 2 * duration;
    return MotionLaw({{0.0, start_station, speed, acceleration}, {duration, reached, target_speed, 0.0}}, description);
  }
  // a ramps over τ = |a|/J at each end: the ramps change the speed by |a|τ together. A
  // smaller change never reaches |a|: a triangle of peak √(|Δv| J).
  const double change = std::abs(target_speed - speed), sign = acceleration > 0.0 ? 1.0 : -1.0;
  const double peak = std::min(std::abs(acceleration), std::sqrt(change * jerk)), ramp = peak / jerk;
  const double plateau = change / peak - ramp;
  std::vector<Knot> knots{{0.0, start_station, speed, 0.0, sign * jerk}};
  knots.push_back(advanced(knots.back(), ramp));
  if (plateau > 0.0) knots.push_back(advanced(knots.back(), plateau));
  knots.back().j = -sign * jerk;
  Knot end = advanced(knots.back(), ramp);
  end.v = target_speed, end.a = 0.0;  // exactly, whatever the rounding
  knots.push_back(end);
  return MotionLaw(std::move(knots), description);
}

MotionLaw MotionLaw::table(std::span<const double> times, std::span<const double> speeds, double start_station) {
  require(times.size() == speeds.size() && times.size() >= 2, "a speed table needs at least two rows");
  require(times.front() == 0.0, fmt::format("the first time must be 0 s, not {}", times.front()));
  std::vector<Knot> knots;
  double s = start_station;
  for (std::size_t i = 0; i < times.size(); ++i) {
    require(std::isfinite(speeds[i]) && speeds[i] >= 0.0,
            fmt::format("row {}: speed {} m/s must be zero or positive", i + 1, speeds[i]));
    if (i + 1 == times.size()) {
      knots.push_back({times[i], s, speeds[i], 0.0});
      break;
    }
    const double dt = times[i + 1] - times[i];
    require(std::isfinite(dt) && dt > 0.0,
            fmt::format("row {}: time {} s does not increase from {} s", i + 2, times[i + 1], times[i]));
    knots.push_back({times[i], s, speeds[i], (speeds[i + 1] - speeds[i]) / dt});
    s += (speeds[i] + speeds[i + 1]) / 2 * dt;
  }
  return MotionLaw(std::move(knots), fmt::format("table of {} rows", times.size()));
}

MotionLaw MotionLaw::frozen() const {
  MotionLaw law = *this;
  law.frozen_ = true;
  law.description_ = "standing at the stations of " + description_;
  return law;
}

const MotionLaw::Knot& MotionLaw::knot_at(double t) const {
  // The last knot at or before t (the first before the law starts).
  const auto after = std::upper_bound(knots_.begin() + 1, knots_.end(), t, [](double x, const Knot& k) { return x < k.t; });
  return *(after - 1);
}

double MotionLaw::station(double t) const {
  const Knot& k = knot_at(t);
  const double d = t - k.t;
  // Written so that a constant law from station 0 gives v·t to the last bit.
  return k.s + k.v * d + 0.5 * k.a * d * d + k.j * d * d * d / 6;
}

double MotionLaw::speed(double t) const {
  if (frozen_) return 0.0;
  const Knot& k = knot_at(t);
  const double d = t - k.t;
  return k.v + k.a * d + 0.5 * k.j * d * d;
}

double MotionLaw::acceleration(double t) const {
  if (frozen_) return 0.0;
  const Knot& k = knot_at(t);
  return k.a + k.j * (t - k.t);
}

std::optional<double> MotionLaw::time_at(double s) const {
  if (s < knots_.front().s) return std::nullopt;
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    const Knot& k = knots_[i];
    const double span = i + 1 < knots_.size() ? knots_[i + 1].t - k.t : INFINITY;
    const double ahead = s - k.s;  // ≥ 0: the stations never decrease
    double d;
    if (k.j != 0.0) {
      // s is cubic and non-decreasing in the segment: bisection to the last bit.
      const double end = std::isinf(span) ? 0.0 : span;
      if (std::isinf(span) || advanced(k, end).s < s) continue;
      double lo = 0.0, hi = end;
      for (int halving = 0; halving < 200 && lo < hi; ++halving) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (advanced(k, mid).s < s ? lo : hi) = mid;
      }
      return k.t + hi;
    }
    if (k.a == 0.0) {
      if (k.v <= 0.0) continue;
      d = ahead / k.v;
    } else {
      const double discriminant = k.v * k.v + 2 * k.a * ahead;
      if (discriminant < 0.0) continue;  // it stops before
      // The smaller root of a d²/2 + v d − ahead = 0, without cancellation.
      const double root = k.v + std::sqrt(discriminant);
      d = root > 0.0 ? 2 * ahead / root : 0.0;
    }
    if (d <= span) return k.t + d;
  }
  return std::nullopt;
}

std::vector<double> MotionLaw::breakpoints(double t0, double t1) const {
  std::vector<double> times;
  if (frozen_) return times;
  for (std::size_t i = 1; i < knots_.size(); ++i) {
    const Knot &before = knots_[i - 1], &k = knots_[i];
    const bool changes = k.a != before.a + before.j * (k.t - before.t) || k.j != before.j;
    if (k.t > t0 && k.t < t1 && changes) times.push_back(k.t);
  }
  return times;
}

std::vector<double> MotionLaw::jumps(double t0, double t1) const {
  std::vector<double> times;
  if (frozen_) return times;
  for (std::size_t i = 1; i < knots_.size(); ++i) {
    const Knot& before = knots_[i - 1];
    const double arriving = before.a + before.j * (knots_[i].t - before.t);  // a's left limit
    if (knots_[i].t > t0 && knots_[i].t < t1 && std::abs(knots_[i].a - arriving) > 1e-9 * (1.0 + std::abs(arriving)))
      times.push_back(knots_[i].t);
  }
  return times;
}

double MotionLaw::max_speed() const {
  if (frozen_) return 0.0;
  double fastest = 0.0;
  for (const Knot& k : knots_) fastest = std::max(fastest, k.v);  // v is linear between knots
  return fastest;
}

double MotionLaw::max_abs_acceleration() const {
  if (frozen_) return 0.0;
  double largest = 0.0;
  for (const Knot& k : knots_) largest = std::max(largest, std::abs(k.a));  // a is linear between knots
  return largest;
}

bool MotionLaw::is_constant() const { return !frozen_ && max_abs_acceleration() == 0.0; }

std::string MotionLaw::description() const { return description_; }

}  // namespace monovbi
