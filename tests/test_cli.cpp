// The monovbi command as a user meets it: --help on every subcommand, the output contract
// on success, exit code 2 with a one-line error and nothing written on bad input, exit
// code 3 naming time and flag on a solver failure.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli.hpp"
#include "tests/support/tyre_extremes.hpp"

namespace {

namespace fs = std::filesystem;

using monovbi::testing::CliOutcome;
using monovbi::testing::line_count;

CliOutcome monovbi(const std::string& arguments) { return monovbi::testing::run_cli(arguments); }

const std::string kScenario = std::string(MONOVBI_SOURCE_DIR) + "/scenarios/yang-yau.toml";

/// A folder for a run's output, not there yet.
fs::path output_dir(const std::string& name) { return monovbi::testing::absent_path("cli_out", name); }

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "run ", "modes "}) {
    const CliOutcome o = monovbi(std::string(sub) + "--help");
    EXPECT_EQ(o.exit_code, 0) << sub;
    EXPECT_NE(o.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, RunWritesTheOutputContract) {
  const fs::path out = output_dir("run");
  const CliOutcome o = monovbi("run " + kScenario + " --solver newmark --set solver.dt=5e-4 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  std::ifstream history(out / "history.csv");
  std::string header;
  std::getline(history, header);
  EXPECT_EQ(header, "t,span1.mid.uz,span1.mid.uy,span1.mid.az,span1.mid.ay,car1.az,car1.ay,car1.uz,car1.uy,car1.roll");
  std::ifstream summary_file(out / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  for (const char* key : {"uz_max", "uy_max", "az_max", "ay_max"}) EXPECT_TRUE(summary["bridge"]["span1.mid"].contains(key));
  EXPECT_TRUE(summary["vehicles"]["car1"].contains("az_max"));
  EXPECT_EQ(summary["solver"]["name"], "newmark");
  EXPECT_GT(summary["solver"]["steps"].get<long>(), 0);
  EXPECT_NE(o.out.find("span1.mid"), std::string::npos);
  fs::remove_all(out);
}

TEST(Cli, BadInputExitsWithTwoAndWritesNothing) {
  const fs::path out = output_dir("bad");
  for (const std::string& defect : {std::string("--set vehicle.mass=-1"), std::string("--set vehicle.colour=red"),
                                    std::string("--solver rk4"), std::string("--set bridge.spans=[0.0]")}) {
    const CliOutcome o = monovbi("run " + kScenario + " " + defect + " --out " + out.string());
    EXPECT_EQ(o.exit_code, 2) << defect;
    EXPECT_EQ(line_count(o.err), 1) << o.err;
    EXPECT_NE(o.err.find(kScenario), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(out)) << defect;
  }
  const CliOutcome missing = monovbi("run /nonexistent/scenario.toml --out " + out.string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/scenario.toml"), std::string::npos);
  EXPECT_EQ(monovbi("run").exit_code, 2);  // a missing argument is bad input too
}

// The reduced bridge's keys: one line naming the key, exit 2, nothing written.
TEST(Cli, BadReductionInputIsRefused) {
  const fs::path out = output_dir("bad-reduction");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--set bridge.reduction=spectral", "bridge.reduction"},
      {"--set bridge.reduction=modal --set bridge.modes_up_to=0", "bridge.modes_up_to"},
      {"--set bridge.reduction=modal --set bridge.modes_up_to=-5", "bridge.modes_up_to"},
      {"--set bridge.reduction=modal --set bridge.modes_up_to=1", "bridge.modes_up_to = 1: no mode at or below 1 Hz"},
      {"--set bridge.modes_up_to=inf", "bridge.modes_up_to"},
      {"--set bridge.reduction=modal --set bridge.correction_points=-1", "bridge.correction_points"},
      {"--set bridge.reduction=modal --set bridge.rigid=true", "bridge.reduction"},
      {"--set bridge.reduction=modal --set bridge.correction_points=50 --set 'bridge.spans=[25.0, 25.0, 25.0, 25.0, "
       "25.0, 25.0, 25.0]'",
       "1050 correction vectors"},
      {"--set bridge.spans_modelled=some", "bridge.spans_modelled"},
      {"--set bridge.spans_beyond_reach=-1", "bridge.spans_beyond_reach"},
      {"--set bridge.spans_beyond_reach=1.5", "bridge.spans_beyond_reach"},
      {"--set output.bridge_forces=1", "output.bridge_forces"}};
  for (const auto& [defect, key] : cases) {
    const CliOutcome o = monovbi("run " + kScenario + " " + defect + " --out " + out.string());
    EXPECT_EQ(o.exit_code, 2) << defect;
    EXPECT_EQ(line_count(o.err), 1) << o.err;
    EXPECT_NE(o.err.find(key), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(out)) << defect;
  }
}

TEST(Cli, SolverFailureExitsWithThreeNamingTimeAndFlag) {
  const fs::path out = output_dir("fail");
  const CliOutcome o = monovbi("run " + kScenario + " --solver ida --set solver.max_steps=3 --out " + out.string());
  EXPECT_EQ(o.exit_code, 3) << o.err;
  EXPECT_NE(o.err.find("t = "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("IDA_"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

// The curved viaduct on piers: observation points add their columns after the mid-spans,
// and `modes` classifies pier modes.
TEST(Cli, JiaoxinViaductWritesObservationPointsAndPierModes) {
  const fs::path out = output_dir("jiaoxin");
  const std::string scenario = std::string(MONOVBI_SOURCE_DIR) + "/scenarios/jiaoxin.toml";
  const CliOutcome o = monovbi("run " + scenario + " --set output.duration=0.05 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  std::ifstream history(out / "history.csv");
  std::string header;
  std::getline(history, header);
  EXPECT_NE(header.find("span3.mid.ay,quarter2.uz,quarter2.uy,quarter2.az,quarter2.ay"), std::string::npos) << header;
  const CliOutcome modes = monovbi("modes " + scenario + " --count 12 --out " + out.string());
  ASSERT_EQ(modes.exit_code, 0) << modes.err;
  EXPECT_NE(modes.out.find("pier"), std::string::npos);
  fs::remove_all(out);
}

// The lowest radial tyre force on stdout is the lowest of tyres.csv's radial columns, not a
// braking or cornering force (signed, and lower on a braking car on the R = 150 m curve).
TEST(Cli, LowestTyreForceIsARadialOne) {
  const fs::path out = output_dir("braking-tyres");
  const CliOutcome o = monovbi("run " + std::string(MONOVBI_SOURCE_DIR) + "/scenarios/jiaoxin-braking.toml"
                            " --set vehicle.cars=2 --set vehicle.motion.start_station=-12.0 --set output.duration=0.05"
                            " --set irregularity.vertical=none --set irregularity.lateral=none --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto extremes = monovbi::testing::tyre_extremes(out / "tyres.csv");
  ASSERT_LT(extremes.at("longitudinal").min, 0.0);
  const std::string expected = fmt::format("lowest radial tyre force {:.1f} kN ({})", extremes.at("radial").min / 1e3,
                                           extremes.at("radial").lowest);
  EXPECT_NE(o.out.find(expected), std::string::npos) << expected << "\n" << o.out;
  fs::remove_all(out);
}

/// The line of `text` that starts with `start`, or "".
std::string line_starting(const std::string& text, const std::string& start) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.starts_with(start)) return line;
  return "";
}

// One car on the viaduct for 0.3 s, coarsely sampled: these tests check the tables, not the physics.
const std::string kShortViaductRun = "run " + std::string(MONOVBI_SOURCE_DIR) + "/scenarios/jiaoxin.toml"
                                     " --set vehicle.cars=1 --set output.duration=0.3 --set output.rate=100.0";

// Each column title of the vehicle table stands apart, right-aligned over its values.
TEST(Cli, VehicleTableHeadersStandApart) {
  const fs::path out = output_dir("vehicle-table");
  const CliOutcome o = monovbi(kShortViaductRun + " --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::string header = line_starting(o.out, "vehicle "), car = line_starting(o.out, "car1 ");
  for (const char* title : {" az_max (m/s2)", " ay_max (m/s2)", " uz_max (mm)", " uy_max (mm)", " roll_max (mrad)"})
    EXPECT_NE(header.find(title), std::string::npos) << title << " in\n" << header;
  EXPECT_EQ(header.size(), car.size()) << header << "\n" << car;  // the last column's right edge
  fs::remove_all(out);
}

// --amplification prints its factors on stdout, as summary.json holds them.
TEST(Cli, AmplificationPrintsItsTable) {
  const fs::path out = output_dir("amplification");
  const CliOutcome o = monovbi(kShortViaductRun + " --amplification --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  ASSERT_TRUE(summary.contains("dynamic_amplification"));
  EXPECT_NE(o.out.find("dynamic amplification"), std::string::npos) << o.out;
  for (const auto& [effect, values] : summary["dynamic_amplification"].items()) {
    const std::string line = line_starting(o.out, effect + " ");
    EXPECT_NE(line.find(fmt::format(" {:.6g} ", values["run"].get<double>())), std::string::npos) << effect << ": " << line;
    const std::string factor = values["factor"].is_null() ? "-" : fmt::format("{:.5g}", values["factor"].get<double>());
    EXPECT_TRUE(line.ends_with(" " + factor)) << effect << ": " << line;
  }
  fs::remove_all(out);
}

TEST(Cli, ModesPrintsClassifiedFrequencies) {
  const fs::path out = output_dir("modes");
  const CliOutcome o = monovbi("modes " + kScenario + " --count 6 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("vertical"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "modes.csv"));
  EXPECT_TRUE(fs::exists(out / "mode_shapes.csv"));
  fs::remove_all(out);
}

// More modes than the documented limit of 1000 is bad input: exit 2, one line naming the
// limit, nothing written (Yang & Yau's beam at 400 elements has 2 400 unknowns).
TEST(Cli, ModesBeyondTheLimitAreRefused) {
  const fs::path out = output_dir("modes-limit");
  fs::remove_all(out);
  const CliOutcome o = monovbi("modes " + kScenario + " --count 1001 --set bridge.elements_per_span=400 --out " + out.string());
  EXPECT_EQ(o.exit_code, 2) << o.err;
  EXPECT_NE(o.err.find("1001 modes asked for, more than the limit of 1000"), std::string::npos) << o.err;
  EXPECT_EQ(line_count(o.err), 1) << o.err;
  EXPECT_FALSE(fs::exists(out / "modes.csv"));
}

}  // namespace
