// Track irregularity in runs: the [irregularity] keys and their errors, determinism for a
// seed, and the sanity check that an irregular track excites more than a smooth one.

#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/support/error_message.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/temp_files.hpp"

namespace monovbi {
namespace {

using testing::column_until;
using testing::max_abs;
using testing::run_scenario;
using testing::scenario_path;

Scenario yang_yau(const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  return load_scenario(scenario_path("yang-yau.toml"), overrides);
}

void expect_error(const std::vector<std::string>& sets, const std::vector<std::string>& fragments) {
  const std::string message =
      testing::error_message<ScenarioError>([&] { const Simulation simulation(yang_yau(sets)); });
  ASSERT_FALSE(message.empty()) << "no error for " << fragments.front();
  testing::expect_one_line_with(message, fragments);
}

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  return testing::write_temp_file("irregularity_scenario", name, text);
}

TEST(IrregularityScenario, BadInputNamesTheKeyOrLine) {
  expect_error({"irregularity.vertical=fra-9"}, {"irregularity.vertical", "fra-9", "unknown spectrum"});
  expect_error({"irregularity.vertical=fra-6", "irregularity.wavelength_min=60.0"}, {"irregularity.wavelength_max"});
  expect_error({"irregularity.vertical=rational", "irregularity.vertical_rational=[1e-6, -0.5, 2.0]"},
               {"irregularity.vertical_rational", "positive"});
  const auto table = write_temp("table.csv", "omega_rad_per_m,psd_m2_per_rad_per_m\n0.1,1e-5\n0.05,1e-6\n1.0,1e-8\n");
  expect_error({"irregularity.vertical=table", "irregularity.vertical_table=" + table.string()},
               {"irregularity.vertical", table.string() + ":3"});
  const auto measured = write_temp("measured.csv", "x,vertical,lateral\n-200,0,0\n0,0.001,0\n-1,0,0\n900,0,0\n");
  expect_error({"irregularity.measured=" + measured.string()}, {"irregularity.measured", measured.string() + ":4"});
  const auto garbage = write_temp("garbage.csv", "x,vertical,lateral\n-200,0,0\n0,abc,0\n");
  expect_error({"irregularity.measured=" + garbage.string()}, {"irregularity.measured", garbage.string() + ":3"});
  std::filesystem::remove(table), std::filesystem::remove(measured), std::filesystem::remove(garbage);
}

// The same seed gives bit-identical histories; another seed a different one.
TEST(IrregularityScenario, SameSeedSameResultDifferentSeedDifferentResult) {
  const std::vector<std::string> base{"solver.name=newmark", "solver.dt=5e-4", "irregularity.vertical=fra-6"};
  auto with_seed = [&](int seed) {
    auto sets = base;
    sets.push_back(fmt::format("irregularity.seed={}", seed));
    return column_until(run_scenario("yang-yau.toml", sets).history, "car1.az", 1e9);
  };
  const auto a = with_seed(7), b = with_seed(7), c = with_seed(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// An irregular track excites the vehicle and the bridge more than a smooth one (a sanity
// check, not a tuned number): the sprung mass's peak acceleration and the mid-span's.
TEST(IrregularityScenario, IrregularTrackExcitesMoreThanSmooth) {
  const RunResult smooth = run_scenario("yang-yau.toml", {"solver.name=newmark"});
  const RunResult rough = run_scenario("yang-yau.toml", {"solver.name=newmark", "irregularity.vertical=fra-6"});
  EXPECT_GT(max_abs(column_until(rough.history, "car1.az", 1e9)), 1.5 * max_abs(column_until(smooth.history, "car1.az", 1e9)));
  EXPECT_GT(max_abs(column_until(rough.history, "span1.mid.az", 1e9)), max_abs(column_until(smooth.history, "span1.mid.az", 1e9)));
}

}  // namespace
}  // namespace monovbi
