// The output files as users script against them (docs/output.md): every column's unit in
// summary.json, zeros written without a sign, and tyres.csv left out on request.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/output/output.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

/// scenarios/NAME with the overrides, and its summary after a run of `sets`' duration.
struct SummarisedRun {
  Simulation simulation;
  RunResult result;
  nlohmann::ordered_json summary;
  SummarisedRun(const std::string& name, const std::vector<std::string>& sets)
      : simulation(load_scenario(testing::scenario_path(name), overrides(sets))),
        result(simulation.run()),
        summary(make_summary(simulation, result)) {}
  static std::vector<Override> overrides(const std::vector<std::string>& sets) {
    std::vector<Override> out;
    for (const std::string& set : sets) out.push_back(parse_override(set));
    return out;
  }
};

/// The file's columns, in order, against the units summary.json gives them: the same names,
/// each with one of the SI spellings docs/output.md lists.
void expect_every_column_has_a_unit(const History& file, const nlohmann::ordered_json& units, const std::string& name) {
  static const std::set<std::string> spellings{"s", "m", "m/s", "m/s^2", "rad", "N", "N*m"};
  ASSERT_TRUE(units.is_object()) << name;
  std::vector<std::string> named;
  for (const auto& [column, unit] : units.items()) {
    named.push_back(column);
    EXPECT_TRUE(unit.is_string() && spellings.contains(unit.get<std::string>())) << name << ": " << column << " " << unit;
  }
  EXPECT_EQ(named, file.columns) << name;
}

// The main scenario with every kind of column on: the bridge forces and mid-span section
// forces, a section, girder and pier sensors with a direction (u, v, a), a point in a car.
TEST(ColumnUnits, EveryColumnOfTheMainScenarioHasOne) {
  const SummarisedRun run("jiaoxin.toml",
                {"output.duration=0.01", "output.bridge_forces=true",
                 "output.sections=[{name = \"q1\", span = 1, at = 0.25}]",
                 "output.points=[{name = \"side\", span = 2, at = 0.5, y = 0.425, direction = \"lateral\"}]",
                 "output.support_points=[{name = \"cap\", pier = 1, direction = \"tangent\"}]",
                 "output.car_points=[{name = \"seat\", car = 2, x = 3.0, y = -1.0, z = 1.6}]"});
  const auto& units = run.summary.at("column_units");
  expect_every_column_has_a_unit(run.result.history, units.at("history.csv"), "history.csv");
  expect_every_column_has_a_unit(run.result.tyres, units.at("tyres.csv"), "tyres.csv");
  const auto& history = units.at("history.csv");
  for (const auto& [column, unit] :
       std::vector<std::pair<std::string, std::string>>{{"t", "s"},
                                                        {"span1.mid.uz", "m"},
                                                        {"span2.mid.ay", "m/s^2"},
                                                        {"side.u", "m"},
                                                        {"side.v", "m/s"},
                                                        {"side.a", "m/s^2"},
                                                        {"cap.v", "m/s"},
                                                        {"car1.uy", "m"},
                                                        {"car1.roll", "rad"},
                                                        {"car2.seat.az", "m/s^2"},
                                                        {"car1.floor1.ay", "m/s^2"},
                                                        {"car1.bogie2.guide_fy", "N"},
                                                        {"span1.bearing_start.fz", "N"},
                                                        {"span1.bearing_end.mx", "N*m"},
                                                        {"pier1.base.my", "N*m"},
                                                        {"span3.mid.Vz", "N"},
                                                        {"span3.mid.T", "N*m"},
                                                        {"q1.N", "N"},
                                                        {"q1.Mz", "N*m"}})
    EXPECT_EQ(history.at(column), unit) << column;
  EXPECT_EQ(units.at("tyres.csv").at("t"), "s");
  EXPECT_EQ(units.at("tyres.csv").at("car4.bogie2.running.rear_right.lateral"), "N");
}

