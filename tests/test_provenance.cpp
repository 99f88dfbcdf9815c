// What produced a result, and where each command puts it: summary.json's provenance
// (docs/output.md, "Provenance"), `monovbi --version`, and the default output folders,
// one per command, so that no command overwrites another's files.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/output/provenance.hpp"
#include "app/validate/validate.hpp"
#include "tests/support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using namespace monovbi;
namespace support = monovbi::testing;
using support::read_text;

const std::string kYangYau = std::string(MONOVBI_SOURCE_DIR) + "/scenarios/yang-yau.toml";

fs::path fresh_dir(const std::string& name) { return support::fresh_dir("provenance", name); }

/// The command run from the folder `cwd`, as a user runs it from a project folder.
support::CliOutcome monovbi_in(const fs::path& cwd, const std::string& arguments) {
  return support::run_cli(arguments, cwd, cwd);
}

// Coarse steps and output: these tests check the records, not the physics.
const std::string kQuick = "--set solver.dt=1e-3 --set output.rate=250.0";

TEST(Provenance, FnvOfKnownStrings) {
  // The published FNV-1a 64-bit test vectors.
  EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a64_hex("foobar"), "85944171f73967e8");
}

TEST(Provenance, RunRecordsOverridesScenarioHashAndSettings) {
  const fs::path dir = fresh_dir("run");
  const support::CliOutcome o = monovbi_in(dir, "run " + kYangYau + " --solver newmark-staggered " + kQuick +
                                        " --set solver.coupling_tolerance=1e-5 --quiet --out results");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto summary = nlohmann::json::parse(read_text(dir / "results" / "summary.json"));
  ASSERT_TRUE(summary.contains("provenance")) << summary.dump(1);
  const auto& p = summary["provenance"];
  EXPECT_EQ(p["version"], std::string(program_version()));
  EXPECT_EQ(p["commit"], std::string(source_commit()));
  EXPECT_EQ(p["scenario_file"], kYangYau);
  EXPECT_EQ(p["scenario_fnv1a64"], fnv1a64_hex(read_text(kYangYau)));
  EXPECT_EQ(p["overrides"], nlohmann::json({"solver.dt=1e-3", "output.rate=250.0", "solver.coupling_tolerance=1e-5",
                                            "solver.name=\"newmark-staggered\""}));
  EXPECT_EQ(p["solver"]["name"], "newmark-staggered");
  EXPECT_DOUBLE_EQ(p["solver"]["dt_max_s"].get<double>(), 1e-3);
  EXPECT_DOUBLE_EQ(p["solver"]["dt_s"].get<double>(), 1e-3);  // 4 ms between outputs: 4 steps
  EXPECT_DOUBLE_EQ(p["solver"]["coupling_tolerance"].get<double>(), 1e-5);
  EXPECT_FALSE(p["solver"].contains("rtol"));  // a fixed-step scheme has none
  EXPECT_EQ(p["bridge"]["reduction"], "none");
  fs::remove_all(dir);
}

TEST(Provenance, AdaptiveSolverAndReducedBridgeRecordTheirSettings) {
  const fs::path dir = fresh_dir("ida");
  const support::CliOutcome o = monovbi_in(dir, "run " + kYangYau + " --solver ida --set solver.rtol=1e-3 --set output.rate=250.0"
                                    " --set bridge.reduction=modal --quiet --out results");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto p = nlohmann::json::parse(read_text(dir / "results" / "summary.json"))["provenance"];
  EXPECT_DOUBLE_EQ(p["solver"]["rtol"].get<double>(), 1e-3);
  EXPECT_DOUBLE_EQ(p["solver"]["atol_m"].get<double>(), 1e-9);  // follows rtol (docs/scenario.md)
  EXPECT_FALSE(p["solver"].contains("dt_s"));
  EXPECT_EQ(p["bridge"]["reduction"], "modal");
  EXPECT_TRUE(p["bridge"].contains("modes_up_to_hz"));
  EXPECT_TRUE(p["bridge"].contains("correction_points"));
  fs::remove_all(dir);
}

TEST(Provenance, VersionFlagPrintsVersionAndCommit) {
  const fs::path dir = fresh_dir("version");
  const support::CliOutcome o = monovbi_in(dir, "--version");
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.out, version_line() + "\n");
  EXPECT_EQ(o.out.rfind("monovbi " + std::string(program_version()) + " (commit ", 0), 0u) << o.out;
  fs::remove_all(dir);
}

TEST(DefaultOutputFolders, RunModesAndIrregularityEachWriteTheirOwn) {
  const fs::path dir = fresh_dir("defaults");
  const support::CliOutcome run = monovbi_in(dir, "run " + kYangYau + " --solver newmark " + kQuick + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const support::CliOutcome modes = monovbi_in(dir, "modes " + kYangYau + " --count 3");
  ASSERT_EQ(modes.exit_code, 0) << modes.err;
  const support::CliOutcome vehicle = monovbi_in(dir, "modes " + kYangYau + " --vehicle");
  ASSERT_EQ(vehicle.exit_code, 0) << vehicle.err;
  const support::CliOutcome irregularity =
      monovbi_in(dir, "irregularity " + kYangYau + " --set irregularity.vertical=iso-a --no-plot");
  ASSERT_EQ(irregularity.exit_code, 0) << irregularity.err;

  const fs::path results = dir / "out" / "yang-yau";
  EXPECT_TRUE(fs::exists(results / "history.csv"));
  EXPECT_TRUE(fs::exists(results / "summary.json"));
  EXPECT_TRUE(fs::exists(results / "modes" / "modes.csv"));
  EXPECT_TRUE(fs::exists(results / "modes" / "vehicle_modes.csv"));
  EXPECT_TRUE(fs::exists(results / "irregularity" / "profile.csv"));
  // Nothing of one command lies in another's folder.
  for (const char* stray : {"modes.csv", "mode_shapes.csv", "vehicle_modes.csv", "profile.csv", "psd.csv"})
    EXPECT_FALSE(fs::exists(results / stray)) << stray;
  EXPECT_FALSE(fs::exists(results / "modes" / "profile.csv"));
  EXPECT_NE(modes.out.find("out/yang-yau/modes/modes.csv"), std::string::npos) << modes.out;
  fs::remove_all(dir);
}

TEST(DefaultOutputFolders, ValidateWritesAFolderPerFileCompared) {
  ValidateArguments args;
  EXPECT_EQ(default_validation_dir(args), fs::path("out/validate/analytical"));
  args.cases = "validation/cases.toml";
  EXPECT_EQ(default_validation_dir(args), fs::path("out/validate/cases"));
  args = {};
  args.measured = "validation/measured/synthetic-50kmh.csv";
  args.scenario = "scenarios/jiaoxin.toml";
  EXPECT_EQ(default_validation_dir(args), fs::path("out/validate/synthetic-50kmh"));
  args = {};
  args.history = "their/history.csv";
  EXPECT_EQ(default_validation_dir(args), fs::path("out/validate/history"));
}

}  // namespace
