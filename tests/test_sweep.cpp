// monovbi sweep, the fast part: reading and expanding sweep files (grid, paired lists,
// explicit cases, fixed keys), one-line errors for bad input, sweep.csv's columns from a
// summary, the statistics over seeds, and the command's exit codes on a two-case sweep.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/output/provenance.hpp"
#include "app/sweep/sweep.hpp"
#include "app/sweep/sweep_table.hpp"
#include "model/track/csv.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/error_message.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/scenario_text.hpp"
#include "tests/support/tyre_extremes.hpp"

namespace {

namespace fs = std::filesystem;
using namespace monovbi;
namespace support = monovbi::testing;

const std::string kBase = std::string(MONOVBI_SOURCE_DIR) + "/scenarios/yang-yau.toml";

fs::path sweep_scratch(const std::string& name) { return support::fresh_dir("sweep", name); }

/// Removes this process's scratch folders when the tests end.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(support::process_dir("sweep")); }
};
[[maybe_unused]] const ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

/// A sweep file in its own folder, on the Yang & Yau scenario unless `body` names another.
fs::path sweep_file(const std::string& name, const std::string& body) {
  return support::write_text(sweep_scratch(name) / "sweep.toml", support::toml_text::sweep_of(kBase) + body);
}

std::string sweep_error(const fs::path& file) {
  return support::error_message<ScenarioError>([&] { (void)load_sweep(file); });
}

