// output.format = "hdf5" (docs/output.md): results.h5 holds the CSV files' tables, column for
// column, with summary.json's units and the run's provenance, in much less space; a build
// without HDF5 refuses the format.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/output/provenance.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/run_scenario.hpp"

#if MONOVBI_HDF5
#include "app/output/hdf5_file.hpp"
#endif

namespace monovbi {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return testing::fresh_dir("hdf5_output", name); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

/// A CSV file of the output: its header and its rows as text.
struct CsvText {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

CsvText read_csv(const fs::path& path) {
  std::ifstream in(path);
  CsvText csv;
  std::string line;
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

// One car on the viaduct of the main scenario, its irregular curve, with the bridge forces and
// a section: every kind of history column, and the tyres; for `duration` s.
std::string run_of(double duration) {
  return "run " + testing::scenario_path("jiaoxin.toml") + " --quiet --set vehicle.cars=1 --set output.duration=" +
         fmt::format("{}", duration) +
         " --set output.bridge_forces=true --set 'output.sections=[{name=\"q1\",span=1,at=0.25}]'";
}
const std::string kRun = run_of(0.3);

TEST(Hdf5Output, ABuildWithoutHdf5RefusesTheFormat) {
  if (MONOVBI_HDF5) GTEST_SKIP() << "this build has HDF5";
  const fs::path dir = scratch("no-hdf5");
  const auto o = testing::run_cli(kRun + " --set output.format=hdf5 --out " + (dir / "out").string(), dir);
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("output.format = \"hdf5\": this build of monovbi has no HDF5"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

#if MONOVBI_HDF5

/// The table `group` of results.h5 against the CSV file: the same columns in the same order,
/// each value the CSV file's to its `digits` significant digits: within half a unit of the
/// CSV's last digit and the file's own rounding (mantissa_bits_for(digits)). (Printed at
/// `digits` digits, a few per cent of the values differ from the CSV text by one unit in the
/// last digit: those whose run value lies within the file's rounding of the CSV's rounding
/// boundary, both roundings of the same value.)
void expect_same_table(const fs::path& h5, const std::string& group, const fs::path& csv_path, int digits) {
  const History table = read_hdf5_table(h5, group);
  const CsvText csv = read_csv(csv_path);
  ASSERT_EQ(table.columns, csv.header) << group;
  ASSERT_EQ(table.rows.size(), csv.rows.size()) << group;
  const double rounding = std::ldexp(1.0, -(mantissa_bits_for(digits) + 1));  // relative
  std::size_t off = 0, other_text = 0, values = 0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    ASSERT_EQ(csv.rows[i].size(), table.columns.size()) << group << " row " << i;
    for (std::size_t j = 0; j < table.columns.size(); ++j, ++values) {
      const double stored = table.rows[i][j], printed = std::stod(csv.rows[i][j]);
      EXPECT_EQ(rounded_to_mantissa_bits(stored, mantissa_bits_for(digits)), stored) << "not rounded";
      const double unit = printed == 0.0 ? 0.0 : std::pow(10.0, std::floor(std::log10(std::abs(printed))) - digits + 1);
      // The CSV's rounding (half a unit, and the decimal's own binary rounding) and the file's.
      if (std::abs(stored - printed) > 0.5 * unit * (1.0 + 1e-6) + rounding * std::abs(printed) && ++off <= 5)
        ADD_FAILURE() << group << "/" << table.columns[j] << " row " << i << ": " << stored << " vs " << csv.rows[i][j];
      other_text += fmt::format("{:.{}g}", stored, digits) != csv.rows[i][j];
    }
  }
  EXPECT_EQ(off, 0u) << group;
  EXPECT_LT(other_text * 10, values) << group << ": " << other_text << " of " << values << " values print otherwise";
  std::cout << group << ": " << values << " values, " << other_text << " printed otherwise than the CSV file\n";
}

std::uintmax_t size_of(const fs::path& dir, const std::vector<std::string>& files) {
  std::uintmax_t bytes = 0;
  for (const std::string& file : files) bytes += fs::file_size(dir / file);
  return bytes;
}

// The same run in both formats: each table of results.h5 is its CSV file, value for value (to
// the CSV file's 10 and 8 digits), the units are summary.json's, the provenance that of
// summary.json, and the file is a fraction of the CSV files' size (1 s of one car: 1001 rows).
TEST(Hdf5Output, TablesAreTheCsvFiles) {
  const fs::path dir = scratch("tables"), csv = dir / "csv", h5 = dir / "h5";
  const std::string run = run_of(1.0);
  const auto with_csv = testing::run_cli(run + " --out " + csv.string(), dir);
  ASSERT_EQ(with_csv.exit_code, 0) << with_csv.err;
  const auto with_h5 = testing::run_cli(run + " --set output.format=hdf5 --out " + h5.string(), dir);
  ASSERT_EQ(with_h5.exit_code, 0) << with_h5.err;
  EXPECT_EQ(files_in(h5), (std::vector<std::string>{"results.h5", "summary.json"}));
  const fs::path file = h5 / "results.h5";
  expect_same_table(file, "history", csv / "history.csv", 10);
  expect_same_table(file, "tyres", csv / "tyres.csv", 8);

  const auto summary = nlohmann::ordered_json::parse(std::ifstream(h5 / "summary.json"));
  const auto csv_summary = nlohmann::ordered_json::parse(std::ifstream(csv / "summary.json"));
  const auto& units = summary.at("column_units");
  ASSERT_EQ(units.size(), 2u);
  EXPECT_EQ(units.at("results.h5/history"), csv_summary.at("column_units").at("history.csv"));
  EXPECT_EQ(units.at("results.h5/tyres"), csv_summary.at("column_units").at("tyres.csv"));
  for (const auto& [group, key] : {std::pair{"history", "results.h5/history"}, std::pair{"tyres", "results.h5/tyres"}}) {
    const History table = read_hdf5_table(file, group);
    ASSERT_EQ(table.columns.size(), units.at(key).size()) << group;
    std::size_t j = 0;
    for (const auto& [column, unit] : units.at(key).items()) {
      EXPECT_EQ(table.columns[j], column) << group;
      EXPECT_EQ(table.units[j], unit.get<std::string>()) << group << "/" << column;
      ++j;
    }
  }
  // The peaks are those of the CSV run: the same results, another file format.
  EXPECT_EQ(summary.at("bridge"), csv_summary.at("bridge"));

  const auto attributes = read_hdf5_file_attributes(file);
  const auto& provenance = summary.at("provenance");
  EXPECT_EQ(attributes.at("program"), "monovbi");
  EXPECT_EQ(attributes.at("version"), program_version());
  EXPECT_EQ(attributes.at("commit"), source_commit());
  EXPECT_EQ(attributes.at("scenario_file"), provenance.at("scenario_file").get<std::string>());
  EXPECT_EQ(attributes.at("scenario_fnv1a64"), provenance.at("scenario_fnv1a64").get<std::string>());
  EXPECT_EQ(nlohmann::ordered_json::parse(attributes.at("provenance")), provenance);

  const auto csv_bytes = size_of(csv, {"history.csv", "tyres.csv"}), h5_bytes = fs::file_size(file);
  // 2.6 times smaller here, 3.2 on the main job (docs/output.md), where HDF5's own records
  // weigh less against the data.
  EXPECT_LT(2 * h5_bytes, csv_bytes) << "results.h5 " << h5_bytes << " B, the CSV files " << csv_bytes << " B";
  std::cout << "CSV files " << csv_bytes << " B, results.h5 " << h5_bytes << " B\n";
  fs::remove_all(dir);
}

// run --sensitivities: sensitivities.csv's table goes into results.h5 as /sensitivities, its
// columns named as the CSV file's ("d(COLUMN):d(KEY)": no '/', which HDF5 reads as a path).
TEST(Hdf5Output, SensitivitiesAreATableToo) {
  const fs::path dir = scratch("sensitivities"), csv = dir / "csv", h5 = dir / "h5";
  const std::string run = "run " + testing::scenario_path("yang-yau.toml") +
                          " --quiet --solver ida --set bridge.elements_per_span=8 --sensitivities vehicle.mass";
  ASSERT_EQ(testing::run_cli(run + " --out " + csv.string(), dir).exit_code, 0);
  const auto with_h5 = testing::run_cli(run + " --set output.format=hdf5 --out " + h5.string(), dir);
  ASSERT_EQ(with_h5.exit_code, 0) << with_h5.err;
  EXPECT_EQ(files_in(h5), (std::vector<std::string>{"results.h5", "summary.json"}));
  expect_same_table(h5 / "results.h5", "sensitivities", csv / "sensitivities.csv", 10);
  fs::remove_all(dir);
}

// Switching the format in a folder removes the other format's files of an earlier run; with
// the history's peaks alone and no tyres there is no table, and summary.json is the only file.
TEST(Hdf5Output, AFolderHoldsOneFormat) {
  const fs::path dir = scratch("switch"), out = dir / "out";
  ASSERT_EQ(testing::run_cli(kRun + " --out " + out.string(), dir).exit_code, 0);
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"history.csv", "summary.json", "tyres.csv"}));
  const auto h5 = testing::run_cli(kRun + " --set output.format=hdf5 --out " + out.string(), dir);
  ASSERT_EQ(h5.exit_code, 0) << h5.err;
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"results.h5", "summary.json"}));
  ASSERT_EQ(testing::run_cli(kRun + " --set output.format=hdf5 --set output.tyres=false --out " + out.string(), dir)
                .exit_code,
            0);
  EXPECT_FALSE(read_hdf5_table(out / "results.h5", "history").columns.empty());
  EXPECT_THROW((void)read_hdf5_table(out / "results.h5", "tyres"), std::runtime_error);
  ASSERT_EQ(testing::run_cli(kRun + " --set output.format=hdf5 --set output.tyres=false --set output.history=peaks --out " +
                                 out.string(),
                             dir)
                .exit_code,
            0);
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"summary.json"}));
  ASSERT_EQ(testing::run_cli(kRun + " --set output.format=hdf5 --out " + out.string(), dir).exit_code, 0);
  ASSERT_EQ(testing::run_cli(kRun + " --set output.format=csv --out " + out.string(), dir).exit_code, 0);
  EXPECT_EQ(files_in(out), (std::vector<std::string>{"history.csv", "summary.json", "tyres.csv"}));
  fs::remove_all(dir);
}

