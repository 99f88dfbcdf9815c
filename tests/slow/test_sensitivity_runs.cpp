// Forward sensitivities on the main job against central finite differences of reruns
// (docs/theory.md §7): the Jiao-Xin train on the reduced bridge, its first 3 s (every car
// on the viaduct by then), with respect to the bridge's damping ratio, the bogies' mass and the
// girder's E (which changes the reduced basis). IDAS at rtol 1e-6; the reruns by IDA at 1e-9.
// Every column's derivative and every peak's within 1e-3 of the scale of its unit plus the
// differences' own bound, as in tests/test_sensitivities.cpp.

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/run/sensitivities.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

SensitivityStudy main_job_study(double rtol, SensitivityMethod method, const std::vector<std::string>& keys) {
  const std::string file = testing::scenario_path("jiaoxin.toml");
  const std::vector<Override> overrides{parse_override("solver.name=\"ida\""),
                                        parse_override(fmt::format("solver.rtol={}", rtol)),
                                        parse_override("output.duration=3.0")};
  const Simulation simulation(load_scenario(file, overrides));
  SensitivityStudy study;
  (void)run_with_sensitivities(simulation, file, overrides, keys, method, false, study);
  return study;
}

TEST(SensitivityRuns, MainJobAgreesWithCentralDifferencesOfReruns) {
  const std::vector<std::string> keys{"bridge.damping.ratio", "vehicle.parameters.bogie_mass", "bridge.section.E"};
  const SensitivityStudy forward = main_job_study(1e-6, SensitivityMethod::forward, keys);
  const SensitivityStudy differences = main_job_study(1e-9, SensitivityMethod::finite_differences, keys);
  const History &f = forward.table, &d = differences.table;
  ASSERT_EQ(f.columns, d.columns);
  ASSERT_EQ(f.rows.size(), d.rows.size());
  for (const std::string& key : keys) {
    const auto& peaks = differences.summary["parameters"][key]["peaks"];
    const auto& forward_peaks = forward.summary["parameters"][key]["peaks"];
    const auto largest = [&](std::size_t k) {
      double value = 0.0;
      for (const auto& row : d.rows) value = std::max(value, std::abs(row[k]));
      return value;
    };
    // Scales per unit, of the histories' derivatives and of the peaks': a car not yet on the
    // bridge has a derivative of zero by the physics, which the reruns' solver noise (their
    // steps change with the bridge) turns into a number no relative test of its own could judge.
    std::map<std::string, double> unit_scale, peak_scale;
    for (std::size_t k = 1; k < d.columns.size(); ++k)
      if (const std::string& name = d.columns[k]; name.ends_with("/d(" + key + ")")) {
        unit_scale[d.units[k]] = std::max(unit_scale[d.units[k]], largest(k));
        const std::string column = name.substr(2, name.find(")/d(") - 2);
        peak_scale[d.units[k]] = std::max(peak_scale[d.units[k]], std::abs(peaks[column]["derivative"].get<double>()));
      }
    int compared = 0;
    for (std::size_t k = 1; k < d.columns.size(); ++k) {
      const std::string& name = d.columns[k];
      if (!name.ends_with("/d(" + key + ")")) continue;
      const std::string column = name.substr(2, name.find(")/d(") - 2);
      const double scale = unit_scale[d.units[k]];
      double worst = 0.0;
      for (std::size_t row = 0; row < d.rows.size(); ++row) worst = std::max(worst, std::abs(f.rows[row][k] - d.rows[row][k]));
      EXPECT_LE(worst, 1e-3 * scale + peaks[column]["history_error"].get<double>()) << name << ": scale " << scale;
      // A peak read at another time in the two studies' runs (two samples nearly tie, as a
      // force whose static part dominates does at t = 0) is another quantity.
      if (forward_peaks[column]["time"] != peaks[column]["time"]) continue;
      const double peak = peaks[column]["derivative"].get<double>();
      EXPECT_NEAR(forward_peaks[column]["derivative"].get<double>(), peak,
                  1e-3 * peak_scale[d.units[k]] + peaks[column]["derivative_error"].get<double>())
          << column << " / " << key;
      ++compared;
    }
    EXPECT_GE(compared, 20) << key;
  }
}

}  // namespace
}  // namespace monovbi
