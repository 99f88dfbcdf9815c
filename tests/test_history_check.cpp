// `monovbi validate --history` (docs/measured.md, "Checking a Newmark result from another
// code"): a malformed history fails with one line naming file and line, exit 2 and nothing
// written; a history shifted by a known time reports that shift to one sample, one with a
// known gain error reports it, and a failing check exits 4.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/validate/history_check.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/error_message.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

const testing::ProcessFolder kHistoryFolder{"history_check"};

using Outcome = testing::CliOutcome;

Outcome monovbi_history_check(const std::string& arguments) { return testing::run_cli(arguments, kHistoryFolder.path()); }

std::string history_reading_error(const std::string& name, const std::string& text) {
  return testing::error_message<ScenarioError>([&] { (void)read_foreign_history(kHistoryFolder.write(name, text)); });
}

const std::string kGood = "t,span1.mid.uz\n0,0\n0.001,1e-6\n0.002,2e-6\n0.003,3e-6\n";

TEST(ForeignHistory, ReadsColumnsRenamedAndTheRateFromT) {
  const ForeignHistory h = read_foreign_history(
      kHistoryFolder.write("renamed.csv", "# from another code\n# column w_mid = span1.mid.uz\n# column time = t\n"
                                "time,w_mid\n0.5,0\n0.502,1e-6\n0.504,2e-6\n"));
  ASSERT_EQ(h.channels, std::vector<std::string>{"span1.mid.uz"});
  EXPECT_NEAR(h.sample_rate_hz, 500.0, 1e-9);
  EXPECT_DOUBLE_EQ(h.t0, 0.5);
  EXPECT_DOUBLE_EQ(h.values[0][2], 2e-6);
  const ForeignHistory no_t =
      read_foreign_history(kHistoryFolder.write("rate.csv", "# sampling_rate_hz = 200\n# t0_s = 0.1\ncar1.az\n0\n1\n"));
  EXPECT_DOUBLE_EQ(no_t.sample_rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(no_t.t0, 0.1);
  // Times printed with six significant digits stay on the grid.
  EXPECT_NO_THROW(read_foreign_history(kHistoryFolder.write("rounded.csv", "t,car1.az\n0,0\n0.000333333,1\n0.000666667,2\n")));
}

// Acceptance: decreasing times, a missing column, a sampling rate not in the file, a
// non-numeric cell: "FILE:LINE: …" in one line.
TEST(ForeignHistory, BadInputNamesFileAndLine) {
  struct Case {
    std::string name, text, where, value;
  };
  const std::vector<Case> cases = {
      {"decreasing.csv", "t,span1.mid.uz\n0,0\n0.002,1\n0.001,2\n", "decreasing.csv:4:", "does not come after"},
      {"short_row.csv", "t,span1.mid.uz,car1.az\n0,0,0\n0.001,1\n", "short_row.csv:3:", "2 fields, expected 3"},
      {"missing_column.csv", "# column w_mid = span1.mid.uz\nt,w_centre\n0,0\n0.001,1\n", "missing_column.csv:1:",
       "'w_mid'"},
      {"no_rate.csv", "span1.mid.uz\n0\n1\n", "no_rate.csv:1:", "sampling rate is not in the file"},
      {"late_rename.csv", "t,w\n0,0\n# column w = span1.mid.uz\n0.001,1\n", "late_rename.csv:3:", "after the header"},
      {"uneven.csv", "t,span1.mid.uz\n0,0\n0.001,1\n0.0025,2\n0.003,3\n", "uneven.csv:4:", "off the uniform grid"},
      {"text_cell.csv", "t,span1.mid.uz\n0,0\n0.001,abc\n", "text_cell.csv:3:", "'abc' is not a finite number"},
      {"nan_cell.csv", "t,span1.mid.uz\n0,0\n0.001,nan\n", "nan_cell.csv:3:", "'nan'"},
  };
  EXPECT_EQ(history_reading_error("good.csv", kGood), "");
  for (const Case& c : cases) {
    const std::string message = history_reading_error(c.name, c.text);
    EXPECT_NE(message.find(c.where), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find(c.value), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(ForeignHistory, BadInputExitsTwoAndWritesNothing) {
  const fs::path out = kHistoryFolder.path() / "bad_out";
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"cli_decreasing.csv", "t,span1.mid.uz\n0,0\n0.002,1\n0.001,2\n"},
           {"cli_missing.csv", "t,span1.mid.uz,car1.az\n0,0,0\n0.001,1\n"},
           {"cli_no_rate.csv", "span1.mid.uz\n0\n1\n"},
           {"cli_text.csv", "t,span1.mid.uz\n0,0\n0.001,x1\n"}}) {
    fs::remove_all(out);
    const Outcome o = monovbi_history_check(fmt::format("validate --history {} --scenario {} --no-plot --out {}",
                                          kHistoryFolder.write(name, text).string(), testing::scenario_path("yang-yau.toml"),
                                          out.string()));
    EXPECT_EQ(o.exit_code, 2) << name << ": " << o.err;
    EXPECT_NE(o.err.find(name + ":"), std::string::npos) << o.err;
    EXPECT_EQ(testing::line_count(o.err), 1) << o.err;
    EXPECT_FALSE(fs::exists(out)) << name;
  }
}

TEST(ForeignHistory, CrossCorrelationFindsAKnownLagBetweenSamples) {
  std::vector<double> a(400), b(400);
  const double rate = 100.0, lag_s = 0.0734;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double t = static_cast<double>(i) / rate;
    auto pulse = [](double s) { return std::exp(-std::pow((s - 1.5) / 0.2, 2)); };
    a[i] = pulse(t), b[i] = pulse(t - lag_s);
  }
  EXPECT_NEAR(cross_correlation_shift(a, b, rate, 50), lag_s, 0.1 / rate);
  EXPECT_NEAR(cross_correlation_shift(b, a, rate, 50), -lag_s, 0.1 / rate);
}

