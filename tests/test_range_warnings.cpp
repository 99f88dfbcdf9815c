// A run that leaves the model's range says so once per kind, on stderr and in summary.json's
// `warnings` (docs/output.md, "Warnings"): bilateral tyres in tension, unilateral tyres
// lifting off, the secondary suspension beyond its stops, a speed outside the studied ones;
// a run within them all stays silent.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/output/output.hpp"
#include "app/run/range_checks.hpp"
#include "app/sweep/sweep_table.hpp"
#include "model/track/csv.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/scenario_text.hpp"
#include "tests/support/tyre_extremes.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

/// One car on the main scenario's curve (R 150 m, 12 %) for 0.3 s at 100 Hz, smooth: the
/// steady-curving state the run starts from already shows each case.
const std::string kSmallRun =
    " --set vehicle.cars=1 --set output.duration=0.3 --set output.rate=100.0"
    " --set irregularity.vertical=none --set irregularity.lateral=none";

struct CliRun {
  testing::CliOutcome outcome;
  fs::path dir;
  nlohmann::json summary;
};

/// `monovbi run scenarios/jiaoxin.toml` with the small run's settings and `sets`, into a fresh folder.
CliRun run_jiaoxin(const std::string& name, const std::string& sets) {
  const fs::path scratch = testing::fresh_dir("range", name);
  CliRun run{testing::run_cli("run " + testing::scenario_path("jiaoxin.toml") + kSmallRun + sets + " --quiet --out " +
                                  (scratch / "out").string(),
                              scratch),
             scratch / "out",
             {}};
  std::ifstream in(run.dir / "summary.json");
  if (in) run.summary = nlohmann::json::parse(in);
  return run;
}

