// Beam joints between spans ([irregularity.joints]): a step and an angular kink at each
// joint, blended over the contact length by a C² quintic, against their closed forms and
// through a run on a rigid track.

#include <cmath>

#include <gtest/gtest.h>

#include "model/track/irregularity.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

/// Three 20 m spans: joints at 20 m and 40 m.
JointSpec three_spans(double step, double kink, double length = 0.3) {
  return {{0.0, 20.0, 40.0, 60.0}, {step, step}, {0.5 * step, 0.5 * step}, {kink, kink}, length};
}

TEST(Joints, StepIsBlendedOverTheContactLength) {
  const double h = 2e-3, l = 0.3;
  const JointProfile vertical(three_spans(h, 0.0, l), ProfileKind::vertical);
  EXPECT_EQ(vertical.at(20.0 - 0.5 * l - 1e-9).value, 0.0);
  EXPECT_NEAR(vertical.at(20.0).value, 0.5 * h, 1e-18);
  EXPECT_NEAR(vertical.at(20.0 + 0.5 * l).value, h, 1e-16);  // t = 1 up to rounding
  EXPECT_NEAR(vertical.at(50.0).value, 2 * h, 1e-18);  // both joints passed
  // The steepest slope of the quintic, 15/8 · h/l, at the joint.
  EXPECT_NEAR(vertical.at(20.0).slope, 1.875 * h / l, 1e-15);
  const JointProfile lateral(three_spans(h, 0.0, l), ProfileKind::lateral);
  EXPECT_NEAR(lateral.at(30.0).value, 0.5 * h, 1e-18);
}

// Slope and curvature are the derivatives of value and slope everywhere, across the blends
// and the joints included, and continuous: the profile is C².
TEST(Joints, ProfileIsTwiceContinuouslyDifferentiable) {
  const JointProfile profile(three_spans(2e-3, 1e-3), ProfileKind::vertical);
  const double d = 1e-6;
  for (double x = 19.5; x <= 20.5; x += 0.0137) {
    const ProfilePoint p = profile.at(x), left = profile.at(x - d), right = profile.at(x + d);
    EXPECT_NEAR((right.value - left.value) / (2 * d), p.slope, 1e-8) << x;
    EXPECT_NEAR((right.slope - left.slope) / (2 * d), p.curvature, 1e-6) << x;
    EXPECT_NEAR(right.curvature, left.curvature, 1e-3) << x;  // no jump: within O(d) of a bounded third derivative
  }
}

// A kink θ at both joints: the middle span's cubic is the hogging camber θL/8 at mid-span,
// and the slope rises by θ across each joint (outside the blend, up to the cubics' change).
TEST(Joints, KinkIsTheSpansCamberBreak) {
  const double theta = 1e-3, L = 20.0, l = 0.3;
  const JointProfile profile(three_spans(0.0, theta, l), ProfileKind::vertical);
  EXPECT_NEAR(profile.at(30.0).value, theta * L / 8, 1e-15);
  EXPECT_NEAR(profile.at(20.0 + 0.5 * l).slope - profile.at(20.0 - 0.5 * l).slope, theta, 2 * theta * l / L);
  EXPECT_NEAR(profile.at(0.0).value, 0.0, 1e-18);
  EXPECT_NEAR(profile.at(60.0).value, 0.0, 1e-18);
  EXPECT_EQ(JointProfile(three_spans(0.0, theta, l), ProfileKind::lateral).at(30.0).value, 0.0);
}

TEST(Joints, BadSpecsAreRefused) {
  JointSpec spec = three_spans(1e-3, 0.0);
  spec.kink.pop_back();
  EXPECT_THROW(spec.validate(), std::invalid_argument);
  EXPECT_THROW(three_spans(1e-3, 0.0, 25.0).validate(), std::invalid_argument);
  EXPECT_THROW(three_spans(1e-3, 0.0, -0.1).validate(), std::invalid_argument);
}

// The sprung mass (5750 kg on 1.595 MN/m, 2.65 Hz) at 100 km/h on a rigid track of two 25 m
// spans with a 2 mm step at the joint: over the 0.3 m blend (10.8 ms, ωτ = 0.18) the mass
// barely moves, so the spring force, m·a, rises by k·h = 3190 N short by O((ωτ)²); and it
// rises smoothly, by at most 15/8 · k·h per blend time.
TEST(Joints, SprungMassFeelsTheStepAsKTimesH) {
  const RunResult run = testing::run_scenario(
      "yang-yau.toml", {"bridge.spans=[25.0, 25.0]", "bridge.rigid=true", "irregularity.joints.vertical_step=0.002",
                        "output.rate=10000", "solver.dt=1e-4", "output.duration=1.0"});
  const double m = 5750.0, k = 1.595e6, h = 2e-3, v = 100.0 / 3.6, l = 0.3;
  const double tau = l / v, omega = std::sqrt(k / m);
  const std::vector<double> t = testing::column_until(run.history, "t", 1e9);
  const std::vector<double> a = testing::column_until(run.history, "car1.az", 1e9);
  const double joint = 25.0 / v;
  double before = 0.0, after = 0.0, largest_change = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (std::abs(t[i] - (joint - 0.5 * tau)) < 5e-5) before = m * a[i];
    if (std::abs(t[i] - (joint + 0.5 * tau)) < 5e-5) after = m * a[i];
    if (i > 0) largest_change = std::max(largest_change, m * std::abs(a[i] - a[i - 1]));
  }
  EXPECT_NEAR(before, 0.0, 1e-6 * k * h);
  EXPECT_NEAR(after - before, k * h, std::pow(omega * tau, 2) * k * h);
  EXPECT_LT(largest_change, 1.875 * k * h * (t[1] - t[0]) / tau * 1.01);
}

}  // namespace
}  // namespace monovbi
