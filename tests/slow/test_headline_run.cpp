// The main job as shipped (scenarios/jiaoxin.toml, its defaults): its four headline peaks
// pinned, so that a change of the physics or of the discrete model cannot pass unnoticed.
//
// The run is deterministic: a change that keeps the model and the scheme moves the peaks at
// round-off (≈ 1e-12 relative between compilers and machines); the defaults' own error
// against the tight-tolerance finite-element reference is at most 0.43 % on every acceleration (docs/validation.md). The
// tolerance, 1e-6 relative, lies between the two: far above round-off, far below the
// integrator's and the reduction's errors, so every change of the physics, the bridge model,
// the irregularity or the default settings fails here.
//
// Changing them on purpose: run `build/monovbi run scenarios/jiaoxin.toml --out out/main`,
// check the new peaks against the reference as docs/benchmarks.md does (they must stay
// within the defaults' documented error), and copy summary.json's `bridge.span2.mid` and the
// largest `vehicles.car{k}` az_max / ay_max here with the commit that changed them.

#include <algorithm>

#include <gtest/gtest.h>

#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

TEST(HeadlineRun, MainJobPeaksArePinned) {
  const RunResult run = testing::run_scenario("jiaoxin.toml", {});
  // Values of 2026-12-22: tyre loads along the curve's normal (commit cd5385c) and the
  // reduced bridge's default cutoff raised from 100 to 200 Hz (the commit after it); within
  // 0.43 % of the converged finite-element reference.
  const double mid_span_vva = 0.4052293411, mid_span_lva = 0.1584812629;  // m/s², span 2
  const double car_vva = 0.1897262042, car_lva = 0.02471237458;          // m/s², worst car
  constexpr double kTolerance = 1e-6;
  EXPECT_NEAR(run.history.max_abs("span2.mid.az") / mid_span_vva, 1.0, kTolerance);
  EXPECT_NEAR(run.history.max_abs("span2.mid.ay") / mid_span_lva, 1.0, kTolerance);
  double vva = 0.0, lva = 0.0;
  for (const char* car : {"car1", "car2", "car3", "car4"}) {
    vva = std::max(vva, run.history.max_abs(std::string(car) + ".az"));
    lva = std::max(lva, run.history.max_abs(std::string(car) + ".ay"));
  }
  EXPECT_NEAR(vva / car_vva, 1.0, kTolerance);
  EXPECT_NEAR(lva / car_lva, 1.0, kTolerance);
}

}  // namespace
}  // namespace monovbi