// Without --quiet the run names the files it wrote.
TEST(Hdf5Output, TheRunNamesItsFiles) {
  const fs::path dir = scratch("names"), out = dir / "out";
  std::string run = kRun;
  run.replace(run.find(" --quiet"), 8, "");
  const auto o = testing::run_cli(run + " --set output.format=hdf5 --out " + out.string(), dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("wrote " + out.string() + "/results.h5, summary.json\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("all tyres in results.h5"), std::string::npos) << o.out;
  fs::remove_all(dir);
}

// What only a build with HDF5 can refuse: --plot (it draws history.csv), and a sensor's name
// with a /, which would be a group in results.h5.
TEST(Hdf5Output, RefusesWhatItCannotWrite) {
  const fs::path dir = scratch("refused"), out = dir / "out";
  const std::string scenario = testing::scenario_path("jiaoxin.toml");
  const auto plot = testing::run_cli("run " + scenario + " --set output.format=hdf5 --plot --out " + out.string(), dir);
  EXPECT_EQ(plot.exit_code, 2);
  EXPECT_EQ(plot.err, "error: " + scenario + ": output.format = \"hdf5\": --plot draws history.csv, which it leaves out\n");
  const auto slash = testing::run_cli(
      "run " + scenario + " --set output.format=hdf5 --set 'output.points=[{name=\"a/b\",span=1,at=0.5}]' --out " +
          out.string(),
      dir);
  EXPECT_EQ(slash.exit_code, 2);
  EXPECT_NE(slash.err.find("output.points: name \"a/b\" holds a /"), std::string::npos) << slash.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

// The rounding keeps the CSV files' digits: every double, rounded, prints the same at 10
// (history) and 8 (tyres) significant digits unless it lies within the rounding of a boundary.
TEST(Hdf5Output, RoundingKeepsTheDigits) {
  EXPECT_EQ(mantissa_bits_for(10), 35);
  EXPECT_EQ(mantissa_bits_for(8), 28);
  EXPECT_EQ(mantissa_bits_for(0), 52);
  EXPECT_EQ(rounded_to_mantissa_bits(-0.0, 35), 0.0);
  EXPECT_FALSE(std::signbit(rounded_to_mantissa_bits(-0.0, 35)));
  EXPECT_EQ(rounded_to_mantissa_bits(0.1, 52), 0.1);
  EXPECT_EQ(rounded_to_mantissa_bits(1.0, 35), 1.0);
  EXPECT_EQ(rounded_to_mantissa_bits(std::nextafter(2.0, 0.0), 35), 2.0);  // a carry into the exponent
  EXPECT_EQ(rounded_to_mantissa_bits(-std::nextafter(2.0, 0.0), 35), -2.0);
  const double largest = std::numeric_limits<double>::max();
  EXPECT_EQ(rounded_to_mantissa_bits(largest, 35), largest);  // not made inf
  EXPECT_TRUE(std::isinf(rounded_to_mantissa_bits(std::numeric_limits<double>::infinity(), 35)));
  for (const int digits : {10, 8}) {
    const int bits = mantissa_bits_for(digits);
    for (double x = -12345.678; x < 12345.678; x += 0.7071067811865) {
      const double rounded = rounded_to_mantissa_bits(x, bits);
      EXPECT_LE(std::abs(rounded - x), std::ldexp(std::abs(x), -(bits + 1))) << x;
      EXPECT_LE(std::abs(rounded - x), 0.25 * std::pow(10.0, -digits) * std::abs(x)) << x;
    }
  }
}

// A failure to write is an error that names the file and the failed step.
TEST(Hdf5Output, AFailedWriteNamesTheFile) {
  const fs::path dir = scratch("unwritable");
  History table;
  table.columns = {"t"};
  table.units = {"s"};
  table.rows = {{0.0}};
  const fs::path file = dir / "no-such-folder" / "results.h5";
  try {
    write_hdf5_results(file, {{"history", &table}}, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + file.string() + ": H5Fcreate failed"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

#else

TEST(Hdf5Output, TablesAreTheCsvFiles) { GTEST_SKIP() << "this build has no HDF5 (libhdf5-dev)"; }

#endif

}  // namespace
}  // namespace monovbi
