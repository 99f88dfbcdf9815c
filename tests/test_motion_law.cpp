// The train's motion law: stations, speeds and accelerations of its three kinds, the inverse
// (when a station is reached), the breakpoints where a(t) jumps, and what it refuses.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "model/vehicle/motion_law.hpp"

namespace monovbi {
namespace {

// A constant law gives v·t to the last bit (the constant-speed runs depend on it) and reaches
// a station s at s/v exactly.
TEST(MotionLaw, ConstantIsExactlyVelocityTimesTime) {
  const MotionLaw law = MotionLaw::constant(13.0 + 8.0 / 9.0);
  for (double t : {0.0, 1e-3, 0.1234567, 7.0, 123.456}) {
    EXPECT_EQ(law.station(t), (13.0 + 8.0 / 9.0) * t);
    EXPECT_EQ(law.speed(t), 13.0 + 8.0 / 9.0);
    EXPECT_EQ(law.acceleration(t), 0.0);
  }
  for (double s : {0.0, 1.0, 20.0, 79.25}) EXPECT_EQ(*law.time_at(s), s / (13.0 + 8.0 / 9.0));
  EXPECT_TRUE(law.is_constant());
  EXPECT_TRUE(law.breakpoints(0.0, 100.0).empty());
}

// Braking from 20 m/s at −2 m/s² from station −10 m: stops at t = 10 s, 100 m further on,
// and stands there.
TEST(MotionLaw, UniformBrakingStopsAndStands) {
  const MotionLaw law = MotionLaw::uniform(20.0, -2.0, 0.0, -10.0);
  EXPECT_DOUBLE_EQ(law.station(0.0), -10.0);
  EXPECT_DOUBLE_EQ(law.station(4.0), -10.0 + 20.0 * 4.0 - 16.0);
  EXPECT_DOUBLE_EQ(law.speed(4.0), 12.0);
  EXPECT_EQ(law.acceleration(4.0), -2.0);
  EXPECT_DOUBLE_EQ(law.station(10.0), 90.0);
  EXPECT_DOUBLE_EQ(law.station(25.0), 90.0);
  EXPECT_EQ(law.speed(25.0), 0.0);
  EXPECT_EQ(law.acceleration(25.0), 0.0);
  EXPECT_EQ(law.breakpoints(0.0, 30.0), std::vector<double>{10.0});
  EXPECT_TRUE(law.breakpoints(10.0, 30.0).empty());  // open interval
  EXPECT_DOUBLE_EQ(*law.time_at(90.0), 10.0);
  EXPECT_FALSE(law.time_at(90.5).has_value());  // never reached
  EXPECT_FALSE(law.time_at(-11.0).has_value());  // behind the start
  EXPECT_DOUBLE_EQ(law.max_speed(), 20.0);
  EXPECT_DOUBLE_EQ(law.max_abs_acceleration(), 2.0);
  EXPECT_FALSE(law.is_constant());
}

// A finite jerk J ramps a over τ = |a|/J at each end: continuous a, the stop τ later than at
// an infinite jerk and v₀τ/2 further on (the speed is the step law's smoothed by a box of
// width τ), and no jump for a fixed-step scheme to split at. A speed change too small to
// reach |a| peaks at √(|Δv| J).
TEST(MotionLaw, UniformWithJerkRampsTheAcceleration) {
  const MotionLaw law = MotionLaw::uniform(20.0, -2.0, 0.0, 0.0, 4.0);  // τ = 0.5 s
  EXPECT_DOUBLE_EQ(law.acceleration(0.0), 0.0);
  EXPECT_DOUBLE_EQ(law.acceleration(0.25), -1.0);
  EXPECT_DOUBLE_EQ(law.acceleration(5.0), -2.0);
  EXPECT_NEAR(law.knots().back().t, 10.5, 1e-12);
  EXPECT_NEAR(law.station(30.0), 20.0 * 0.25 + 100.0, 1e-9);
  EXPECT_EQ(law.speed(30.0), 0.0);
  EXPECT_TRUE(law.jumps(0.0, 30.0).empty());
  EXPECT_EQ(law.breakpoints(0.0, 30.0).size(), 3u);
  for (double t = 0.0; t < 10.4; t += 0.173) EXPECT_NEAR(*law.time_at(law.station(t)), t, 1e-9) << t;
  double worst = 0.0;  // a is continuous across the knots
  for (const MotionLaw::Knot& k : law.knots())
    worst = std::max(worst, std::abs(law.acceleration(k.t) - law.acceleration(std::nextafter(k.t, 0.0))));
  EXPECT_LT(worst, 1e-9);
  const MotionLaw small = MotionLaw::uniform(10.0, -2.0, 9.0, 0.0, 4.0);  // |Δv| = 1 < |a|²/J = 1
  EXPECT_NEAR(small.max_abs_acceleration(), 2.0, 1e-12);
  const MotionLaw smaller = MotionLaw::uniform(10.0, -2.0, 9.75, 0.0, 4.0);
  EXPECT_NEAR(smaller.max_abs_acceleration(), 1.0, 1e-12);
  EXPECT_NEAR(smaller.speed(10.0), 9.75, 1e-12);
  // An infinite jerk: a jumps at the stop.
  EXPECT_EQ(MotionLaw::uniform(20.0, -2.0, 0.0).jumps(0.0, 30.0), std::vector<double>{10.0});
}

// time_at inverts station over the whole motion, starting from rest too.
TEST(MotionLaw, TimeAtInvertsStation) {
  for (const MotionLaw& law : {MotionLaw::uniform(0.0, 1.5, 12.0), MotionLaw::uniform(15.0, -0.8, 5.0, 3.0)})
    for (double t = 0.0; t < 30.0; t += 0.37) {
      const double s = law.station(t);
      ASSERT_TRUE(law.time_at(s).has_value()) << t;
      EXPECT_NEAR(*law.time_at(s), t, 1e-9 * (1 + t)) << law.description();
    }
}

// A table's speeds are joined by straight lines: a is constant between rows and jumps at the
// rows where the slope changes; after the last row the train runs on at its speed.
TEST(MotionLaw, TableInterpolatesSpeedLinearly) {
  const std::vector<double> t{0.0, 2.0, 4.0, 6.0}, v{10.0, 10.0, 6.0, 6.0};
  const MotionLaw law = MotionLaw::table(t, v, 5.0);
  EXPECT_EQ(law.acceleration(1.0), 0.0);
  EXPECT_EQ(law.acceleration(3.0), -2.0);
  EXPECT_DOUBLE_EQ(law.speed(3.0), 8.0);
  EXPECT_DOUBLE_EQ(law.station(2.0), 25.0);
  EXPECT_DOUBLE_EQ(law.station(4.0), 25.0 + 16.0);
  EXPECT_DOUBLE_EQ(law.station(10.0), 41.0 + 6.0 * 6.0);
  EXPECT_DOUBLE_EQ(law.speed(10.0), 6.0);
  EXPECT_EQ(law.breakpoints(0.0, 10.0), (std::vector<double>{2.0, 4.0}));  // 6: the slope stays 0
  EXPECT_DOUBLE_EQ(*law.time_at(34.0), 3.0);
}

// The frozen law stands where the original is, every rate zero.
TEST(MotionLaw, FrozenKeepsTheStationsAndDropsTheRates) {
  const MotionLaw law = MotionLaw::uniform(20.0, -2.0, 0.0).frozen();
  EXPECT_DOUBLE_EQ(law.station(4.0), 64.0);
  EXPECT_EQ(law.speed(4.0), 0.0);
  EXPECT_EQ(law.acceleration(4.0), 0.0);
  EXPECT_TRUE(law.breakpoints(0.0, 30.0).empty());
  EXPECT_FALSE(law.is_constant());
}

TEST(MotionLaw, RefusesWhatCannotMove) {
  EXPECT_THROW(MotionLaw::constant(-1.0), std::invalid_argument);
  EXPECT_THROW(MotionLaw::uniform(10.0, -1.0, 12.0), std::invalid_argument);  // braking up to a higher speed
  EXPECT_THROW(MotionLaw::uniform(10.0, 1.0, 5.0), std::invalid_argument);
  EXPECT_THROW(MotionLaw::uniform(10.0, 0.0, 5.0), std::invalid_argument);
  EXPECT_THROW(MotionLaw::uniform(10.0, -1.0, -2.0), std::invalid_argument);
  const std::vector<double> times{0.0, 1.0, 1.0}, speeds{1.0, 2.0, 3.0}, negative{1.0, -2.0, 3.0};
  EXPECT_THROW(MotionLaw::table(times, speeds), std::invalid_argument);  // time not increasing
  const std::vector<double> good_times{0.0, 1.0, 2.0}, late{0.5, 1.0, 2.0};
  EXPECT_THROW(MotionLaw::table(good_times, negative), std::invalid_argument);
  EXPECT_THROW(MotionLaw::table(late, speeds), std::invalid_argument);  // must start at 0 s
}

}  // namespace
}  // namespace monovbi