TEST(SweepFile, GridAndPairedListsExpandInFileOrderFirstSlowest) {
  const SweepDefinition s = load_sweep(sweep_file("expand", R"(
[set]
solver.name = "newmark"
[grid]
vehicle.speed_kmh = [50, 100.0, 150.0]
[[paired]]
vehicle.mass = [5750.0, 3000.0]
vehicle.stiffness = [1.595e6, 1e6]
)"));
  EXPECT_EQ(s.keys, (std::vector<std::string>{"vehicle.speed_kmh", "vehicle.mass", "vehicle.stiffness"}));
  ASSERT_EQ(s.cases.size(), 6u);
  EXPECT_EQ(s.cases[0].id, "0000");
  EXPECT_EQ(s.cases[5].id, "0005");
  // Speed slowest, the pair fastest; floats keep their decimal point, integers stay integers.
  EXPECT_EQ(s.cases[0].values, (std::vector<std::string>{"50", "5750.0", "1595000.0"}));
  EXPECT_EQ(s.cases[1].values, (std::vector<std::string>{"50", "3000.0", "1000000.0"}));
  EXPECT_EQ(s.cases[4].values, (std::vector<std::string>{"150.0", "5750.0", "1595000.0"}));
  const auto o = s.overrides(s.cases[3]);
  ASSERT_EQ(o.size(), 4u);
  EXPECT_EQ(o[0].key, "solver.name");
  EXPECT_EQ(o[0].value, "\"newmark\"");
  EXPECT_EQ(o[1].key, "vehicle.speed_kmh");
  EXPECT_EQ(o[1].value, "100.0");
}

TEST(SweepFile, ExplicitCasesAreOneDimensionAndMayLeaveKeysUnset) {
  const SweepDefinition s = load_sweep(sweep_file("cases", R"(
[[case]]
[[case]]
vehicle.mass = 3000.0
"vehicle.stiffness" = 1e6
[[case]]
solver.name = "newmark"
[grid]
irregularity.seed = [1, 2]
)"));
  EXPECT_EQ(s.keys, (std::vector<std::string>{"vehicle.mass", "vehicle.stiffness", "solver.name", "irregularity.seed"}));
  ASSERT_EQ(s.cases.size(), 6u);
  EXPECT_EQ(s.cases[0].values, (std::vector<std::string>{"", "", "", "1"}));
  EXPECT_EQ(s.cases[3].values, (std::vector<std::string>{"3000.0", "1000000.0", "", "2"}));
  EXPECT_EQ(s.cases[5].values, (std::vector<std::string>{"", "", "\"newmark\"", "2"}));
  EXPECT_EQ(s.overrides(s.cases[0]).size(), 1u);  // the seed alone: the base scenario's vehicle
}

TEST(SweepFile, ScenarioPathIsRelativeToTheSweepFile) {
  const fs::path dir = sweep_scratch("relative");
  fs::copy_file(kBase, dir / "base.toml");
  fs::create_directories(dir / "sweeps");
  std::ofstream(dir / "sweeps" / "s.toml") << "scenario = \"../base.toml\"\n[grid]\nvehicle.speed_kmh = [80.0]\n";
  const SweepDefinition s = load_sweep(dir / "sweeps" / "s.toml");
  EXPECT_EQ(fs::canonical(s.scenario), fs::canonical(dir / "base.toml"));
  EXPECT_EQ(s.cases.size(), 1u);
}

TEST(SweepFile, ArraysAndStringsRoundTripAsOverrides) {
  const SweepDefinition s = load_sweep(sweep_file("arrays", R"(
[grid]
bridge.spans = [[25.0], [12.5, 12.5]]
name = ["a \"quoted\" name", "plain"]
)"));
  EXPECT_EQ(s.cases[0].values[0], "[25.0]");
  EXPECT_EQ(s.cases[2].values[0], "[12.5, 12.5]");
  EXPECT_EQ(s.cases[0].values[1], R"("a \"quoted\" name")");
  EXPECT_EQ(display_value(s.cases[0].values[1]), "a \"quoted\" name");
  EXPECT_EQ(display_value("12.5"), "12.5");
}

TEST(SweepFile, BadInputIsOneLineNamingFileLineAndKey) {
  struct Defect {
    std::string body, expected;
  };
  for (const Defect& d : std::vector<Defect>{
           {"[grid]\nvehicle.colour = [\"red\"]\n", "case 0000: " + kBase + " (--set): vehicle.colour = \"red\": unknown key"},
           {"[grid]\n", ":2: grid: empty grid"},
           {"[grid]\nvehicle.speed_kmh = []\n", ":3: grid.vehicle.speed_kmh = []: an empty list"},
           {"[grid]\nvehicle.speed_kmh = 50.0\n", ":3: grid.vehicle.speed_kmh = 50.0: expected a list"},
           {"[[paired]]\nvehicle.mass = [1.0, 2.0]\nvehicle.stiffness = [1e6]\n",
            ":4: paired.vehicle.stiffness: 1 value(s) here, 2 in paired.vehicle.mass (line 3)"},
           {"[set]\nvehicle.mass = 1.0\n[grid]\nvehicle.mass = [2.0]\n",
            ":5: grid.vehicle.mass: key given twice (also in set at line 3)"},
           {"[grid]\nvehicle.mass = [1.0]\n\"vehicle.mass\" = [2.0]\n", ":4: grid.vehicle.mass: key given twice"},
           {"[[case]]\nvehicle.mass = 1.0\n[[case]]\nvehicle.mass = -1.0\n",
            "case 0001: " + kBase + " (--set): vehicle.mass = -1"},
           {"solver = 3\n[grid]\nvehicle.mass = [1.0]\n", ":2: solver: unknown key"},
           {"[grid\n", ":2:6: "},
           {"\n", ":1: grid: nothing to sweep"},
       }) {
    const fs::path file = sweep_file("bad", d.body);
    const std::string error = sweep_error(file);
    EXPECT_NE(error.find(file.string()), std::string::npos) << error;
    EXPECT_NE(error.find(d.expected), std::string::npos) << "expected \"" << d.expected << "\" in: " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  const fs::path missing = sweep_scratch("missing") / "s.toml";
  std::ofstream(missing) << "scenario = \"nowhere.toml\"\n[grid]\nvehicle.mass = [1.0]\n";
  EXPECT_NE(sweep_error(missing).find(":1: scenario = \"nowhere.toml\": no such file"), std::string::npos)
      << sweep_error(missing);
}

TEST(SweepTable, SummaryColumnsCarryTheirUnits) {
  const auto summary = nlohmann::ordered_json::parse(R"({
    "scenario": {"name": "x", "file": "x.toml", "duration_s": 0.9, "output_rate_hz": 1000},
    "bridge": {"span1.mid": {"uz_max": 0.0024, "az_max": 0.3}},
    "vehicles": {"car1": {"az_max": 0.15}},
    "tyres": {"a": {"min_N": 1000.0, "max_N": 5000.0}, "b": {"min_N": 800.0, "max_N": 4000.0},
              "b.lateral": {"min_N": -50.0, "max_N": 40.0}},
    "solver": {"name": "ida", "wall_s": 0.05, "steps": 120, "failures": 0},
    "units": {"uz_max": "m", "az_max": "m/s^2", "wall_s": "s"}})");
  SweepTable table;
  SweepRow row;
  table.add_summary(row, summary);
  EXPECT_EQ(table.metrics.names(), (std::vector<std::string>{"duration_s", "span1.mid.uz_max_m", "span1.mid.az_max_m_s2",
                                                            "car1.az_max_m_s2", "tyres.radial_min_N",
                                                            "tyres.radial_max_N", "tyres.lateral_min_N",
                                                            "tyres.lateral_max_N"}));
  EXPECT_EQ(table.counters.names(), (std::vector<std::string>{"solver.steps", "solver.failures"}));
  EXPECT_EQ(table.timings.names(), (std::vector<std::string>{"timing.solver_wall_s"}));
  EXPECT_EQ(*row.metrics[4], 800.0);
  EXPECT_EQ(*row.metrics[5], 5000.0);
  EXPECT_EQ(*row.metrics[6], -50.0);
  EXPECT_EQ(*row.metrics[7], 40.0);
  EXPECT_EQ(*row.counters[0], 120.0);
}

TEST(SweepTable, CsvQuotesMessagesAndLeavesAbsentValuesEmpty) {
  SweepTable table;
  table.keys = {"vehicle.speed_kmh"};
  table.metrics.index("car1.az_max_m_s2");
  table.timings.index("timing.case_wall_s");
  table.rows.push_back({"0000", {"50"}, kCaseOk, "", {0.25}, {}, {1.5}});
  table.rows.push_back({"0001", {"60"}, kCaseSolverFailure, "solver failure at t = 0.1 s, \"x\"", {}, {}, {2.0}});
  std::ostringstream out;
  write_sweep_csv(out, table);
  EXPECT_EQ(out.str(),
            "case_id,vehicle.speed_kmh,status,car1.az_max_m_s2,message,timing.case_wall_s\n"
            "0000,50,ok,0.25,,1.5\n"
            "0001,60,solver_failure,,\"solver failure at t = 0.1 s, \"\"x\"\"\",2\n");
}

TEST(SeedAggregate, StatisticsAreTheSampleOnes) {
  const Statistics s = statistics({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.standard_deviation, std::sqrt(5.0 / 3.0));  // Σ(x − x̄)² = 5, n − 1 = 3
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_TRUE(std::isnan(statistics({7.0}).standard_deviation));
  // Large, close values: two passes keep the spread exact where Σx² − n x̄² would cancel.
  EXPECT_DOUBLE_EQ(statistics({1e9 + 1.0, 1e9 + 3.0}).standard_deviation, std::sqrt(2.0));
}

TEST(SeedAggregate, GroupsCasesThatDifferOnlyInTheSeed) {
  SweepTable table;
  table.keys = {"vehicle.speed_kmh", kSeedKey};
  table.metrics.index("car1.az_max_m_s2");
  table.metrics.index("tyres.radial_min_N");
  table.rows = {{"0000", {"50", "1"}, kCaseOk, "", {0.1, 900.0}, {}, {}},
                {"0001", {"50", "2"}, kCaseOk, "", {0.3, 700.0}, {}, {}},
                {"0002", {"60", "1"}, kCaseOk, "", {0.5, 600.0}, {}, {}},
                {"0003", {"60", "2"}, kCaseSolverFailure, "failed", {}, {}, {}},
                {"0004", {"50", "3"}, kCaseOk, "", {0.2, 800.0}, {}, {}}};
  const auto groups = aggregate_over_seeds(table);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].keys, (std::vector<std::string>{"50"}));
  EXPECT_EQ(groups[0].ok, 3u);
  EXPECT_EQ(groups[0].failed, 0u);
  EXPECT_DOUBLE_EQ(groups[0].metrics[0].mean, 0.2);
  EXPECT_DOUBLE_EQ(groups[0].metrics[0].standard_deviation, 0.1);
  EXPECT_EQ(groups[0].metrics[1].min, 700.0);
  EXPECT_EQ(groups[1].ok, 1u);
  EXPECT_EQ(groups[1].failed, 1u);
  std::ostringstream out;
  write_aggregate_csv(out, table, groups);
  std::istringstream lines(out.str());
  std::string header, first, second;
  std::getline(lines, header), std::getline(lines, first), std::getline(lines, second);
  EXPECT_EQ(header, "vehicle.speed_kmh,cases_ok,cases_failed,car1.az_max_m_s2.mean,car1.az_max_m_s2.std,"
                    "car1.az_max_m_s2.min,car1.az_max_m_s2.max,tyres.radial_min_N.mean,tyres.radial_min_N.std,"
                    "tyres.radial_min_N.min,tyres.radial_min_N.max");
  EXPECT_EQ(second, "60,1,1,0.5,,0.5,0.5,600,,600,600");  // one value: no standard deviation

  table.keys = {"vehicle.speed_kmh", "solver.name"};
  EXPECT_TRUE(aggregate_over_seeds(table).empty());
}

// ---- the command ---------------------------------------------------------------------

using support::line_count;

/// `monovbi sweep FILE --out OUT FLAGS`, its streams written beside the file.
support::CliOutcome sweep(const fs::path& file, const fs::path& out, const std::string& flags = "") {
  return support::run_cli("sweep " + file.string() + " --out " + out.string() + flags, file.parent_path());
}

// Coarse steps and output: these tests check the command, not the physics.
const char* kTwoQuickCases = R"(
[set]
solver.name = "newmark"
solver.dt = 1e-3
output.rate = 250.0
[grid]
vehicle.speed_kmh = [100.0, 150.0]
)";

TEST(SweepCommand, BadSweepExitsWithTwoAndWritesNothing) {
  const fs::path file = sweep_file("cli_bad", "[grid]\nvehicle.colour = [\"red\"]\n");
  const fs::path out = file.parent_path() / "out";
  const support::CliOutcome o = sweep(file, out);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(line_count(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("vehicle.colour"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(SweepCommand, RunsCasesAndRefusesAnOccupiedFolderWithoutResume) {
  const fs::path file = sweep_file("cli_run", kTwoQuickCases);
  const fs::path out = file.parent_path() / "out";
  const support::CliOutcome first = sweep(file, out, " --jobs 2");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  for (const char* id : {"0000", "0001"})
    for (const char* name : {"history.csv", "summary.json", "case.json"}) EXPECT_TRUE(fs::exists(out / "cases" / id / name));
  std::ifstream csv(out / "sweep.csv");
  std::string header, row;
  std::getline(csv, header), std::getline(csv, row);
  EXPECT_EQ(header.rfind("case_id,vehicle.speed_kmh,status,duration_s,span1.mid.uz_max_m,", 0), 0u) << header;
  EXPECT_EQ(row.rfind("0000,100.0,ok,", 0), 0u) << row;
  EXPECT_FALSE(fs::exists(out / "sweep_aggregate.csv"));  // no seeds varied

  const support::CliOutcome again = sweep(file, out);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("not empty"), std::string::npos) << again.err;

  const support::CliOutcome resumed = sweep(file, out, " --resume");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("2 complete already, 0 to run"), std::string::npos) << resumed.err;

  // The same folder under a changed definition is refused.
  support::write_text(file, support::toml_text::sweep_of(kBase) +
                                "[set]\nsolver.name = \"newmark\"\nsolver.dt = 1e-3\noutput.rate = 250.0\n"
                                "[grid]\nvehicle.speed_kmh = [100.0, 120.0]\n");
  const support::CliOutcome changed = sweep(file, out, " --resume");
  EXPECT_EQ(changed.exit_code, 2);
  EXPECT_NE(changed.err.find("its cases changed"), std::string::npos) << changed.err;
}

// Each case's summary.json says what produced it: the sweep's fixed keys, then the case's
// values (TOML text, as case.json writes them), as overrides of the base scenario, whose hash
// it records (docs/output.md, "Provenance").
TEST(SweepCommand, EachCaseSummaryRecordsItsProvenance) {
  const fs::path file = sweep_file("cli_provenance", kTwoQuickCases);
  const fs::path out = file.parent_path() / "out";
  const support::CliOutcome o = sweep(file, out, " --jobs 2");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  std::ifstream in(out / "cases" / "0001" / "summary.json");
  const nlohmann::json p = nlohmann::json::parse(in).at("provenance");
  EXPECT_EQ(p["overrides"], nlohmann::json({"solver.name=\"newmark\"", "solver.dt=0.001", "output.rate=250.0",
                                            "vehicle.speed_kmh=150.0"}));
  std::ifstream base(kBase, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(base), std::istreambuf_iterator<char>()};
  EXPECT_EQ(p["scenario_fnv1a64"], fnv1a64_hex(bytes));
  EXPECT_EQ(p["solver"]["name"], "newmark");
  // Settings, not results: no column of sweep.csv.
  std::ifstream csv(out / "sweep.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.find("provenance"), std::string::npos) << header;
  EXPECT_EQ(header.find("dt_s"), std::string::npos) << header;
}

TEST(SweepCommand, SolverFailureIsRecordedAndExitsWithThree) {
  // IDA allowed a single step cannot reach the first output time.
  const fs::path file = sweep_file("cli_fail", R"(
[[case]]
solver.name = "ida"
solver.max_steps = 1
[[case]]
solver.name = "newmark"
solver.dt = 1e-3
)");
  const fs::path out = file.parent_path() / "out";
  const support::CliOutcome o = sweep(file, out);
  ASSERT_EQ(o.exit_code, 3) << o.err;
  std::ifstream csv(out / "sweep.csv");
  std::string header, failed, ok;
  std::getline(csv, header), std::getline(csv, failed), std::getline(csv, ok);
  EXPECT_NE(failed.find(",solver_failure,"), std::string::npos) << failed;
  EXPECT_NE(failed.find("solver failure at t = "), std::string::npos) << failed;
  EXPECT_NE(ok.find(",ok,"), std::string::npos) << ok;
  EXPECT_FALSE(fs::exists(out / "cases" / "0000" / "summary.json"));
}

// sweep.csv's tyre columns keep the radial forces (compression positive: a low one is a tyre
// unloading) apart from the running tyres' signed cornering and braking forces: a braking car
// on the R = 150 m curve, whose signed forces go below its lowest radial one.
TEST(SweepCommand, TyreColumnsAreTheCaseTyresExtremesPerKindOfForce) {
  const fs::path dir = sweep_scratch("tyres");
  support::write_text(dir / "sweep.toml", support::toml_text::sweep_of(support::scenario_path("jiaoxin-braking.toml")) +
                                              R"([set]
vehicle.cars = 2
vehicle.motion.start_station = -12.0
output.duration = 0.05
irregularity.vertical = "none"
irregularity.lateral = "none"
[grid]
alignment.radius = [150.0]
)");
  const support::CliOutcome o = sweep(dir / "sweep.toml", dir / "out");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  std::ifstream csv(dir / "out" / "sweep.csv");
  std::string header, row;
  std::getline(csv, header), std::getline(csv, row);
  const std::vector<std::string> names = csv::split(header), cells = csv::split(row);
  auto cell = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      ADD_FAILURE() << name << " not among sweep.csv's columns";
      return std::nan("");
    }
    return std::stod(cells[static_cast<std::size_t>(it - names.begin())]);
  };
  const auto extremes = support::tyre_extremes(dir / "out" / "cases" / "0000" / "tyres.csv");
  ASSERT_EQ(extremes.size(), 3u);
  EXPECT_GT(extremes.at("radial").min, 0.0);
  EXPECT_LT(extremes.at("lateral").min, 0.0);  // so a minimum over every column would not be the radial one
  EXPECT_LT(extremes.at("longitudinal").min, 0.0);
  for (const auto& [kind, e] : extremes) {  // tyres.csv holds 8 digits, summary.json's extremes all 17
    EXPECT_NEAR(cell("tyres." + kind + "_min_N"), e.min, 1e-7 * std::abs(e.min)) << kind;
    EXPECT_NEAR(cell("tyres." + kind + "_max_N"), e.max, 1e-7 * std::abs(e.max)) << kind;
  }
}

}  // namespace
