// Forward sensitivities (IDAS) against central finite differences of whole reruns, on the
// sprung mass crossing a beam (docs/theory.md §7): per parameter, every history column's
// derivative and every peak's, within 1e-3 of its unit's scale plus the finite differences'
// own error bound.

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/run/sensitivities.hpp"
#include "model/bridge/reduced_bridge.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/sensitivity_agreement.hpp"

namespace monovbi {
namespace {

/// The Yang & Yau sprung mass on a coarser, damped beam whose lateral bending differs from its
/// vertical (no repeated frequencies): cheap enough for the fast suite, with every effect a
/// parameter has (the static start, the beam's modes, the contact) in it.
std::vector<Override> sprung_mass_overrides(const std::string& reduction, double rtol) {
  return {parse_override("bridge.elements_per_span=10"),   parse_override("bridge.damping.ratio=0.02"),
          parse_override("bridge.section.I_lateral=5.0"),  parse_override("output.rate=500.0"),
          parse_override("bridge.reduction=\"" + reduction + "\""), parse_override("solver.name=\"ida\""),
          parse_override(fmt::format("solver.rtol={}", rtol))};
}

struct Studies {
  SensitivityStudy forward, differences;
};

/// The same parameters by IDAS (rtol 1e-6) and by finite differences of reruns at rtol 1e-10,
/// whose noise stays below their truncation.
Studies both_ways(const std::string& reduction, const std::vector<std::string>& keys) {
  const std::string file = testing::scenario_path("yang-yau.toml");
  Studies studies;
  for (const auto& [rtol, method, study] :
       {std::tuple{1e-6, SensitivityMethod::forward, &studies.forward},
        std::tuple{1e-10, SensitivityMethod::finite_differences, &studies.differences}}) {
    const std::vector<Override> overrides = sprung_mass_overrides(reduction, rtol);
    const Simulation simulation(load_scenario(file, overrides));
    (void)run_with_sensitivities(simulation, file, overrides, keys, method, false, *study);
  }
  return studies;
}

/// Every column's derivative and every peak's agree (tests/support/sensitivity_agreement.hpp).
void expect_agreement(const Studies& s, const std::string& key) {
  EXPECT_GE(testing::expect_sensitivities_agree(s.forward, s.differences, key), 4)
      << key;  // the beam's deflection and acceleration, the car's
}

class SprungMassSensitivity : public ::testing::TestWithParam<std::string> {};

TEST_P(SprungMassSensitivity, AgreesWithCentralDifferencesOfReruns) {
  const Studies studies = both_ways("none", {GetParam()});
  EXPECT_EQ(studies.forward.model_runs, 1);
  EXPECT_EQ(studies.differences.model_runs, 5);
  expect_agreement(studies, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Parameters, SprungMassSensitivity,
                         ::testing::Values("bridge.section.E", "bridge.section.mass_per_length", "vehicle.stiffness",
                                           "vehicle.mass"),
                         [](const auto& info) {
                           std::string name = info.param.substr(info.param.rfind('.') + 1);
                           std::erase(name, '_');
                           return name;
                         });

// On the reduced bridge the girder's E and mass change the mode shapes: the neighbour keeps
// the reference's coordinates (their signs) and the two models' difference is the derivative
// of the reduced model itself.
TEST(Sensitivities, ReducedBridgeAgreesWithCentralDifferencesOfReruns) {
  const Studies studies = both_ways("modal", {"bridge.section.E", "bridge.section.mass_per_length"});
  expect_agreement(studies, "bridge.section.E");
  expect_agreement(studies, "bridge.section.mass_per_length");
}

// A closed form: the beam's static deflection is ∝ 1/E, so its normalised sensitivity is −1
// once the dynamics are gone, here with the car crawling over the beam at 3 km/h (whose
// dynamic part moves it by 5.5e-5).
TEST(Sensitivities, CrawlingDeflectionScalesAsOneOverE) {
  const std::string file = testing::scenario_path("yang-yau.toml");
  std::vector<Override> overrides = sprung_mass_overrides("none", 1e-6);
  overrides.push_back(parse_override("vehicle.speed_kmh=3.0"));
  overrides.push_back(parse_override("output.rate=20.0"));
  const Simulation simulation(load_scenario(file, overrides));
  SensitivityStudy study;
  (void)run_with_sensitivities(simulation, file, overrides, {"bridge.section.E"}, SensitivityMethod::forward, false,
                               study);
  const double normalised = study.summary["parameters"]["bridge.section.E"]["peaks"]["span1.mid.uz"]["normalised"];
  EXPECT_NEAR(normalised, -1.0, 2e-4);
}

// A key that cannot be differentiated is refused before anything runs, naming file and key.
TEST(Sensitivities, RefusesWhatItCannotDifferentiate) {
  const std::string file = testing::scenario_path("yang-yau.toml");
  const std::vector<Override> overrides = sprung_mass_overrides("none", 1e-6);
  const Simulation simulation(load_scenario(file, overrides));
  const auto refused = [&](const std::vector<std::string>& keys, const std::string& says) {
    SensitivityStudy study;
    try {
      (void)run_with_sensitivities(simulation, file, overrides, keys, SensitivityMethod::forward, false, study);
      ADD_FAILURE() << keys.front() << " was accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  };
  refused({"bridge.spans"}, "not a key a run can be differentiated by");
  refused({"vehicle.parameters.bogie_mass"}, "belongs to a monorail train");
  refused({"bridge.piers.height"}, "does not apply");
  refused({"vehicle.mass", "vehicle.mass"}, "named twice");
  refused({"vehicle.damping"}, "its value is 0");
}

// A neighbour whose reduced basis would not be the same coordinates is refused: the beam's
// vertical and lateral bending modes are one repeated frequency when I_lateral = I_vertical.
TEST(Sensitivities, ReducedBasisThatMixesIsRefused) {
  const std::string file = testing::scenario_path("yang-yau.toml");
  const std::vector<Override> overrides = {parse_override("bridge.reduction=\"modal\""),
                                           parse_override("solver.name=\"ida\"")};
  const Simulation simulation(load_scenario(file, overrides));
  SensitivityStudy study;
  try {
    (void)run_with_sensitivities(simulation, file, overrides, {"bridge.section.E"}, SensitivityMethod::forward, false,
                                 study);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("modes of nearly equal frequency mix"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace monovbi
