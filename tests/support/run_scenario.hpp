#pragma once
// Runs a scenario file of the repository with overrides, as `monovbi run --set ...` does.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/run/simulation.hpp"

namespace monovbi::testing {

inline std::string scenario_path(const std::string& name) {
  return std::string(MONOVBI_SOURCE_DIR) + "/scenarios/" + name;
}

inline RunResult run_scenario(const std::string& name, const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  const Simulation simulation(load_scenario(scenario_path(name), overrides));
  return simulation.run();
}

/// A history column restricted to t ≤ t_max.
inline std::vector<double> column_until(const History& h, const std::string& name, double t_max) {
  const std::size_t j = h.column(name);
  std::vector<double> values;
  for (const auto& row : h.rows)
    if (row[0] <= t_max + 1e-12) values.push_back(row[j]);
  return values;
}

inline double max_abs(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

/// ‖a − b‖₂ / ‖b‖₂ over equal-length samples: the normalised RMS difference.
inline double normalised_rms(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0.0, ref = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff += (a[i] - b[i]) * (a[i] - b[i]);
    ref += b[i] * b[i];
  }
  return std::sqrt(diff / ref);
}

/// The five integrators, as a GoogleTest parameter generator, and short test names for them.
inline auto all_integrators() {
  return ::testing::Values("newmark-staggered", "newmark", "generalized-alpha", "ida", "arkode");
}
inline std::string integrator_test_name(const ::testing::TestParamInfo<std::string>& info) {
  if (info.param == "newmark-staggered") return "staggered";
  if (info.param == "generalized-alpha") return "alpha";
  return info.param;
}

}  // namespace monovbi::testing
