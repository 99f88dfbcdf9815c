// `monovbi run --error-estimate` (docs/output.md, "Error estimate"): the extrapolation
// formulas on sequences with known limits, the reruns' settings, and the estimates against
// true errors (a tight IDA run) on the Yang & Yau beam and a damped Jiao-Xin run.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/validate/error_estimate.hpp"
#include "app/output/output.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

TEST(ErrorEstimate, StepRichardsonRecoversAKnownLimitAndOrder) {
  // P(h) = P∞ + C h^p at h = 1, 1/2, 1/4 (ms): the observed order and the limit are exact.
  const double limit = 2.4, c = 0.01;
  for (double p : {1.0, 2.0, 3.0}) {
    const std::vector<double> peaks{limit + c, limit + c * std::pow(0.5, p), limit + c * std::pow(0.25, p)};
    const PeakErrorEstimate e = estimate_step_error(peaks, 2);
    ASSERT_TRUE(e.order);
    EXPECT_NEAR(*e.order, p, 1e-9);
    EXPECT_EQ(e.order_source, "observed");
    EXPECT_NEAR(e.extrapolated, limit, 1e-12);
    EXPECT_NEAR(e.estimate, c, 1e-12);
  }
  // Two runs: the formal order is assumed, exact when it is the true one.
  const PeakErrorEstimate two = estimate_step_error({limit + c, limit + c / 4}, 2);
  EXPECT_NEAR(two.estimate, c, 1e-12);
  EXPECT_EQ(two.order_source, "formal");
  // Differences of opposite sign: no observable order, the formal one is used.
  const PeakErrorEstimate mixed = estimate_step_error({limit + c, limit - c / 8, limit + c / 64}, 2);
  EXPECT_EQ(mixed.order_source, "formal");
  // Peaks that do not change: no order, no error.
  const PeakErrorEstimate flat = estimate_step_error({limit, limit, limit}, 2);
  EXPECT_FALSE(flat.order);
  EXPECT_EQ(flat.estimate, 0.0);
}

TEST(ErrorEstimate, ToleranceRefinementAssumesOrObservesProportionality) {
  const double limit = 0.15, c = 1e-3;  // P(rtol) = P∞ + c·(rtol/1e-4)^k
  const PeakErrorEstimate two = estimate_tolerance_error({limit + c, limit + c / 10});
  EXPECT_NEAR(two.estimate, c, 1e-15);
  for (double k : {1.0, 1.5}) {
    const std::vector<double> peaks{limit + c, limit + c * std::pow(0.1, k), limit + c * std::pow(0.01, k)};
    const PeakErrorEstimate e = estimate_tolerance_error(peaks);
    ASSERT_TRUE(e.order && e.ratio);
    EXPECT_NEAR(*e.ratio, std::pow(10.0, k), 1e-6);
    EXPECT_NEAR(*e.order, k, 1e-9);
    EXPECT_NEAR(e.estimate, c, 1e-12);
  }
}

TEST(ErrorEstimate, PlanHalvesTheStepReallyTakenAndTightensEveryTolerance) {
  IntegratorOptions newmark;
  newmark.name = "newmark";
  newmark.dt = 3e-4;  // shortened to 2.5e-4 by a 1 ms output interval
  const RefinementPlan step = plan_refinement(newmark, 3, 1e-3);
  ASSERT_EQ(step.runs.size(), 3u);
  EXPECT_EQ(step.refinement, Refinement::step);
  EXPECT_DOUBLE_EQ(step.runs[0].dt, 2.5e-4);
  EXPECT_DOUBLE_EQ(step.runs[1].dt, 1.25e-4);
  EXPECT_DOUBLE_EQ(step.runs[2].dt, 6.25e-5);
  EXPECT_FALSE(step.coupling_rerun);

  IntegratorOptions ida;
  ida.name = "ida";
  const RefinementPlan tolerance = plan_refinement(ida, 2, 1e-3);
  EXPECT_EQ(tolerance.refinement, Refinement::tolerance);
  EXPECT_DOUBLE_EQ(tolerance.runs[1].rtol, ida.rtol / 10);
  EXPECT_DOUBLE_EQ(tolerance.runs[1].atol, ida.atol / 10);
  EXPECT_DOUBLE_EQ(tolerance.runs[1].atol_velocity, ida.atol_velocity / 10);

  IntegratorOptions staggered;
  staggered.name = "newmark-staggered";
  const RefinementPlan coupling = plan_refinement(staggered, 2, 1e-3);
  ASSERT_TRUE(coupling.coupling_rerun);
  EXPECT_DOUBLE_EQ(coupling.coupling_rerun->coupling_tolerance, staggered.coupling_tolerance / 100);
  EXPECT_DOUBLE_EQ(coupling.coupling_rerun->dt, coupling.runs[0].dt);
  EXPECT_THROW((void)plan_refinement(newmark, 4, 1e-3), std::invalid_argument);
}