/// The reference's own history (ida at rtol 1e-6, as --reference-rtol 1e-6 runs it), written
/// as another code would: every `stride`-th sample, times moved by `shift_s`, values × gain.
fs::path write_their_history(const std::string& name, int stride, double shift_s, double gain) {
  const RunResult r = testing::run_scenario("yang-yau.toml", {"solver.name=\"ida\"", "solver.rtol=1e-6"});
  const std::size_t uz = r.history.column("span1.mid.uz"), az = r.history.column("car1.az");
  std::string text = "# written by the test: another code's history\nt,span1.mid.uz,car1.az\n";
  for (std::size_t i = 0; i < r.history.rows.size(); i += static_cast<std::size_t>(stride)) {
    const auto& row = r.history.rows[i];
    text += fmt::format("{:.17g},{:.17g},{:.17g}\n", row[0] + shift_s, gain * row[uz], gain * row[az]);
  }
  return kHistoryFolder.write(name, text);
}

/// validation.csv's value of `quantity` in column `field` (simulated or relative_error).
double csv_value(const fs::path& csv, const std::string& quantity, int field) {
  std::ifstream in(csv);
  std::string line;
  while (std::getline(in, line))
    if (line.find("\"" + quantity + "\"") != std::string::npos) {
      std::stringstream s(line);
      std::string cell;
      for (int k = 0; k <= field; ++k) std::getline(s, cell, ',');
      return std::stod(cell);
    }
  ADD_FAILURE() << quantity << " not in " << csv;
  return std::nan("");
}

constexpr int kSimulatedField = 5, kRelativeErrorField = 7;

// Acceptance: a history shifted by a known Δt (6 ms, sampled at 500 Hz against our 1 kHz)
// reports the shift to one sample.
TEST(HistoryCheck, ReportsAKnownShiftToOneSample) {
  const fs::path out = kHistoryFolder.path() / "shift_out";
  const Outcome o = monovbi_history_check(fmt::format("validate --history {} --scenario {} --reference-rtol 1e-6 --no-plot --out {}",
                                        write_their_history("shifted.csv", 2, 0.006, 1.0).string(),
                                        testing::scenario_path("yang-yau.toml"), out.string()));
  EXPECT_EQ(o.exit_code, kValidationFailed) << o.err;  // 6 ms is beyond the default tolerance of one sample
  for (const char* channel : {"span1.mid.uz", "car1.az"})
    EXPECT_NEAR(csv_value(out / "validation.csv", std::string(channel) + " time shift", kSimulatedField), 0.006, 1e-3)
        << channel;
}

// Acceptance: a known 2 % gain error reports 2 % on the peak and on the normalised RMS.
TEST(HistoryCheck, ReportsAKnownGainError) {
  const fs::path out = kHistoryFolder.path() / "gain_out";
  const fs::path history = write_their_history("gain.csv", 1, 0.0, 1.02);
  const std::string common = fmt::format("validate --history {} --scenario {} --reference-rtol 1e-6 --no-plot --out {}",
                                         history.string(), testing::scenario_path("yang-yau.toml"), out.string());
  const Outcome o = monovbi_history_check(common);
  EXPECT_EQ(o.exit_code, kValidationFailed) << o.err;  // beyond the default 1 %
  for (const char* channel : {"span1.mid.uz", "car1.az"}) {
    EXPECT_NEAR(csv_value(out / "validation.csv", std::string(channel) + " peak", kRelativeErrorField), 0.02, 1e-9);
    EXPECT_NEAR(csv_value(out / "validation.csv", std::string(channel) + " normalised RMS error", kSimulatedField),
                0.02, 1e-9);
    EXPECT_NEAR(csv_value(out / "validation.csv", std::string(channel) + " time shift", kSimulatedField), 0.0, 1e-9);
  }
  EXPECT_NE(o.out.find("+2.000 %"), std::string::npos) << o.out;
  const Outcome tolerant = monovbi_history_check(common + " --tolerance 0.03");
  EXPECT_EQ(tolerant.exit_code, 0) << tolerant.out;
  EXPECT_NE(tolerant.out.find("2 of 2 quantities pass"), std::string::npos) << tolerant.out;
}

}  // namespace
}  // namespace monovbi
