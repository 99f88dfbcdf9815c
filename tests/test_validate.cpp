// `monovbi validate` (docs/measured.md): measured files that are malformed fail with one line
// naming file:line and the value; a synthetic record made from the simulation itself passes;
// a known discrepancy is reported as FAIL, with exit code 4 from the command.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/validate/measured.hpp"
#include "app/validate/validate.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/error_message.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

const testing::ProcessFolder kValidateFolder{"validate"};

/// The ScenarioError message of reading `text` as a measured file (empty: no error).
std::string measured_reading_error(const std::string& name, const std::string& text) {
  return testing::error_message<ScenarioError>([&] { (void)read_measured(kValidateFolder.write(name, text)); });
}

void expect_validation_error(const std::string& name, const std::string& text, int line, const std::string& value) {
  const std::string message = measured_reading_error(name, text);
  EXPECT_NE(message.find(fmt::format("{}:{}:", name, line)), std::string::npos) << message;
  EXPECT_NE(message.find(value), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

const std::string kPeakHeader = "# a comment line\nspeed_kmh,channel,value,unit,tolerance\n";

TEST(MeasuredFiles, PeakTableErrorsNameFileLineAndValue) {
  expect_validation_error("a.csv", kPeakHeader + "50,car1.az,0.2,m/s^2,\n50,car1.az,abc,m/s^2,\n", 4, "'abc'");
  expect_validation_error("b.csv", kPeakHeader + "50,car1.az,0.2\n", 3, "3 fields, expected 5");
  expect_validation_error("c.csv", kPeakHeader + "50,car1.az,0.2,furlong,\n", 3, "'furlong'");
  expect_validation_error("d.csv", kPeakHeader + "50,car1.az,0.2,mm,\n", 3, "does not fit channel 'car1.az'");
  expect_validation_error("e.csv", kPeakHeader + "-5,car1.az,0.2,m/s^2,\n", 3, "-5");
  expect_validation_error("f.csv", kPeakHeader + "50,car1.az,0.2,m/s^2,-1\n", 3, "-1");
  expect_validation_error("g.csv", "speed_kmh,channel,unit\n50,car1.az,m/s^2\n", 1, "'value' is missing");
  expect_validation_error("h.csv", "speed_kmh,channel,value,unit,colour\n", 1, "'colour'");
  expect_validation_error("i.csv", "# t0_s = 1\n" + kPeakHeader + "50,car1.az,0.2,m/s^2,\n", 1, "'t0_s'");
  expect_validation_error("j.csv", kPeakHeader + "50,car 1.az,0.2,m/s^2,\n", 3, "'car 1.az'");
}

TEST(MeasuredFiles, HistoryErrorsNameFileLineAndValue) {
  const std::string meta = "# sampling_rate_hz = 100\n";
  expect_validation_error("k.csv", "# sampling_rate_hz = fast\ncar1.az\n0\n1\n", 1, "'fast'");
  expect_validation_error("l.csv", "# sampling_rate_hz = -100\ncar1.az\n0\n1\n", 1, "-100");
  expect_validation_error("m.csv", meta + "car1.az,span1.mid.az\n0,0\n1\n", 4, "1 fields, expected 2");
  expect_validation_error("n.csv", meta + "car1.az,span1.mid.az\n0,0\n1,NaN\n", 4, "'NaN'");
  expect_validation_error("o.csv", meta + "car1.az,car1.az\n0,0\n1,1\n", 2, "'car1.az' given twice");
  expect_validation_error("p.csv", meta + "# unit = mm\ncar1.az\n0\n1\n", 2, "'mm'");
  expect_validation_error("q.csv", meta + "car1.az\n0\n", 2, "at least two samples");
  expect_validation_error("r.csv", meta + meta + "car1.az\n0\n1\n", 2, "given twice");
}

TEST(MeasuredFiles, ReadsBothFormatsInSI) {
  const auto table = std::get<PeakTable>(
      read_measured(kValidateFolder.write("ok_peaks.csv", kPeakHeader + "40,car1.az,0.05,g,0.01\n50,span1.mid.uz,2.4,mm,\n")));
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_DOUBLE_EQ(table.rows[0].value, 0.05 * 9.80665);
  EXPECT_DOUBLE_EQ(*table.rows[0].tolerance, 0.01 * 9.80665);
  EXPECT_EQ(table.rows[0].line, 3);
  EXPECT_DOUBLE_EQ(table.rows[1].value, 2.4e-3);
  EXPECT_FALSE(table.rows[1].tolerance);
  const auto h = std::get<MeasuredHistory>(read_measured(
      kValidateFolder.write("ok_history.csv",
                 "# SYNTHETIC\n# sampling_rate_hz = 200\n# t0_s = 0.25\n# speed_kmh = 60\ncar1.az,car1.ay\n"
                 "1,2\n3,4\n5,6\n")));
  EXPECT_EQ(h.channels, (std::vector<std::string>{"car1.az", "car1.ay"}));
  EXPECT_DOUBLE_EQ(h.sample_rate_hz, 200);
  EXPECT_DOUBLE_EQ(h.t0, 0.25);
  EXPECT_DOUBLE_EQ(*h.speed_kmh, 60);
  EXPECT_EQ(h.values[1], (std::vector<double>{2, 4, 6}));
  EXPECT_DOUBLE_EQ(h.record(0).time(2), 0.26);
}

TEST(ValidationFile, ErrorsNameTheKey) {
  auto error = [](const std::string& text) {
    try {
      (void)read_validation_file(kValidateFolder.write("cases.toml", text));
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string base = "[[case]]\nscenario = \"s.toml\"\nmeasured = \"m.csv\"\n";
  EXPECT_NE(error(base + "colour = 1\n").find("cases.toml:4: case[1].colour = 1: unknown key"), std::string::npos);
  EXPECT_NE(error(base + "band_hz = [30, 0.5]\n").find("case[1]: band [30, 0.5] Hz"), std::string::npos);
  EXPECT_NE(error(base + "metric = \"max\"\n").find("case[1].metric: 'max'"), std::string::npos);
  EXPECT_NE(error("[[case]]\nscenario = \"s.toml\"\n").find("case[1].measured: missing"), std::string::npos);
  EXPECT_NE(error("[[case]\n").find("cases.toml:1:"), std::string::npos);
  const auto cases = read_validation_file(kValidateFolder.write("cases.toml", base + "band_hz = [0.5, 30]\nwindow_s = [1, 2]\n"));
  ASSERT_EQ(cases.size(), 1u);
  EXPECT_EQ(cases[0].scenario, kValidateFolder.path() / "s.toml");
  EXPECT_DOUBLE_EQ(cases[0].processing.band_high_hz, 30);
  EXPECT_DOUBLE_EQ(*cases[0].processing.window.end, 2);
}

/// The Yang & Yau run (0.9 s at 1 kHz, the staggered scheme: ≈ 0.15 s), shared by the tests.
const RunResult& sprung_mass_run() {
  static const RunResult run = testing::run_scenario("yang-yau.toml", {});
  return run;
}

/// A "measured" history made from the simulation itself: resampled to 500 Hz, times gain.
MeasuredHistory synthetic_history(double gain) {
  MeasuredHistory h;
  h.file = "synthetic.csv";
  h.header_line = 1;
  h.sample_rate_hz = 500.0;
  for (const char* channel : {"span1.mid.az", "car1.az"}) {
    const analysis::Record r = analysis::resample(history_record(sprung_mass_run().history, channel, 1000.0), 500.0);
    h.channels.emplace_back(channel);
    h.values.push_back(r.x);
    for (double& v : h.values.back()) v *= gain;
  }
  return h;
}

Processing band_limited(Processing::Metric metric) {
  Processing p;
  p.band_low_hz = 1.0, p.band_high_hz = 40.0, p.metric = metric, p.tolerance = 0.10;
  return p;
}

// Measured = the simulation through the same resampling, so after the same filter, window
// and reduction the two agree to round-off.
TEST(Validate, MatchingSyntheticHistoryPasses) {
  for (auto metric : {Processing::Metric::peak, Processing::Metric::rms}) {
    const auto rows =
        compare_history("match", synthetic_history(1.0), sprung_mass_run().history, 1000.0, band_limited(metric));
    ASSERT_EQ(rows.size(), 2u);
    for (const Comparison& r : rows) {
      EXPECT_TRUE(r.pass()) << r.quantity;
      EXPECT_NEAR(r.simulated / r.reference, 1.0, 1e-12) << r.quantity;
      EXPECT_GT(r.reference, 0.0);
    }
  }
}

// A record 30 % above the model is outside a 10 % tolerance: FAIL, with the error reported.
TEST(Validate, KnownDiscrepancyIsReportedAsFail) {
  const auto rows = compare_history("discrepancy", synthetic_history(1.3), sprung_mass_run().history, 1000.0,
                                    band_limited(Processing::Metric::peak));
  for (const Comparison& r : rows) {
    EXPECT_FALSE(r.pass()) << r.quantity;
    EXPECT_NEAR(r.simulated / r.reference, 1 / 1.3, 1e-12);
    EXPECT_NEAR(r.tolerance, 0.10 * r.reference, 1e-15);
  }
}

TEST(Validate, PeakTableRowsAtTheirSpeed) {
  Processing p;  // unfiltered peak over the whole record: the summary's car1 az_max
  const double peak = sprung_mass_run().history.max_abs("car1.az");
  PeakTable table{"peaks.csv",
                  {{3, 100.0, "car1.az", peak, std::nullopt},
                   {4, 100.0, "car1.az", 2 * peak, 0.1 * peak},
                   {5, 60.0, "car1.az", 1.0, std::nullopt}}};
  const auto rows = compare_peaks("peaks", table, 100.0, sprung_mass_run().history, 1000.0, p);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[0].pass());
  EXPECT_DOUBLE_EQ(rows[0].simulated, peak);
  EXPECT_FALSE(rows[1].pass());
  EXPECT_DOUBLE_EQ(rows[1].tolerance, 0.1 * peak);
  table.rows[0].channel = "car9.az";
  try {
    (void)compare_peaks("peaks", table, 100.0, sprung_mass_run().history, 1000.0, p);
    ADD_FAILURE() << "an unknown channel must throw";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("peaks.csv:3: channel 'car9.az'"), std::string::npos) << e.what();
  }
}

TEST(Validate, BandAboveNyquistOrEmptyWindowIsBadInput) {
  const analysis::Record r{std::vector<double>(100, 1.0), 100.0, 0.0};
  Processing p;
  p.band_high_hz = 60.0;
  EXPECT_THROW((void)process(r, p, "x"), ScenarioError);
  p.band_high_hz = 0.0;
  p.window = {5.0, 6.0};
  EXPECT_THROW((void)process(r, p, "x"), ScenarioError);
  p.window = {0.5, std::nullopt};
  EXPECT_DOUBLE_EQ(process(r, p, "x"), 1.0);
}

using Outcome = testing::CliOutcome;

Outcome monovbi_validate(const std::string& arguments) { return testing::run_cli(arguments, kValidateFolder.path()); }

fs::path write_history(const std::string& name, const MeasuredHistory& h) {
  std::string text =
      "# SYNTHETIC test record\n# sampling_rate_hz = 500\n" + fmt::format("{}\n", fmt::join(h.channels, ","));
  for (std::size_t i = 0; i < h.values[0].size(); ++i)
    text += fmt::format("{:.17g},{:.17g}\n", h.values[0][i], h.values[1][i]);
  return kValidateFolder.write(name, text);
}

// Exit codes: 0 all pass, 4 some fail, 2 a malformed file (one line, nothing written).
TEST(ValidateCommand, ExitCodes) {
  const std::string scenario = testing::scenario_path("yang-yau.toml");
  const fs::path out = kValidateFolder.path() / "out";
  fs::remove_all(out);
  const std::string common = fmt::format(" --scenario {} --band 1 40 --no-plot --out {}", scenario, out.string());

  const Outcome bad = monovbi_validate("validate --measured " +
                              kValidateFolder.write("bad.csv", kPeakHeader + "100,car1.az,x1,m/s^2,\n").string() + common);
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("bad.csv:3: value: 'x1'"), std::string::npos) << bad.err;
  EXPECT_EQ(testing::line_count(bad.err), 1) << bad.err;
  EXPECT_FALSE(fs::exists(out));

  const Outcome pass =
      monovbi_validate("validate --measured " + write_history("match.csv", synthetic_history(1.0)).string() + common);
  EXPECT_EQ(pass.exit_code, 0) << pass.err;
  EXPECT_NE(pass.out.find("2 of 2 comparisons pass"), std::string::npos) << pass.out;
  ASSERT_TRUE(fs::exists(out / "validation.csv"));

  const Outcome fail =
      monovbi_validate("validate --measured " + write_history("off.csv", synthetic_history(1.3)).string() + common);
  EXPECT_EQ(fail.exit_code, kValidationFailed) << fail.err;
  std::stringstream csv;
  csv << std::ifstream(out / "validation.csv").rdbuf();
  EXPECT_NE(csv.str().find(",FAIL"), std::string::npos) << csv.str();
  EXPECT_EQ(csv.str().find(",PASS"), std::string::npos) << csv.str();
}

}  // namespace
}  // namespace monovbi