// A braking train adds the motion's columns, the bodies' pitch and the longitudinal forces.
TEST(ColumnUnits, ABrakingTrainsColumnsHaveThem) {
  const SummarisedRun run("jiaoxin-braking.toml", {"vehicle.cars=2", "vehicle.motion.start_station=-12.0", "output.duration=0.01",
                                                  "output.bridge_forces=true"});
  const auto& units = run.summary.at("column_units");
  expect_every_column_has_a_unit(run.result.history, units.at("history.csv"), "history.csv");
  expect_every_column_has_a_unit(run.result.tyres, units.at("tyres.csv"), "tyres.csv");
  const auto& history = units.at("history.csv");
  EXPECT_EQ(history.at("train.s"), "m");
  EXPECT_EQ(history.at("train.v"), "m/s");
  EXPECT_EQ(history.at("train.a"), "m/s^2");
  EXPECT_EQ(history.at("car1.pitch"), "rad");
  EXPECT_EQ(history.at("car1.running_fx"), "N");
  EXPECT_EQ(units.at("tyres.csv").at("car1.bogie1.running.front_left.longitudinal"), "N");
}

/// A fresh folder for one test's runs in this process.
fs::path output_scratch(const std::string& name) { return testing::fresh_dir("output_files", name); }

// One car on the straight, level viaduct, smooth: many readings are exactly zero (the lateral
// ones, the longitudinal reactions of a level bridge).
const std::string kStraightRun = "run " + testing::scenario_path("jiaoxin.toml") +
                                 " --quiet --set vehicle.cars=1 --set output.duration=0.02 --set output.rate=200.0"
                                 " --set alignment.radius=1e12 --set alignment.superelevation=0.0"
                                 " --set irregularity.vertical=none --set irregularity.lateral=none"
                                 " --set output.bridge_forces=true";

/// Whether a CSV text holds a field "-0" (a negative zero as fmt writes it at %g).
bool has_negative_zero(const std::string& csv) {
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');)
      if (field == "-0") return true;
  }
  return false;
}

TEST(CsvFiles, ZerosAreWrittenWithoutASign) {
  const fs::path dir = output_scratch("zeros");
  const auto o = testing::run_cli(kStraightRun + " --out " + (dir / "out").string(), dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const char* file : {"history.csv", "tyres.csv"}) {
    const std::string csv = testing::read_text(dir / "out" / file);
    ASSERT_FALSE(csv.empty()) << file;
    EXPECT_FALSE(has_negative_zero(csv)) << file;
  }
  fs::remove_all(dir);
}

// output.tyres = false: no tyres.csv (an earlier run's in the folder removed), the same
// history.csv, and the tyres' extremes still in summary.json, whose column_units no longer
// names tyres.csv.
TEST(CsvFiles, TyresCanBeLeftOut) {
  const fs::path dir = output_scratch("no-tyres"), out = dir / "out";
  const auto with = testing::run_cli(kStraightRun + " --out " + out.string(), dir);
  ASSERT_EQ(with.exit_code, 0) << with.err;
  ASSERT_TRUE(fs::exists(out / "tyres.csv"));
  const std::string history = testing::read_text(out / "history.csv");
  ASSERT_FALSE(history.empty());
  const auto without = testing::run_cli(kStraightRun + " --set output.tyres=false --out " + out.string(), dir);
  ASSERT_EQ(without.exit_code, 0) << without.err;
  EXPECT_FALSE(fs::exists(out / "tyres.csv"));
  EXPECT_EQ(testing::read_text(out / "history.csv"), history);
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_TRUE(summary.contains("tyres"));
  EXPECT_TRUE(summary["column_units"].contains("history.csv"));
  EXPECT_FALSE(summary["column_units"].contains("tyres.csv"));
  fs::remove_all(dir);
}

// output.history = "peaks" with output.tyres = false: summary.json alone, its peaks the same
// as the full run's; an earlier run's CSV files in the folder are removed.
TEST(CsvFiles, PeaksAloneLeaveOnlyTheSummary) {
  const fs::path dir = output_scratch("peaks"), out = dir / "out";
  const auto full = testing::run_cli(kStraightRun + " --out " + out.string(), dir);
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const auto peaks_of_full = nlohmann::json::parse(std::ifstream(out / "summary.json"))["bridge"];
  const auto peaks = testing::run_cli(
      kStraightRun + " --set output.history=peaks --set output.tyres=false --out " + out.string(), dir);
  ASSERT_EQ(peaks.exit_code, 0) << peaks.err;
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(out)) files.push_back(entry.path().filename().string());
  EXPECT_EQ(files, std::vector<std::string>{"summary.json"});
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["bridge"], peaks_of_full);
  EXPECT_TRUE(summary["column_units"].empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace monovbi