/// The lines of stderr that are warnings.
std::vector<std::string> warning_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < err.size()) {
    const std::size_t end = std::min(err.find('\n', start), err.size());
    if (const std::string line = err.substr(start, end - start); line.starts_with("warning: ")) lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

/// The entries of `warnings` of one kind.
std::vector<nlohmann::json> of_kind(const nlohmann::json& warnings, const std::string& kind) {
  std::vector<nlohmann::json> found;
  for (const auto& w : warnings)
    if (w.at("kind") == kind) found.push_back(w);
  return found;
}

/// tyres.csv: each radial tyre column's values, by name, and the times ("t").
std::map<std::string, std::vector<double>> radial_columns(const fs::path& tyres_csv) {
  std::ifstream in(tyres_csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = csv::split(line);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = csv::split(line);
    for (std::size_t j = 0; j < header.size(); ++j)
      if (!header[j].ends_with(".lateral") && !header[j].ends_with(".longitudinal"))
        columns[header[j]].push_back(std::stod(cells[j]));
  }
  return columns;
}

/// Each radial tyre's minimum in tyres.csv.
std::map<std::string, double> radial_minima(const fs::path& tyres_csv) {
  std::map<std::string, double> minima;
  for (const auto& [name, values] : radial_columns(tyres_csv))
    if (name != "t") minima[name] = *std::min_element(values.begin(), values.end());
  return minima;
}

// At 30 km/h the curve is so underbalanced that the inner stabilising and outer guide tyres
// would pull (docs/vehicle.md): with bilateral tyres, one warning with tyres.csv's numbers.
TEST(RangeWarnings, BilateralTyresInTensionWarnOnce) {
  const CliRun run = run_jiaoxin("tension", " --set vehicle.speed_kmh=30.0");
  ASSERT_EQ(run.outcome.exit_code, 0) << run.outcome.err;
  const nlohmann::json& warnings = run.summary.at("warnings");
  ASSERT_TRUE(warnings.is_array());
  const auto tension = of_kind(warnings, "tyre_tension");
  ASSERT_EQ(tension.size(), 1u) << warnings.dump(1);
  const nlohmann::json& w = tension.front();

  const auto minima = radial_minima(run.dir / "tyres.csv");
  const testing::ForceExtremes radial = testing::tyre_extremes(run.dir / "tyres.csv").at("radial");
  ASSERT_LT(radial.min, 0.0);
  EXPECT_NEAR(w.at("min_force_N").get<double>(), radial.min, 1e-7 * std::abs(radial.min));  // tyres.csv: 8 digits
  EXPECT_EQ(w.at("tyre"), radial.lowest);
  {  // tyres.csv has the minimum at the time given
    const auto columns = radial_columns(run.dir / "tyres.csv");
    const std::vector<double>& t = columns.at("t");
    const auto row =
        std::find_if(t.begin(), t.end(), [&](double ti) { return std::abs(ti - w.at("time_s").get<double>()) < 1e-9; });
    ASSERT_NE(row, t.end());
    EXPECT_NEAR(columns.at(radial.lowest)[static_cast<std::size_t>(row - t.begin())], radial.min,
                1e-7 * std::abs(radial.min));
  }
  EXPECT_EQ(w.at("min_force_N").get<double>(), run.summary.at("tyres").at(radial.lowest).at("min_N").get<double>());
  const auto pulled = std::count_if(minima.begin(), minima.end(), [](const auto& m) { return m.second < 0.0; });
  EXPECT_EQ(w.at("count").get<long>(), pulled);
  EXPECT_GT(pulled, 0);
  // In tension from the steady-curving start to the end: the whole 0.3 s, for each of them.
  EXPECT_NEAR(w.at("longest_duration_s").get<double>(), 0.3, 1e-9);
  EXPECT_LE(w.at("total_duration_s").get<double>(), 0.3 * static_cast<double>(pulled) + 1e-9);
  EXPECT_EQ(w.at("limit_N").get<double>(), 0.0);
  EXPECT_TRUE(of_kind(warnings, "tyre_lift_off").empty());

  // One line on stderr per kind, the message of summary.json.
  const std::vector<std::string> lines = warning_lines(run.outcome.err);
  EXPECT_EQ(lines.size(), warnings.size()) << run.outcome.err;
  const auto tyre_lines =
      std::count_if(lines.begin(), lines.end(), [](const std::string& l) { return l.starts_with("warning: tyres: "); });
  EXPECT_EQ(tyre_lines, 1) << run.outcome.err;
  EXPECT_NE(run.outcome.err.find("warning: " + w.at("message").get<std::string>() + "\n"), std::string::npos)
      << run.outcome.err;
  EXPECT_NE(w.at("message").get<std::string>().find("vehicle.unilateral_tyres = true"), std::string::npos);
}

// At 50 km/h (the lowest tyre force 4.3 kN, docs/vehicle.md) nothing leaves the range.
TEST(RangeWarnings, RunWithinTheRangeIsSilent) {
  const CliRun run = run_jiaoxin("silent", " --set vehicle.speed_kmh=50.0");
  ASSERT_EQ(run.outcome.exit_code, 0) << run.outcome.err;
  ASSERT_TRUE(run.summary.contains("warnings"));
  EXPECT_TRUE(run.summary.at("warnings").is_array());
  EXPECT_TRUE(run.summary.at("warnings").empty()) << run.summary.at("warnings").dump(1);
  EXPECT_EQ(run.outcome.err.find("warning"), std::string::npos) << run.outcome.err;
  EXPECT_GT(testing::tyre_extremes(run.dir / "tyres.csv").at("radial").min, 0.0);
}

// With unilateral tyres the same tyres lift off instead: how many, for how long.
TEST(RangeWarnings, UnilateralTyresLiftingOffWarn) {
  const CliRun run = run_jiaoxin("lift", " --set vehicle.speed_kmh=30.0 --set vehicle.unilateral_tyres=true");
  ASSERT_EQ(run.outcome.exit_code, 0) << run.outcome.err;
  const nlohmann::json& warnings = run.summary.at("warnings");
  EXPECT_TRUE(of_kind(warnings, "tyre_tension").empty()) << warnings.dump(1);
  const auto lift = of_kind(warnings, "tyre_lift_off");
  ASSERT_EQ(lift.size(), 1u) << warnings.dump(1);
  const auto minima = radial_minima(run.dir / "tyres.csv");
  const auto lifted = std::count_if(minima.begin(), minima.end(), [](const auto& m) { return m.second <= 0.0; });
  EXPECT_GT(lifted, 0);
  EXPECT_EQ(lift.front().at("count").get<long>(), lifted);
  for (const auto& [tyre, m] : minima) EXPECT_GE(m, 0.0) << tyre;  // a unilateral tyre never pulls
  // Lifted from the start for the whole run (docs/vehicle.md), each of them.
  EXPECT_NEAR(lift.front().at("time_s").get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(lift.front().at("longest_duration_s").get<double>(), 0.3, 1e-9);
  EXPECT_NEAR(lift.front().at("total_duration_s").get<double>(), 0.3 * static_cast<double>(lifted), 1e-9);
  EXPECT_EQ(warning_lines(run.outcome.err).size(), warnings.size()) << run.outcome.err;
}

// Above the studied 10–65 km/h: the speed warning, with the top speed in m/s.
TEST(RangeWarnings, SpeedOutsideTheStudiedRangeWarns) {
  const CliRun run = run_jiaoxin("speed", " --set vehicle.speed_kmh=72.0");
  ASSERT_EQ(run.outcome.exit_code, 0) << run.outcome.err;
  const auto speed = of_kind(run.summary.at("warnings"), "speed_outside_studies");
  ASSERT_EQ(speed.size(), 1u) << run.summary.at("warnings").dump(1);
  EXPECT_NEAR(speed.front().at("max_speed_m_per_s").get<double>(), 20.0, 1e-12);
  EXPECT_NEAR(speed.front().at("studied_max_m_per_s").get<double>(), 65.0 / 3.6, 1e-12);
  EXPECT_NE(speed.front().at("message").get<std::string>().find("72.0 km/h (20.00 m/s), above"), std::string::npos);
  EXPECT_NE(run.outcome.err.find("warning: speed: "), std::string::npos) << run.outcome.err;

  // And below them.
  const CliRun slow = run_jiaoxin("slow", " --set vehicle.speed_kmh=8.0");
  ASSERT_EQ(slow.outcome.exit_code, 0) << slow.outcome.err;
  const auto below = of_kind(slow.summary.at("warnings"), "speed_outside_studies");
  ASSERT_EQ(below.size(), 1u) << slow.summary.at("warnings").dump(1);
  EXPECT_NEAR(below.front().at("max_speed_m_per_s").get<double>(), 8.0 / 3.6, 1e-12);
  EXPECT_NE(below.front().at("message").get<std::string>().find("below the 10–65 km/h"), std::string::npos);
}

// A braking run's top speed is its first: within the studies, though it ends standing.
TEST(RangeWarnings, BrakingFromAStudiedSpeedIsWithinTheStudies) {
  const Simulation simulation(
      load_scenario(testing::scenario_path("jiaoxin-braking.toml"),
                    {parse_override("vehicle.cars=2"), parse_override("vehicle.motion.start_station=-12.0"),
                     parse_override("output.duration=0.05"), parse_override("output.rate=100.0"),
                     parse_override("output.bridge_forces=false")}));
  const RunResult result = simulation.run();
  EXPECT_TRUE(of_kind(range_warnings(simulation, result), "speed_outside_studies").empty());
}

// On R = 50 m at 50 km/h the unbalanced 2.7 m/s² pushes the body far over its bogies
// (docs/validation.md): the secondary suspension's travel is beyond its estimated stops.
TEST(RangeWarnings, SuspensionBeyondItsStopsWarns) {
  const Simulation simulation(load_scenario(
      testing::scenario_path("jiaoxin.toml"),
      {parse_override("vehicle.cars=1"), parse_override("output.duration=0.2"), parse_override("output.rate=100.0"),
       parse_override("alignment.radius=50.0"), parse_override("irregularity.vertical=\"none\""),
       parse_override("irregularity.lateral=\"none\"")}));
  const RunResult result = simulation.run();
  ASSERT_EQ(result.suspension_travel.size(), 4u);  // one car: two bogies, lateral and roll
  const auto travel = of_kind(range_warnings(simulation, result), "suspension_travel");
  ASSERT_EQ(travel.size(), 1u);
  const nlohmann::json& w = travel.front();
  EXPECT_GT(std::abs(w.at("lateral_travel_m").get<double>()), RangeLimits::lateral_travel_m);
  EXPECT_EQ(w.at("lateral_limit_m").get<double>(), RangeLimits::lateral_travel_m);
  EXPECT_EQ(w.at("count").get<long>(), 2);
  // Outward on a curve too sharp for its cant: toward +y.
  EXPECT_GT(w.at("lateral_travel_m").get<double>(), 0.0);
}

// The main scenario's own settings: the travel stays within the stops.
TEST(RangeWarnings, MainScenarioSuspensionStaysWithinItsStops) {
  const Simulation simulation(load_scenario(
      testing::scenario_path("jiaoxin.toml"),
      {parse_override("vehicle.cars=1"), parse_override("output.duration=0.2"), parse_override("output.rate=100.0")}));
  const RunResult result = simulation.run();
  for (const Peak& peak : result.suspension_travel)
    EXPECT_LT(std::abs(peak.value),
              peak.name.ends_with(".roll_travel") ? RangeLimits::roll_travel_rad : RangeLimits::lateral_travel_m)
        << peak.name;
  EXPECT_TRUE(of_kind(range_warnings(simulation, result), "suspension_travel").empty());
}

// A sweep: each case's summary.json has its warnings, stderr names the case, sweep.csv counts them.
TEST(RangeWarnings, SweepCasesWarnEachAndSweepCsvCountsThem) {
  const fs::path scratch = testing::fresh_dir("range", "sweep");
  testing::write_text(scratch / "sweep.toml",
                      testing::toml_text::sweep_of(testing::scenario_path("jiaoxin.toml")) +
                          "[set]\nvehicle.cars = 1\noutput.duration = 0.3\noutput.rate = 100.0\n"
                          "irregularity.vertical = \"none\"\nirregularity.lateral = \"none\"\n"
                          "[grid]\nvehicle.speed_kmh = [30.0, 50.0]\n");
  const fs::path out = scratch / "out";
  const testing::CliOutcome o =
      testing::run_cli("sweep " + (scratch / "sweep.toml").string() + " --jobs 1 --out " + out.string(), scratch);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.err.find("case 0000: warning: tyres: "), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("case 0001: warning"), std::string::npos) << o.err;
  for (const auto& [id, count] : std::vector<std::pair<std::string, std::size_t>>{{"0000", 1}, {"0001", 0}}) {
    std::ifstream in(out / "cases" / id / "summary.json");
    EXPECT_EQ(nlohmann::json::parse(in).at("warnings").size(), count) << id;
  }
  std::ifstream csv(out / "sweep.csv");
  std::string header, first, second;
  std::getline(csv, header), std::getline(csv, first), std::getline(csv, second);
  const std::vector<std::string> names = csv::split(header), a = csv::split(first), b = csv::split(second);
  const auto column = static_cast<std::size_t>(std::find(names.begin(), names.end(), "warnings.count") - names.begin());
  ASSERT_LT(column, names.size()) << header;
  EXPECT_EQ(a.at(column), "1");
  EXPECT_EQ(b.at(column), "0");
}

// sweep.csv counts each case's warnings.
TEST(RangeWarnings, SweepTableCountsTheWarnings) {
  SweepTable table;
  SweepRow quiet{"0001", {}, kCaseOk, "", {}, {}, {}}, loud{"0002", {}, kCaseOk, "", {}, {}, {}};
  table.add_summary(quiet, nlohmann::ordered_json{{"warnings", nlohmann::ordered_json::array()}});
  nlohmann::ordered_json two = nlohmann::ordered_json::array();
  two.push_back({{"kind", "tyre_tension"}});
  two.push_back({{"kind", "speed_outside_studies"}});
  table.add_summary(loud, nlohmann::ordered_json{{"warnings", two}});
  const auto& names = table.metrics.names();
  const auto column = static_cast<std::size_t>(std::find(names.begin(), names.end(), "warnings.count") - names.begin());
  ASSERT_LT(column, names.size());
  EXPECT_EQ(quiet.metrics.at(column), 0.0);
  EXPECT_EQ(loud.metrics.at(column), 2.0);
}

}  // namespace
}  // namespace monovbi