struct TrueErrorCase {
  std::string scenario;
  std::vector<std::string> sets;
  std::string bridge_probe;  // peak deflection here, and car1's peak acceleration
};

/// The base run's estimated and true errors (against IDA at rtol 1e-9) of the peak
/// deflection and car acceleration.
std::vector<std::pair<double, double>> estimated_and_true(const TrueErrorCase& c, const std::string& solver,
                                                          const std::string& setting, int runs) {
  auto load = [&](std::vector<std::string> sets) {
    sets.insert(sets.end(), c.sets.begin(), c.sets.end());
    std::vector<Override> overrides;
    for (const auto& s : sets) overrides.push_back(parse_override(s));
    return load_scenario(testing::scenario_path(c.scenario), overrides);
  };
  static std::map<std::string, nlohmann::ordered_json> references;  // one converged run per case
  if (!references.count(c.scenario)) {
    const Simulation reference(load({"solver.name=\"ida\"", "solver.rtol=1e-9"}));
    references[c.scenario] = make_summary(reference, reference.run());
  }
  const auto& converged = references[c.scenario];
  const Simulation simulation(load({"solver.name=\"" + solver + "\"", setting}));
  const auto summary = make_summary(simulation, simulation.run());
  const auto estimate = estimate_errors(simulation, summary, runs, nullptr, /*reduction_share=*/false);
  std::vector<std::pair<double, double>> out;
  for (const auto& [group, probe, key] :
       {std::tuple{"bridge", c.bridge_probe, "uz_max"}, std::tuple{"vehicles", std::string("car1"), "az_max"}}) {
    const double truth = summary[group][probe][key].get<double>() - converged[group][probe][key].get<double>();
    out.emplace_back(estimate[group][probe][key]["estimate"].get<double>(), truth);
  }
  return out;
}

void expect_within_factor(const std::vector<std::pair<double, double>>& pairs, double factor) {
  for (const auto& [estimate, truth] : pairs) {
    ASSERT_NE(truth, 0.0);
    const double ratio = estimate / truth;
    EXPECT_GE(ratio, 1 / factor) << "estimate " << estimate << ", true error " << truth;
    EXPECT_LE(ratio, factor) << "estimate " << estimate << ", true error " << truth;
  }
}

const TrueErrorCase kYangYau{"yang-yau.toml", {}, "span1.mid"};
// Damped (2 % Rayleigh), reduced bridge, irregular track; the first 3 s.
const TrueErrorCase kJiaoxin{"jiaoxin.toml", {"output.duration=3.0"}, "span1.mid"};

// Acceptance: newmark at Δt = 1, 0.5, 0.25 ms (one run, two reruns): within a factor 2.
TEST(ErrorEstimate, NewmarkRichardsonWithinFactorTwoOnYangYau) {
  expect_within_factor(estimated_and_true(kYangYau, "newmark", "solver.dt=1e-3", 3), 2.0);
}

TEST(ErrorEstimate, NewmarkRichardsonWithinFactorTwoOnDampedJiaoxin) {
  expect_within_factor(estimated_and_true(kJiaoxin, "newmark", "solver.dt=1e-3", 3), 2.0);
}

// Acceptance: the adaptive integrators at rtol 1e-4, one rerun at rtol 1e-5: within a factor 3.
// IDA's car acceleration on the Jiao-Xin run is the documented exception (docs/output.md):
// its error there does not shrink with the tolerance.
TEST(ErrorEstimate, AdaptiveToleranceEstimateWithinFactorThree) {
  expect_within_factor(estimated_and_true(kYangYau, "ida", "solver.rtol=1e-4", 2), 3.0);
  expect_within_factor(estimated_and_true(kYangYau, "arkode", "solver.rtol=1e-4", 2), 3.0);
  expect_within_factor(estimated_and_true(kJiaoxin, "arkode", "solver.rtol=1e-4", 2), 3.0);
  expect_within_factor({estimated_and_true(kJiaoxin, "ida", "solver.rtol=1e-4", 2).front()}, 3.0);
}

