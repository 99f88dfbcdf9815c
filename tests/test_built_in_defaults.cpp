// The built-in defaults are the shipped ones: a shipped scenario with its [solver] table and
// its reduction keys taken out runs with the same settings as the file, for every vehicle
// type the studies chose a setting for (docs/scenario.md, "Built-in defaults").

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "app/scenario/scenario_table.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

fs::path shipped(const std::string& name) { return fs::path(MONOVBI_SOURCE_DIR) / "scenarios" / name; }

/// The shipped file without [solver] and without bridge.reduction, modes_up_to and correction_points.
Scenario without_solver_and_reduction(const fs::path& file) {
  toml::table root = toml::parse_file(file.string());
  root.erase("solver");
  if (toml::table* bridge = root["bridge"].as_table())
    for (const char* key : {"reduction", "modes_up_to", "correction_points"}) bridge->erase(key);
  return load_scenario(std::move(root), file);
}

void expect_same_settings(const Scenario& file, const Scenario& defaulted) {
  EXPECT_EQ(defaulted.solver.name, file.solver.name);
  EXPECT_EQ(defaulted.solver.dt, file.solver.dt);
  EXPECT_EQ(defaulted.solver.rtol, file.solver.rtol);
  EXPECT_EQ(defaulted.solver.coupling_tolerance, file.solver.coupling_tolerance);
  ASSERT_EQ(defaulted.reduction.has_value(), file.reduction.has_value());
  if (file.reduction) {
    EXPECT_EQ(defaulted.reduction->modes_up_to, file.reduction->modes_up_to);
    EXPECT_EQ(defaulted.reduction->correction_points, file.reduction->correction_points);
  }
}

/// The shipped file, and the same without its solver and reduction keys, run with `name`, `dt`
/// and (cutoff > 0) a reduction to `cutoff` Hz with `points` correction stations.
void expect_defaults(const std::string& scenario, const std::string& name, double dt, double cutoff = 0.0,
                     int points = 0) {
  const Scenario defaulted = without_solver_and_reduction(shipped(scenario));
  if (scenario != "fryba.toml") expect_same_settings(load_scenario(shipped(scenario)), defaulted);
  EXPECT_EQ(defaulted.solver.name, name);
  EXPECT_EQ(defaulted.solver.dt, dt);
  ASSERT_EQ(defaulted.reduction.has_value(), cutoff > 0.0);
  if (cutoff > 0.0) {
    EXPECT_EQ(defaulted.reduction->modes_up_to, cutoff);
    EXPECT_EQ(defaulted.reduction->correction_points, points);
  }
}

TEST(BuiltInDefaults, TheTrainWithoutSolverOrReductionRunsAsTheShippedJiaoxinScenario) {
  expect_defaults("jiaoxin.toml", "newmark-staggered", 1e-3, 200.0, 1);
}

TEST(BuiltInDefaults, TheSprungMassWithoutSolverRunsAsTheShippedYangYauScenario) {
  expect_defaults("yang-yau.toml", "newmark-staggered", 5e-4);
}

// fryba.toml writes out ida, its validation's choice: no study chose a default for a moving force.
TEST(BuiltInDefaults, AMovingForceWithoutSolverRunsNewmarkOnTheFiniteElementBridge) {
  expect_defaults("fryba.toml", "newmark", 1e-4);
}

TEST(BuiltInDefaults, KeysGivenWinOverTheDefaults) {
  const fs::path file = shipped("jiaoxin.toml");
  const Scenario finite_elements = load_scenario(file, {{"bridge.reduction", "\"none\""}});
  EXPECT_FALSE(finite_elements.reduction.has_value());
  const Scenario ida = load_scenario(file, {{"solver.name", "\"ida\""}});
  EXPECT_EQ(ida.solver.name, "ida");
  EXPECT_EQ(ida.solver.dt, 1e-3);  // the file's, unused by ida
  const Scenario sprung = load_scenario(shipped("yang-yau.toml"), {{"bridge.reduction", "\"modal\""}});
  ASSERT_TRUE(sprung.reduction.has_value());
  EXPECT_EQ(sprung.reduction->modes_up_to, 200.0);
}

TEST(BuiltInDefaults, ARigidTrackIsNeverReduced) {
  const Scenario rigid = load_scenario(shipped("jiaoxin.toml"), {{"bridge.reduction", "\"none\""}, {"bridge.rigid", "true"}});
  EXPECT_FALSE(rigid.reduction.has_value());
  toml::table root = toml::parse_file(shipped("jiaoxin.toml").string());
  root["bridge"].as_table()->erase("reduction");
  root["bridge"].as_table()->insert_or_assign("rigid", true);
  const Scenario defaulted = load_scenario(std::move(root), shipped("jiaoxin.toml"));
  EXPECT_FALSE(defaulted.reduction.has_value());
}

}  // namespace
}  // namespace monovbi
