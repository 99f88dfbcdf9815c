// Published benchmarks with every integrator at its defaults, the slower part
// (label "slow"): Frýba at four speed parameters, and the integrators' agreement on the
// Yang & Yau deflection history.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "validation/closed_forms/fryba.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

using namespace closed_forms::fryba;
using testing::column_until;
using testing::max_abs;
using testing::normalised_rms;
using testing::run_scenario;

class FrybaWithEveryIntegrator : public ::testing::TestWithParam<std::string> {};

// DAF = max(−uz)/δ_st at mid-span over the crossing, within 0.5 % of the closed form at
// α = 0.1, 0.5, 0.618, 1.0, at the integrator's defaults (20 elements, 2 kHz output).
TEST_P(FrybaWithEveryIntegrator, DynamicAmplificationWithinHalfPercent) {
  const double P = 56407.5, static_deflection = P * L * L * L / (48 * EI);
  for (double alpha : {0.1, 0.5, 0.618, 1.0}) {
    const double v = alpha * 2 * f1 * L;
    const RunResult r = run_scenario("fryba.toml", {"solver.name=" + GetParam(), fmt::format("vehicle.speed={}", v)});
    const auto uz = column_until(r.history, "span1.mid.uz", L / v);
    const double daf = -*std::min_element(uz.begin(), uz.end()) / static_deflection;
    const double expected = fryba_daf(alpha);
    EXPECT_NEAR(daf / expected, 1.0, 0.005) << GetParam() << " α = " << alpha << ": " << daf << " vs " << expected;
  }
}

INSTANTIATE_TEST_SUITE_P(All, FrybaWithEveryIntegrator, testing::all_integrators(), testing::integrator_test_name);

// The five integrators' mid-span deflection histories agree pairwise within 0.5 %
// normalised RMS on the sprung-mass case, over the whole run.
TEST(YangYau, IntegratorsAgreeOnTheDeflectionHistory) {
  std::vector<std::pair<std::string, std::vector<double>>> histories;
  for (const char* name : {"newmark-staggered", "newmark", "generalized-alpha", "ida", "arkode"}) {
    const RunResult r = run_scenario("yang-yau.toml", {std::string("solver.name=") + name});
    histories.emplace_back(name, column_until(r.history, "span1.mid.uz", 1e9));
  }
  for (const auto& [a, ua] : histories)
    for (const auto& [b, ub] : histories) {
      ASSERT_EQ(ua.size(), ub.size());
      EXPECT_LT(normalised_rms(ua, ub), 0.005) << a << " vs " << b;
    }
}

}  // namespace
}  // namespace monovbi