// On a reduced bridge the estimate adds the reduction's share: each peak's difference from
// the same run (same integrator and step) on the finite-element bridge, reported apart; on
// the finite-element bridge there is none.
TEST(ErrorEstimate, ReductionShareIsTheDifferenceFromTheFiniteElementBridge) {
  const auto load = [](const std::string& reduction) {
    std::vector<Override> overrides;
    for (const char* set : {"vehicle.cars=1", "output.duration=1.5", "solver.dt=2e-3"})
      overrides.push_back(parse_override(set));
    overrides.push_back(parse_override("bridge.reduction=" + reduction));
    return load_scenario(testing::scenario_path("jiaoxin.toml"), overrides);
  };
  const Simulation reduced(load("\"modal\"")), full(load("\"none\""));
  const auto summary = make_summary(reduced, reduced.run()), reference = make_summary(full, full.run());
  const auto estimate = estimate_errors(reduced, summary, 2, nullptr);
  ASSERT_TRUE(estimate.contains("reduction"));
  const auto& share = estimate["reduction"];
  EXPECT_EQ(share["modes_up_to_hz"].get<double>(), reduced.scenario().reduction->modes_up_to);
  int compared = 0;
  for (const char* group : {"bridge", "vehicles"})
    for (const auto& [probe, keys] : summary[group].items())
      for (const auto& [key, value] : keys.items()) {
        const double fe = reference[group][probe][key].get<double>();
        EXPECT_NEAR(share[group][probe][key]["estimate"].get<double>(), value.get<double>() - fe,
                    1e-12 * std::abs(fe)) << probe << " " << key;
        ++compared;
      }
  EXPECT_GT(compared, 20);
  // The reduction's share is not the time step's: the two differ on the girder's peaks.
  EXPECT_NE(share["bridge"]["span1.mid"]["az_max"]["estimate"], estimate["bridge"]["span1.mid"]["az_max"]["estimate"]);
  EXPECT_FALSE(estimate_errors(full, reference, 2, nullptr).contains("reduction"));
}

using Outcome = testing::CliOutcome;

Outcome monovbi_estimate(const std::string& arguments) { return testing::run_cli(arguments, testing::process_dir("estimate")); }

// The command line and the scenario key: summary.json gets error_estimate, stdout its table;
// the staggered scheme also its coupling tolerance's effect; bad values are bad input.
TEST(ErrorEstimateCommand, SummaryTableAndBadValues) {
  const std::string scenario = testing::scenario_path("yang-yau.toml");
  const auto out = testing::absent_path("estimate", "out");
  const Outcome run = monovbi_estimate(fmt::format("run {} --error-estimate=3 --out {}", scenario, out.string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("error estimate (Richardson extrapolation in the step, runs at 0.0005 s, 0.00025 s, "
                         "0.000125 s)"), std::string::npos) << run.out;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  const auto& e = summary.at("error_estimate");
  EXPECT_EQ(e.at("refinement"), "step");
  ASSERT_EQ(e.at("runs").size(), 3u);
  EXPECT_DOUBLE_EQ(e.at("runs")[2].at("dt_s").get<double>(), 1.25e-4);
  const auto& uz = e.at("bridge").at("span1.mid").at("uz_max");
  EXPECT_DOUBLE_EQ(uz.at("peaks")[0].get<double>(), summary.at("bridge").at("span1.mid").at("uz_max").get<double>());
  EXPECT_TRUE(e.at("coupling").at("bridge").at("span1.mid").at("uz_max").contains("effect"));
  EXPECT_DOUBLE_EQ(e.at("coupling").at("coupling_tolerance")[1].get<double>(), 1e-6);

  const Outcome keyed = monovbi_estimate(fmt::format("run {} --solver ida --set solver.error_estimate=true --out {}", scenario,
                                            out.string()));
  ASSERT_EQ(keyed.exit_code, 0) << keyed.err;
  const auto tolerance = nlohmann::json::parse(std::ifstream(out / "summary.json")).at("error_estimate");
  EXPECT_EQ(tolerance.at("refinement"), "tolerance");
  EXPECT_DOUBLE_EQ(tolerance.at("runs")[1].at("rtol").get<double>(), 1e-5);

  std::filesystem::remove_all(out);
  const Outcome four = monovbi_estimate(fmt::format("run {} --error-estimate=4 --out {}", scenario, out.string()));
  EXPECT_EQ(four.exit_code, 2);
  const Outcome word = monovbi_estimate(fmt::format("run {} --set solver.error_estimate=yes --out {}", scenario, out.string()));
  EXPECT_EQ(word.exit_code, 2);
  EXPECT_NE(word.err.find("solver.error_estimate"), std::string::npos) << word.err;
  EXPECT_EQ(testing::line_count(word.err), 1) << word.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace monovbi
