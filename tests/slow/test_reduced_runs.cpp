// The reduced bridge against the finite-element bridge on the default scenario: its
// 4-car train with irregularity-2 at seed 1, and with unilateral tyres at 30 km/h.

#include <gtest/gtest.h>

#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

using testing::column_until;
using testing::max_abs;
using testing::run_scenario;

void expect_peaks_agree(std::vector<std::string> sets) {
  sets.push_back("bridge.reduction=\"none\"");
  const RunResult full = run_scenario("jiaoxin.toml", sets);
  sets.back() = "bridge.reduction=\"modal\"";
  const RunResult reduced = run_scenario("jiaoxin.toml", sets);
  const double on_bridge = 1e9;
  for (const char* column : {"span2.mid.az", "span2.mid.ay", "car2.az", "car2.ay", "span2.mid.uz", "span2.mid.uy"}) {
    const double peak_full = max_abs(column_until(full.history, column, on_bridge));
    const double peak_reduced = max_abs(column_until(reduced.history, column, on_bridge));
    EXPECT_NEAR(peak_reduced / peak_full, 1.0, 0.01) << column;
  }
}

TEST(ReducedBridgeRuns, DefaultTrainAgreesWithTheFullModel) {
  expect_peaks_agree({"solver.name=ida", "solver.rtol=1e-5", "solver.at_breakpoints=\"continue\""});
}

TEST(ReducedBridgeRuns, UnilateralTyresAt30KmhAgreeWithTheFullModel) {
  expect_peaks_agree({"vehicle.unilateral_tyres=true", "vehicle.speed_kmh=30", "solver.name=ida", "solver.rtol=1e-5"});
}

}  // namespace
}  // namespace monovbi
