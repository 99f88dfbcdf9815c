// Identification from a synthetic record of the main job (docs/validation.md, "Calibration
// against a synthetic record"): the Jiao-Xin train at 50 km/h by IDA, with the bridge's
// damping ratio 40 % above the scenario's, the girder's E 25 % below and the bogies 30 %
// heavier; six accelerometers (span 2's mid-span, cars 1 and 2, vertical and lateral) with
// white noise at 5 % of each channel's RMS. The fit starts from the scenario's values and must
// return each within two of its standard errors and within 5 %.

#include <cmath>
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

TEST(CalibrationRuns, MainJobRecoversDampingStiffnessAndBogieMass) {
  const std::string scenario = testing::scenario_path("jiaoxin.toml");
  const std::vector<std::string> keys{"bridge.damping.ratio", "bridge.section.E", "vehicle.parameters.bogie_mass"};
  const std::vector<double> truth{0.028, 2.5875e10, 5200.0};
  const std::vector<std::string> channels{"span2.mid.az", "span2.mid.ay", "car1.az", "car1.ay", "car2.az", "car2.ay"};
  std::vector<Override> overrides{parse_override("solver.name=\"ida\"")};

  std::vector<Override> true_model = overrides;
  for (std::size_t i = 0; i < keys.size(); ++i) true_model.push_back({keys[i], fmt::format("{:.17g}", truth[i])});
  const RunResult run = Simulation(load_scenario(scenario, true_model)).run();
  const auto record = testing::write_synthetic_record(
      run.history, channels, 0.05, 20261224, 1000.0, testing::process_dir("calibration_runs") / "main_job_record.csv");

  CalibrationOptions options;
  options.scenario = scenario;
  options.measured = record;
  options.overrides = overrides;
  options.keys = keys;
  const CalibrationResult result = calibrate(options, nullptr);
  ASSERT_TRUE(result.identifiable);
  EXPECT_TRUE(result.inseparable.empty());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const FittedParameter& p = result.parameters[i];
    EXPECT_NE(p.parameter.nominal, truth[i]);  // the fit was not handed the answer
    EXPECT_LE(std::abs(p.value - truth[i]), 2 * p.standard_error) << keys[i] << " = " << p.value;
    EXPECT_LE(std::abs(p.value - truth[i]), 0.05 * truth[i]) << keys[i];
  }
  EXPECT_LT(result.misfit_after, 0.06);  // the noise, 5 % of the RMS, is what is left
}

}  // namespace
}  // namespace monovbi
