// monovbi sweep on real cases (a one-car Jiao-Xin train over 0.6 s, two speeds × three
// seeds): the threaded run writes every case and the tables; a run SIGKILLed after its first
// complete case and resumed gives the same sweep.csv (timing.* columns aside) and the same
// sweep_aggregate.csv; so does `mpirun -np 2`. The cases are deterministic, so "the same"
// is exact: every non-timing cell compares as text.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/cli.hpp"
#include "tests/support/scenario_text.hpp"

namespace {

namespace fs = std::filesystem;
namespace support = monovbi::testing;
using support::read_text;
using support::shell;

constexpr int kCases = 6;

fs::path scratch(const std::string& name) { return support::fresh_dir("sweep_runs", name); }

fs::path write_sweep(const fs::path& dir) {
  return support::write_text(dir / "sweep.toml",
                             support::toml_text::sweep_of(std::string(MONOVBI_SOURCE_DIR) + "/scenarios/jiaoxin.toml") +
                                 "[set]\nvehicle.cars = 1\noutput.duration = 0.6\n"
                                 "[grid]\nvehicle.speed_kmh = [40.0, 50.0]\nirregularity.seed = [1, 2, 3]\n");
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
    else if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) cells.emplace_back();
    else cells.back() += c;
  }
  return cells;
}

/// sweep.csv without its timing.* columns, cell by cell.
std::vector<std::vector<std::string>> without_timings(const fs::path& csv) {
  std::istringstream in(read_text(csv));
  std::string line;
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    const auto cells = split_csv_line(line);
    if (keep.empty())
      for (const std::string& name : cells) keep.push_back(name.rfind("timing.", 0) != 0);
    std::vector<std::string> kept;
    for (std::size_t j = 0; j < cells.size(); ++j)
      if (j < keep.size() && keep[j]) kept.push_back(cells[j]);
    rows.push_back(std::move(kept));
  }
  return rows;
}

/// The uninterrupted threaded sweep every other run must reproduce.
fs::path reference_sweep() {
  const fs::path dir = scratch("reference");
  const fs::path out = dir / "out";
  const int code = shell(std::string(MONOVBI_BINARY) + " sweep " + write_sweep(dir).string() + " --out " +
                         out.string() + " --jobs 2 2>" + (dir / "stderr").string());
  EXPECT_EQ(code, 0) << read_text(dir / "stderr");
  return out;
}

std::size_t complete_cases(const fs::path& out) {
  std::size_t n = 0;
  if (!fs::is_directory(out / "cases")) return 0;
  for (const auto& entry : fs::directory_iterator(out / "cases"))
    if (entry.is_directory() && entry.path().extension() != ".partial") ++n;
  return n;
}

TEST(SweepRuns, ThreadedSweepWritesEveryCaseAndTheSeedAggregate) {
  const fs::path out = reference_sweep();
  const auto rows = without_timings(out / "sweep.csv");
  ASSERT_EQ(rows.size(), kCases + 1u);
  EXPECT_EQ(rows[0][0], "case_id");
  EXPECT_EQ(rows[0][1], "vehicle.speed_kmh");
  EXPECT_EQ(rows[0][2], "irregularity.seed");
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i][3], "ok") << rows[i][0];
  EXPECT_EQ(complete_cases(out), static_cast<std::size_t>(kCases));
  // Seeds differ, so the car's peaks differ from case to case within a speed.
  EXPECT_NE(rows[1], rows[2]);
  const auto aggregate = without_timings(out / "sweep_aggregate.csv");
  ASSERT_EQ(aggregate.size(), 3u);  // header and the two speeds
  EXPECT_EQ(aggregate[1][0], "40.0");
  EXPECT_EQ(aggregate[1][1], "3");  // cases_ok
  if (!HasFailure()) fs::remove_all(out.parent_path());
}

TEST(SweepRuns, KilledAndResumedSweepGivesTheSameTables) {
  const fs::path reference = reference_sweep();
  const fs::path dir = scratch("killed");
  const fs::path file = write_sweep(dir), out = dir / "out";

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int log = ::open((dir / "killed.stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(log, STDERR_FILENO);
    ::execl(MONOVBI_BINARY, MONOVBI_BINARY, "sweep", file.c_str(), "--out", out.c_str(), "--jobs", "2",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // SIGKILL as soon as the first case is complete: the others are running or waiting.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (complete_cases(out) == 0 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before it could be killed: " << read_text(dir / "killed.stderr");
  const std::size_t survived = complete_cases(out);
  ASSERT_GE(survived, 1u);
  ASSERT_LT(survived, static_cast<std::size_t>(kCases));
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));

  const int code = shell(std::string(MONOVBI_BINARY) + " sweep " + file.string() + " --out " + out.string() +
                         " --resume --jobs 2 2>" + (dir / "resumed.stderr").string());
  const std::string log = read_text(dir / "resumed.stderr");
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(log.find(std::to_string(survived) + " complete already, " + std::to_string(kCases - survived) + " to run"),
            std::string::npos) << log;
  EXPECT_EQ(without_timings(out / "sweep.csv"), without_timings(reference / "sweep.csv"));
  EXPECT_EQ(read_text(out / "sweep_aggregate.csv"), read_text(reference / "sweep_aggregate.csv"));
  for (const auto& entry : fs::directory_iterator(out / "cases"))
    EXPECT_NE(entry.path().extension(), ".partial") << "a half case left behind: " << entry.path();
  if (!HasFailure()) fs::remove_all(dir), fs::remove_all(reference.parent_path());
}

TEST(SweepRuns, MpiSweepOnTwoRanksMatchesTheThreadedOne) {
#if !MONOVBI_MPI
  GTEST_SKIP() << "built without MPI (MONOVBI_MPI off or libopenmpi-dev missing)";
#else
  const fs::path reference = reference_sweep();
  const fs::path dir = scratch("mpi");
  const fs::path out = dir / "out";
  // OpenMPI refuses root without both variables; two ranks may exceed a small machine's slots.
  const int code = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + std::string(MONOVBI_MPIEXEC) +
                         " -np 2 --oversubscribe " + MONOVBI_BINARY + " sweep " + write_sweep(dir).string() +
                         " --out " + out.string() + " --jobs 1 2>" + (dir / "stderr").string());
  const std::string log = read_text(dir / "stderr");
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(log.find("rank 1/2: sweep"), std::string::npos) << log;
  EXPECT_EQ(without_timings(out / "sweep.csv"), without_timings(reference / "sweep.csv"));
  EXPECT_EQ(read_text(out / "sweep_aggregate.csv"), read_text(reference / "sweep_aggregate.csv"));
  if (!HasFailure()) fs::remove_all(dir), fs::remove_all(reference.parent_path());
#endif
}

}  // namespace
