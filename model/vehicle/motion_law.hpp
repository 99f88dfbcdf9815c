#pragma once
// How the train moves along the track: the station of its leading contact s(t), its speed
// v(t) and its tangential acceleration a(t) (docs/theory.md §4.3).

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace monovbi {

/// A motion of piecewise-constant jerk: from each knot on, da/dt is constant until the next
/// (zero for a piecewise-constant acceleration); after the last knot the train runs on at
/// its last speed (or stands, at speed 0). The speed is continuous and never negative: the
/// train does not reverse. The knots are the law's breakpoints; a(t) itself jumps at those
/// where the acceleration changes at once (an infinite jerk).
class MotionLaw {
 public:
  /// From time t on: station s (m), speed v (m/s), acceleration a (m/s²), jerk j (m/s³).
  struct Knot {
    double t, s, v, a, j = 0.0;
  };

  /// A train at rest at station 0 for ever.
  MotionLaw();
  /// At `speed` (m/s, ≥ 0) from `start_station` (m) at t = 0.
  static MotionLaw constant(double speed, double start_station = 0.0);
  /// From `speed` at `acceleration` (m/s², < 0 braking) until `target_speed`, then at it
  /// (target 0: a stop, then standing). The acceleration must lead from speed to target.
  /// It is reached and left at `jerk` (m/s³ > 0): a rises from 0 to `acceleration` and
  /// falls back to 0 as the target is reached (not reaching `acceleration` when the speed
  /// change is too small for it); an infinite jerk switches it on and off at once.
  static MotionLaw uniform(double speed, double acceleration, double target_speed, double start_station = 0.0,
                           double jerk = INFINITY);
  /// Speeds (m/s) at times (s, increasing, the first 0) joined by straight lines: a is
  /// constant between the rows; after the last row the train runs on at its speed.
  static MotionLaw table(std::span<const double> times, std::span<const double> speeds, double start_station = 0.0);

  /// The same stations with every rate zero: a train placed where this one is at each time,
  /// standing there (the quasi-static reference's crawl).
  [[nodiscard]] MotionLaw frozen() const;

  [[nodiscard]] double station(double t) const;
  [[nodiscard]] double speed(double t) const;
  [[nodiscard]] double acceleration(double t) const;

  /// The first time ≥ 0 the leading contact reaches station s; none if it never does (it
  /// stops before) or if it starts beyond s.
  [[nodiscard]] std::optional<double> time_at(double s) const;
  /// The knots in (t0, t1) where a(t) or its rate changes, ascending.
  [[nodiscard]] std::vector<double> breakpoints(double t0, double t1) const;
  /// The knots in (t0, t1) where a(t) itself jumps, ascending.
  [[nodiscard]] std::vector<double> jumps(double t0, double t1) const;

  [[nodiscard]] double start_station() const { return knots_.front().s; }
  [[nodiscard]] double initial_speed() const { return frozen_ ? 0.0 : knots_.front().v; }
  [[nodiscard]] double max_speed() const;
  [[nodiscard]] double max_abs_acceleration() const;
  /// Whether a(t) = 0 throughout (and the law is not frozen): a constant speed.
  [[nodiscard]] bool is_constant() const;
  [[nodiscard]] const std::vector<Knot>& knots() const { return knots_; }
  /// "constant 13.889 m/s", "uniform 13.889 m/s at -1 m/s² to 0 m/s", "table of 5 rows".
  [[nodiscard]] std::string description() const;

 private:
  explicit MotionLaw(std::vector<Knot> knots, std::string description);
  [[nodiscard]] const Knot& knot_at(double t) const;

  std::vector<Knot> knots_;
  std::string description_;
  bool frozen_ = false;
};

}  // namespace monovbi
