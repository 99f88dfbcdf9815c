// summary.json's "comfort" object (docs/comfort.md): the analysis measures of each car body's
// history columns, null with a note where the record cannot support them.

#include <gtest/gtest.h>

#include <cmath>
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
  const auto summary = make_summary(sprung, sprung.run());
  const auto& cg = summary["comfort"]["bodies"]["car1"]["cg"];
  EXPECT_TRUE(cg["sperling_vertical"].is_null());
  EXPECT_GT(cg["aw_vertical"].get<double>(), 0.0);
  EXPECT_EQ(summary["units"]["aw_vertical"], "m/s^2");
  EXPECT_EQ(summary["comfort"]["notes"].size(), 2u);
  History none;
  none.columns = {"t"};
  none.rows = {{0.0}, {0.001}};
  EXPECT_TRUE(comfort_summary(none, {}, 1000.0)["bodies"].empty());
}

}  // namespace
}  // namespace monovbi
