// Published benchmarks through the whole chain (scenario → model → integrator → probes),
// with every integrator at its defaults (docs/validation.md).

#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "validation/closed_forms/fryba.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

using testing::column_until;
using testing::max_abs;
using testing::normalised_rms;
using testing::run_scenario;

using namespace closed_forms::fryba;

// The series reproduces the tabulated DAFs (to their three decimals).
TEST(Fryba, ClosedFormReproducesTabulatedValues) {
  EXPECT_NEAR(fryba_daf(0.1), 1.097, 6e-4);
  EXPECT_NEAR(fryba_daf(0.5), 1.705, 6e-4);
  EXPECT_NEAR(fryba_daf(0.618), 1.732, 6e-4);
  EXPECT_NEAR(fryba_daf(1.0), 1.548, 6e-4);
}

class YangYauWithEveryIntegrator : public ::testing::TestWithParam<std::string> {};

// Yang & Yau (1997): max mid-span deflection 2.408 mm within 1 % and max vehicle
// acceleration 0.148 m/s² within 3 %, while the mass is on the span (t ≤ L/v = 0.9 s).
TEST_P(YangYauWithEveryIntegrator, MatchesPublishedPeaks) {
  const RunResult r = run_scenario("yang-yau.toml", {"solver.name=" + GetParam()});
  const double on_span = 25.0 / (100.0 / 3.6);
  const double deflection = max_abs(column_until(r.history, "span1.mid.uz", on_span));
  const double acceleration = max_abs(column_until(r.history, "car1.az", on_span));
  EXPECT_NEAR(deflection / 2.408e-3, 1.0, 0.01) << GetParam() << ": " << deflection;
  EXPECT_NEAR(acceleration / 0.148, 1.0, 0.03) << GetParam() << ": " << acceleration;
  // The static deflection M g L³/(48 EI) = 2.206 mm bounds the dynamic one from below.
  EXPECT_GT(deflection, 2.206e-3);
}

INSTANTIATE_TEST_SUITE_P(All, YangYauWithEveryIntegrator, testing::all_integrators(), testing::integrator_test_name);

// Frýba at the paper's integrator defaults in the fast suite; every integrator at every α
// is in tests/slow/test_benchmarks.cpp.
TEST(Fryba, NewmarkDynamicAmplificationWithinHalfPercent) {
  const double P = 56407.5, static_deflection = P * L * L * L / (48 * EI);
  const double alpha = 0.618, v = alpha * 2 * f1 * L;
  const RunResult r = run_scenario("fryba.toml", {"solver.name=newmark", fmt::format("vehicle.speed={}", v)});
  const auto uz = column_until(r.history, "span1.mid.uz", L / v);
  EXPECT_NEAR(-*std::min_element(uz.begin(), uz.end()) / static_deflection / fryba_daf(alpha), 1.0, 0.005);
}

// Newmark average acceleration is the trapezoidal rule on the first-order form, so ARKODE
// with the trapezoid table at the same fixed step reproduces it to round-off.
TEST(YangYau, ArkodeTrapezoidEqualsNewmark) {
  const RunResult newmark = run_scenario("yang-yau.toml", {"solver.name=newmark", "solver.dt=1e-4"});
  const RunResult trapezoid = run_scenario(
      "yang-yau.toml", {"solver.name=arkode", "solver.table=trapezoid", "solver.fixed_step=1e-4"});
  for (const char* column : {"span1.mid.uz", "car1.az"}) {
    const auto a = column_until(newmark.history, column, 1e9), b = column_until(trapezoid.history, column, 1e9);
    ASSERT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
    EXPECT_LT(worst / max_abs(a), 1e-9) << column;
  }
}

}  // namespace
}  // namespace monovbi

namespace monovbi {
namespace {

// A car body's displacement relative to the track frame (the paper's VVD): the sprung mass
// crawling (1 m/s) over the Yang & Yau span sits, at mid-span, on the static deflection
// M g L³/(48 EI) = 2.206 mm, its spring carrying the same load as on a rigid track.
TEST(VehicleDisplacements, CrawlingSprungMassFollowsTheStaticDeflection) {
  const RunResult r = run_scenario("yang-yau.toml", {"vehicle.speed_kmh=3.6", "output.duration=12.5"});
  const History& h = r.history;
  const auto& last = h.rows.back();
  ASSERT_NEAR(last[0], 12.5, 1e-9);
  EXPECT_NEAR(last[h.column("car1.uz")] / -2.206e-3, 1.0, 0.005);
  EXPECT_NEAR(last[h.column("car1.uz")], last[h.column("span1.mid.uz")], 0.005 * 2.206e-3);
  EXPECT_EQ(max_abs(column_until(h, "car1.roll", 12.5)), 0.0);  // a point mass has no roll
}

}  // namespace
}  // namespace monovbi
