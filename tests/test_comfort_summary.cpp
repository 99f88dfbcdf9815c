// summary.json's "comfort" object (docs/comfort.md): the analysis measures of each car body's
// history columns, null with a note where the record cannot support them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "analysis/comfort.hpp"
#include "app/output/comfort_summary.hpp"
#include "app/output/output.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

using std::numbers::pi;

// 10 s at 1 kHz of a 2 Hz, 0.1 m/s² vertical sine at the CG and an 8 Hz, 0.2 m/s² lateral
// one on floor 1: the Sperling values are the hand calculations of tests/test_analysis.cpp
// (1.7124 vertical, 2.2541 lateral) and a_w = |W(f)|·A/√2 to the filter's start transient.
TEST(ComfortSummary, MeasuresEveryPointOfEveryBody) {
  History h;
  h.columns = {"t", "car1.az", "car1.ay", "car1.floor1.az", "car1.floor1.ay"};
  for (int i = 0; i < 10000; ++i) {
    const double t = i / 1000.0;
    h.rows.push_back({t, 0.1 * std::sin(2 * pi * 2 * t), 0.0, 0.0, 0.2 * std::sin(2 * pi * 8 * t)});
  }
  const auto c = comfort_summary(h, {"car1"}, 1000.0);
  EXPECT_DOUBLE_EQ(c["window_s"][1].get<double>(), 9.999);
  const auto& cg = c["bodies"]["car1"]["cg"];
  EXPECT_NEAR(cg["sperling_vertical"].get<double>(), 1.7124, 1e-4);
  EXPECT_TRUE(cg["sperling_lateral"].is_null());  // an all-zero lateral column: no lateral motion
  EXPECT_TRUE(cg["aw_lateral"].is_null());
  const double wk2 = std::abs(analysis::iso2631_filter(analysis::Iso2631Weighting::Wk, 1000.0).response(2.0));
  EXPECT_NEAR(cg["aw_vertical"].get<double>() / (wk2 * 0.1 / std::sqrt(2.0)), 1.0, 0.02);
  const auto& floor = c["bodies"]["car1"]["floor1"];
  EXPECT_NEAR(floor["sperling_lateral"].get<double>(), 2.2541, 1e-4);
  EXPECT_EQ(c["notes"].size(), 1u);
}

// A sprung mass: 0.9 s (too short for Sperling's 0.5 Hz line), no lateral motion; a moving
// force: no bodies at all. Both summaries still build.
TEST(ComfortSummary, SprungMassAndMovingForceRuns) {
  const Simulation sprung(load_scenario(testing::scenario_path("yang-yau.toml")));
  const RunResult run = sprung.run();
  const auto summary = make_summary(sprung, run);
  const auto& cg = summary["comfort"]["bodies"]["car1"]["cg"];
  EXPECT_TRUE(cg["sperling_vertical"].is_null());
  // a_w against an independent computation from its definition, in the frequency domain:
  // by Parseval, a_w² = Σ_k |W(f_k)|²·|X_k|²/N² over the record's DFT X_k (every line,
  // f_k folded to |f|), with W the standard's analog weighting (Annex A), not the biquads
  // the summary filters with in time. The two differ by (i) the causal filter's start from
  // rest against the DFT's periodic extension of a 0.9 s record (leakage at the record's
  // ends) and (ii) the bilinear transform's gain error, under 0.5 % below 20 Hz at 1 kHz.
  // Measured: 0.9868 (1.3 % low); 5 % keeps (i) and (ii) and fails any wrong weighting, a
  // missing √, or a record taken from the wrong column.
  const std::vector<double> az = testing::column_until(run.history, "car1.az", 1e9);
  const auto n = az.size();
  ASSERT_GT(n, 500u);
  const double rate = 1.0 / (run.history.rows[1][0] - run.history.rows[0][0]);
  double power = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    std::complex<double> x = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      x += az[i] * std::polar(1.0, -2 * pi * static_cast<double>(k * i % n) / static_cast<double>(n));
    const double f = static_cast<double>(std::min(k, n - k)) * rate / static_cast<double>(n);
    power += std::norm(analysis::iso2631_analog_response(analysis::Iso2631Weighting::Wk, f)) * std::norm(x);
  }
  const double aw_by_definition = std::sqrt(power) / static_cast<double>(n);
  EXPECT_GT(aw_by_definition, 1e-3) << "the sprung mass does move";
  EXPECT_NEAR(cg["aw_vertical"].get<double>() / aw_by_definition, 1.0, 0.05)
      << cg["aw_vertical"].get<double>() << " against " << aw_by_definition;
  EXPECT_EQ(summary["units"]["aw_vertical"], "m/s^2");
  EXPECT_EQ(summary["comfort"]["notes"].size(), 2u);
  History none;
  none.columns = {"t"};
  none.rows = {{0.0}, {0.001}};
  EXPECT_TRUE(comfort_summary(none, {}, 1000.0)["bodies"].empty());
}

}  // namespace
}  // namespace monovbi
