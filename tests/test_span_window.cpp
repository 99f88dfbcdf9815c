// The spans a run models (bridge.spans_modelled = "reached"): a long viaduct costs what the
// spans the train reaches cost, and the reached spans' response is that of the whole one.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/output/output.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

using testing::max_abs;

/// The default viaduct at `spans` spans, one car, 0.5 s: the head reaches 6.9 m of span 1,
/// the output point "quarter2" is on span 2.
std::vector<Override> short_run_on(int spans, const std::vector<std::string>& extra) {
  std::string list = "bridge.spans=[20.0";
  for (int i = 1; i < spans; ++i) list += ", 20.0";
  std::vector<Override> overrides{parse_override(list + "]")};
  for (const char* set : {"vehicle.cars=1", "output.duration=0.5", "bridge.reduction=\"none\"",
                          "bridge.damping.frequencies=[6.081, 2.802]", "irregularity.components=2500"})
    overrides.push_back(parse_override(set));
  for (const auto& set : extra) overrides.push_back(parse_override(set));
  return overrides;
}

Simulation simulation_on(int spans, const std::vector<std::string>& extra = {}) {
  return Simulation(load_scenario(testing::scenario_path("jiaoxin.toml"), short_run_on(spans, extra)));
}

TEST(SpanWindow, ModelsTheReachedSpansAndTheBufferBeyond) {
  const Simulation window = simulation_on(20);
  EXPECT_EQ(window.reported_spans(), 2);  // the head on span 1, the output point on span 2
  EXPECT_EQ(window.system().bridge().span_count(), 2 + 6);
  EXPECT_EQ(simulation_on(20, {"bridge.spans_beyond_reach=0"}).system().bridge().span_count(), 2);
  const Simulation all = simulation_on(20, {"bridge.spans_modelled=\"all\""});
  EXPECT_EQ(all.system().bridge().span_count(), 20);
  EXPECT_EQ(all.reported_spans(), 20);
  // A short viaduct is modelled whole, and then every span is reported, reached or not; so
  // is a long one the train crosses far enough (the head at 347 m: span 18).
  EXPECT_EQ(simulation_on(3).system().bridge().span_count(), 3);
  EXPECT_EQ(simulation_on(3).reported_spans(), 3);
  const Simulation crossing = simulation_on(20, {"output.duration=25.0"});
  EXPECT_EQ(crossing.system().bridge().span_count(), 20);
  EXPECT_EQ(crossing.reported_spans(), 20);
  // Nothing else follows the model's length: the run's end and the irregularity's stations.
  EXPECT_EQ(window.duration(), all.duration());
}

// The excitation spreads ahead through the piers at about 170 m/s and comes back from the
// cut's rigid end only after crossing the 6 buffer spans twice (≈ 1.4 s): within 0.5 s the
// reached spans and the car see the whole viaduct's response to the solver's round-off.
// The summary names the window; the history has no column for the buffer spans.
TEST(SpanWindow, ReachedSpansRespondAsOnTheWholeViaduct) {
  const Simulation window = simulation_on(20), all = simulation_on(20, {"bridge.spans_modelled=\"all\""});
  const RunResult a = window.run(), b = all.run();
  for (const char* column : {"span1.mid.az", "span1.mid.ay", "span2.mid.az", "span2.mid.ay", "quarter2.az",
                             "quarter2.ay", "car1.az", "car1.ay", "car1.bogie1.guide_fy"}) {
    const std::vector<double> x = testing::column_until(a.history, column, 1e9);
    const std::vector<double> y = testing::column_until(b.history, column, 1e9);
    ASSERT_EQ(x.size(), y.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(x[i] - y[i]));
    EXPECT_LT(worst, 1e-6 * max_abs(y)) << column;
  }
  EXPECT_THROW((void)a.history.column("span3.mid.az"), std::out_of_range);
  const nlohmann::ordered_json summary = make_summary(window, a);
  EXPECT_EQ(summary["bridge_model"]["spans"], 20);
  EXPECT_EQ(summary["bridge_model"]["spans_modelled"], 8);
  EXPECT_EQ(summary["bridge_model"]["spans_reported"], 2);
  EXPECT_FALSE(summary["bridge"].contains("span3.mid"));
}

// On a rigid track the bridge model is not read: a window changes nothing, bit for bit.
TEST(SpanWindow, ChangesNothingOnARigidTrack) {
  const RunResult a = simulation_on(20, {"bridge.rigid=true"}).run();
  const RunResult b = simulation_on(20, {"bridge.rigid=true", "bridge.spans_modelled=\"all\""}).run();
  for (const char* column : {"car1.az", "car1.ay", "car1.roll"})
    EXPECT_EQ(testing::column_until(a.history, column, 1e9), testing::column_until(b.history, column, 1e9)) << column;
}

}  // namespace
}  // namespace monovbi
