// A result that cannot be written — a full disk, an output folder that cannot be made —
// stops the command with one line naming the file and the system's reason, exit code 5, and
// leaves no file that looks complete: no partial file, no summary.json (written last).
// The full disk is /dev/full behind the partial file's name: every write to it fails with
// ENOSPC, as on a disk with no space left.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/temp_files.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

constexpr int kOutputFailure = 5;  // docs/output.md, "Exit codes"

class OutputFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = testing::fresh_dir("output_failure", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(scratch_); }

  /// `monovbi COMMAND yang-yau.toml ARGUMENTS` (a fraction of a second).
  testing::CliOutcome run(const std::string& command, const std::string& arguments) const {
    return testing::run_cli(command + " " + testing::scenario_path("yang-yau.toml") + " " + arguments, scratch_);
  }
  /// `file` in `dir` on a full disk: its partial file is /dev/full.
  static void fill_disk_under(const fs::path& dir, const std::string& file) {
    fs::create_directories(dir);
    fs::create_symlink("/dev/full", dir / (file + ".partial"));
  }
  static bool one_line(const std::string& text) { return testing::line_count(text) == 1; }

  fs::path scratch_;
};

TEST_F(OutputFailure, AFullDiskStopsTheRunWithNothingThatLooksComplete) {
  const fs::path out = scratch_ / "run";
  fill_disk_under(out, "history.csv");
  testing::write_text(out / "summary.json", "{}\n");  // an earlier run's
  const auto outcome = run("run", "--quiet --out " + out.string());
  EXPECT_EQ(outcome.exit_code, kOutputFailure);
  EXPECT_TRUE(one_line(outcome.err)) << outcome.err;
  EXPECT_NE(outcome.err.find("cannot write " + (out / "history.csv").string()), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.err.find("No space left on device"), std::string::npos) << outcome.err;
  EXPECT_FALSE(fs::exists(out / "history.csv"));
  EXPECT_FALSE(fs::is_symlink(out / "history.csv.partial"));
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "the earlier run's summary would make the folder look complete";
}

TEST_F(OutputFailure, AFullDiskWhileWritingTheSummaryLeavesNone) {
  const fs::path out = scratch_ / "run";
  fill_disk_under(out, "summary.json");
  const auto outcome = run("run", "--quiet --out " + out.string());
  EXPECT_EQ(outcome.exit_code, kOutputFailure);
  EXPECT_TRUE(one_line(outcome.err)) << outcome.err;
  EXPECT_NE(outcome.err.find("cannot write " + (out / "summary.json").string()), std::string::npos) << outcome.err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::is_symlink(out / "summary.json.partial"));
}

TEST_F(OutputFailure, AnOutputFolderThatCannotBeMadeIsNamed) {
  const fs::path file = scratch_ / "a-file";
  testing::write_text(file, "not a folder\n");
  const fs::path out = file / "run";
  for (const std::string command : {"run --quiet", "modes", "irregularity --no-plot"}) {
    // The Jiao-Xin scenario for the irregularity: Yang & Yau's track is smooth.
    const std::string scenario = testing::scenario_path(command.starts_with("irregularity") ? "jiaoxin.toml" : "yang-yau.toml");
    const auto outcome = testing::run_cli(command + " " + scenario + " --out " + out.string(), scratch_);
    EXPECT_EQ(outcome.exit_code, kOutputFailure) << command << ": " << outcome.err;
    EXPECT_TRUE(one_line(outcome.err)) << command << ": " << outcome.err;
    EXPECT_NE(outcome.err.find("cannot make the output folder " + out.string()), std::string::npos)
        << command << ": " << outcome.err;
  }
}

TEST_F(OutputFailure, TheModesTablesAreWrittenWholeOrNotAtAll) {
  const fs::path out = scratch_ / "modes";
  fill_disk_under(out, "mode_shapes.csv");
  const auto outcome = run("modes", "--count 3 --out " + out.string());
  EXPECT_EQ(outcome.exit_code, kOutputFailure);
  EXPECT_NE(outcome.err.find("cannot write " + (out / "mode_shapes.csv").string() + ": No space left on device"),
            std::string::npos)
      << outcome.err;
  EXPECT_FALSE(fs::exists(out / "mode_shapes.csv"));
}

}  // namespace
}  // namespace monovbi
