// Forward sensitivities on the main job against central finite differences of reruns
// (docs/theory.md §7): the Jiao-Xin train on the reduced bridge, its first 3 s (every car
// on the viaduct by then), with respect to the bridge's damping ratio, the bogies' mass and the
// girder's E (which changes the reduced basis). IDAS at rtol 1e-6; the reruns by IDA at 1e-9.
// Every column's derivative and every peak's within 1e-3 of the scale of its unit plus the
// differences' own bound, as in tests/test_sensitivities.cpp.

#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/run/sensitivities.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/sensitivity_agreement.hpp"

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
  for (const std::string& key : keys) EXPECT_GE(testing::expect_sensitivities_agree(forward, differences, key), 20) << key;
}

}  // namespace
}  // namespace monovbi
