#pragma once
// Forward sensitivities against central differences of reruns (docs/theory.md §7), the check
// that tests/test_sensitivities.cpp and tests/slow/test_sensitivity_runs.cpp share.

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "app/run/sensitivities.hpp"

namespace monovbi::testing {

/// Every history column's derivative with respect to `key`, and every peak's, agree within
/// 1e-3 of the largest derivative of that unit (histories and peaks apart) plus the finite
/// differences' own bound: the two errors add. A unit's scale and not a column's own: a
/// motion that is zero by the physics (the beam's sway under a vertical load, a car not yet
/// on the bridge) carries only round-off or the reruns' solver noise, which no relative test
/// of its own could judge. A peak read at another time in the two studies' runs (two samples
/// nearly tie, as a force whose static part dominates does at t = 0) is another quantity and
/// is skipped. Returns how many peaks were compared.
inline int expect_sensitivities_agree(const SensitivityStudy& forward, const SensitivityStudy& differences,
                                      const std::string& key) {
  const History &f = forward.table, &d = differences.table;
  EXPECT_EQ(f.columns, d.columns);
  EXPECT_EQ(f.rows.size(), d.rows.size());
  if (f.columns != d.columns || f.rows.size() != d.rows.size()) return 0;
  const auto& peaks = differences.summary["parameters"][key]["peaks"];
  const auto& forward_peaks = forward.summary["parameters"][key]["peaks"];
  const std::string suffix = sensitivity_column("", key).substr(3);  // ":d(KEY)"
  const auto column_of = [&](const std::string& name) { return name.substr(2, name.size() - suffix.size() - 3); };
  std::map<std::string, double> history_scale, peak_scale;
  for (std::size_t k = 1; k < d.columns.size(); ++k) {
    if (!d.columns[k].ends_with(suffix)) continue;
    for (const auto& row : d.rows) history_scale[d.units[k]] = std::max(history_scale[d.units[k]], std::abs(row[k]));
    peak_scale[d.units[k]] =
        std::max(peak_scale[d.units[k]], std::abs(peaks[column_of(d.columns[k])]["derivative"].get<double>()));
  }
  int compared = 0;
  for (std::size_t k = 1; k < d.columns.size(); ++k) {
    const std::string& name = d.columns[k];
    if (!name.ends_with(suffix)) continue;
    const std::string column = column_of(name);
    double worst = 0.0;
    for (std::size_t row = 0; row < d.rows.size(); ++row) worst = std::max(worst, std::abs(f.rows[row][k] - d.rows[row][k]));
    EXPECT_LE(worst, 1e-3 * history_scale[d.units[k]] + peaks[column]["history_error"].get<double>())
        << name << ": scale " << history_scale[d.units[k]];
    if (forward_peaks[column]["time"] != peaks[column]["time"]) continue;
    const double peak = peaks[column]["derivative"].get<double>();
    EXPECT_NEAR(forward_peaks[column]["derivative"].get<double>(), peak,
                1e-3 * peak_scale[d.units[k]] + peaks[column]["derivative_error"].get<double>())
        << column << " / " << key;
    ++compared;
  }
  return compared;
}

}  // namespace monovbi::testing
