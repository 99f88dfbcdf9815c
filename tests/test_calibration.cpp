// Calibration against a synthetic record (docs/measured.md, "Calibration"): a run with values
// the fit is not given, white noise at 5 % of each channel's RMS, and a fit from the
// scenario's own values that must return them within two of its standard errors and 5 %; a
// fit of two keys that enter only as their product must say that it cannot separate them.

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/calibrate/calibrate.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/synthetic_record.hpp"
#include "tests/support/temp_files.hpp"

namespace monovbi {
namespace {

/// The sprung mass on a coarse damped beam (as in test_sensitivities.cpp), by IDA at a
/// tolerance whose own error is well below the fit's standard errors.
std::vector<Override> fit_overrides() {
  return {parse_override("bridge.elements_per_span=10"), parse_override("bridge.damping.ratio=0.02"),
          parse_override("bridge.section.I_lateral=5.0"), parse_override("output.rate=500.0"),
          parse_override("solver.name=\"ida\""), parse_override("solver.rtol=1e-7")};
}

/// `channels` of a run with `truth` added to the overrides, with white noise (seeded) at
/// `noise` times each channel's RMS, as a measured time history at the output rate.
std::filesystem::path synthetic_record(const std::vector<Override>& truth, const std::vector<std::string>& channels,
                                       double noise, unsigned seed) {
  std::vector<Override> overrides = fit_overrides();
  overrides.insert(overrides.end(), truth.begin(), truth.end());
  const RunResult run = Simulation(load_scenario(testing::scenario_path("yang-yau.toml"), overrides)).run();
  return testing::write_synthetic_record(run.history, channels, noise, seed, 500.0,
                                         testing::process_dir("calibration") / fmt::format("record_{}.csv", seed));
}

CalibrationOptions calibration_options_for(const std::filesystem::path& record, const std::vector<std::string>& keys) {
  CalibrationOptions options;
  options.scenario = testing::scenario_path("yang-yau.toml");
  options.measured = record;
  options.overrides = fit_overrides();
  options.keys = keys;
  return options;
}

TEST(Calibration, RecoversTheValuesOfASyntheticRecord) {
  // E 12 % above the scenario's, the car 8 % lighter: the fit starts from 2.87e9 Pa and 5750 kg.
  const double E = 3.2144e9, mass = 5290.0;
  const auto record = synthetic_record({parse_override(fmt::format("bridge.section.E={}", E)),
                                        parse_override(fmt::format("vehicle.mass={}", mass))},
                                       {"span1.mid.az", "car1.az"}, 0.05, 20261224);
  const CalibrationResult result = calibrate(calibration_options_for(record, {"bridge.section.E", "vehicle.mass"}), nullptr);
  ASSERT_EQ(result.parameters.size(), 2U);
  EXPECT_TRUE(result.identifiable);
  EXPECT_TRUE(result.inseparable.empty());
  const double truth[] = {E, mass};
  for (std::size_t i = 0; i < 2; ++i) {
    const FittedParameter& p = result.parameters[i];
    EXPECT_LE(std::abs(p.value - truth[i]), 2 * p.standard_error) << p.parameter.key << " = " << p.value;
    EXPECT_LE(std::abs(p.value - truth[i]), 0.05 * truth[i]) << p.parameter.key;
    EXPECT_GT(p.standard_error, 0.0);
  }
  // The misfit left is the noise: 5 % of the RMS, relative to the measured RMS (noise included).
  EXPECT_NEAR(result.misfit_after, 0.05 / std::sqrt(1 + 0.05 * 0.05), 0.005);
  EXPECT_GT(result.misfit_before, 2 * result.misfit_after);
  EXPECT_GE(result.model_runs, result.iterations + 1);  // one run per trial, the start's included
}

TEST(Calibration, SaysWhenTwoKeysCannotBeToldApart) {
  // E and I_vertical enter the vertical response only as their product EI.
  const auto record = synthetic_record({parse_override("bridge.section.E=3.0e9")}, {"span1.mid.az", "car1.az"}, 0.05, 7);
  const CalibrationResult result =
      calibrate([&] {
        CalibrationOptions options = calibration_options_for(record, {"bridge.section.E", "bridge.section.I_vertical"});
        options.max_iterations = 3;  // the verdict is the Jacobian's, not the optimum's
        return options;
      }(), nullptr);
  const bool flagged = !result.identifiable || !result.inseparable.empty();
  EXPECT_TRUE(flagged) << "condition number " << result.condition_number;
  std::ostringstream printed;
  print_calibration(printed, result);
  EXPECT_TRUE(printed.str().find("CANNOT BE TOLD APART") != std::string::npos ||
              printed.str().find("NOT IDENTIFIABLE") != std::string::npos)
      << printed.str();
}

TEST(Calibration, WritesACalibratedScenarioThatRunsAsItIs) {
  const auto record = synthetic_record({parse_override("vehicle.mass=5500.0")}, {"car1.az"}, 0.05, 3);
  const CalibrationOptions options = calibration_options_for(record, {"vehicle.mass"});
  const CalibrationResult result = calibrate(options, nullptr);
  const auto dir = testing::fresh_dir("calibration", "written");
  write_calibration(dir, options, result);
  for (const char* file : {"calibration.json", "calibration.csv", "calibrated.toml"})
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  const Scenario calibrated = load_scenario(dir / "calibrated.toml");
  EXPECT_DOUBLE_EQ(calibrated.vehicle.mass, result.parameters[0].value);
  EXPECT_EQ(calibrated.solver.name, "ida");
}

}  // namespace
}  // namespace monovbi
