// Running a sweep: the output folder and its resume check, worker threads pulling cases,
// each case written into a temporary folder renamed into place when complete, progress on
// stderr, and the tables at the end (docs/sweep.md).

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <toml++/toml.h>

#include "app/output/output.hpp"
#include "app/output/output_file.hpp"
#include "app/output/provenance.hpp"
#include "app/run/range_checks.hpp"
#include "app/scenario/toml_file.hpp"
#include "app/run/simulation.hpp"
#include "app/sweep/sweep.hpp"
#include "app/sweep/sweep_processes.hpp"
#include "app/sweep/sweep_table.hpp"

namespace monovbi {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kBadInput = 2;
constexpr int kSolverFailure = 3;
constexpr int kOtherError = 1;
constexpr const char* kDefinitionFile = "sweep_definition.json";

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void write_file_atomically(const fs::path& path, const std::string& content) {
  write_atomically(path, [&](std::ostream& out) { out << content; });
}

/// What a resumed sweep must share with the run that made the folder: the base scenario's
/// content (canonical TOML, so comments and layout do not count), the fixed keys and every
/// case with its values. The sweep file's own path and comments may change.
nlohmann::ordered_json definition_of(const SweepDefinition& sweep) {
  std::ostringstream scenario;
  scenario << parse_toml_file(sweep.scenario);
  nlohmann::ordered_json fixed = nlohmann::ordered_json::array();
  for (const Override& o : sweep.fixed) fixed.push_back({o.key, o.value});
  nlohmann::ordered_json cases = nlohmann::ordered_json::array();
  for (const SweepCase& c : sweep.cases) cases.push_back({{"id", c.id}, {"values", c.values}});
  return {{"scenario", scenario.str()}, {"fixed", fixed}, {"keys", sweep.keys}, {"cases", cases}};
}

/// Creates the folder and records the definition, or checks it against the recorded one.
void prepare_folder(const SweepDefinition& sweep, const SweepOptions& options) {
  const fs::path& dir = options.out;
  const nlohmann::ordered_json definition = definition_of(sweep);
  const bool occupied = fs::exists(dir) && !(fs::is_directory(dir) && fs::is_empty(dir));
  if (occupied && !options.resume)
    throw ScenarioError(fmt::format("--out {}: not empty (add --resume to continue the sweep there, or choose "
                                    "another folder)", dir.string()));
  if (occupied) {
    const fs::path recorded_file = dir / kDefinitionFile;
    std::ifstream in(recorded_file);
    if (!in) throw ScenarioError(fmt::format("--out {} --resume: no {} there: not a sweep's folder", dir.string(),
                                             kDefinitionFile));
    nlohmann::ordered_json recorded;
    try {
      recorded = nlohmann::ordered_json::parse(in).at("definition");
    } catch (const nlohmann::json::exception& e) {
      throw ScenarioError(fmt::format("{}: unreadable ({})", recorded_file.string(), e.what()));
    }
    for (const char* part : {"scenario", "fixed", "keys", "cases"})
      if (recorded.value(part, nlohmann::ordered_json()) != definition[part])
        throw ScenarioError(fmt::format("--out {} --resume: {} differs from the sweep that made the folder "
                                        "(its {} changed): use another folder", dir.string(), sweep.file.string(),
                                        std::string(part) == "scenario" ? "base scenario " + sweep.scenario.string()
                                                                        : std::string(part)));
  }
  make_output_directory(dir / "cases");
  if (!occupied) {
    const nlohmann::ordered_json record{{"sweep_file", sweep.file.string()},
                                        {"scenario_file", sweep.scenario.string()},
                                        {"definition", definition}};
    write_file_atomically(dir / kDefinitionFile, record.dump(1) + "\n");
  }
}

struct CaseOutcome {
  std::string status, message;
  double wall_s = 0.0;
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();  ///< summary.json's
};

/// Runs one case into DIR/cases/<id>.partial/ and renames it to DIR/cases/<id>/ when
/// complete: a killed sweep leaves at most a .partial folder, which the next run replaces.
CaseOutcome run_case(const SweepDefinition& sweep, const SweepCase& c, const fs::path& cases_dir) {
  const auto start = Clock::now();
  const fs::path partial = cases_dir / (c.id + ".partial");
  fs::remove_all(partial);
  make_output_directory(partial);
  const Scenario scenario = load_scenario(sweep.scenario, sweep.overrides(c));
  std::vector<std::string> assignments;  // the sweep's fixed keys, then the case's values
  for (const Override& o : sweep.overrides(c)) assignments.push_back(o.key + "=" + o.value);
  nlohmann::ordered_json provenance = provenance_of(scenario, assignments);
  nlohmann::ordered_json record{{"id", c.id}};
  nlohmann::ordered_json& keys = record["keys"] = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < sweep.keys.size(); ++k)
    if (!c.values[k].empty()) keys[sweep.keys[k]] = c.values[k];
  CaseOutcome outcome{kCaseOk, "", 0.0};
  try {
    const Simulation simulation(scenario);
    const RunResult result = simulation.run();
    nlohmann::ordered_json summary = make_summary(simulation, result);
    summary["provenance"] = std::move(provenance);
    write_results(partial, result, summary, scenario.output);
    outcome.warnings = summary["warnings"];
  } catch (const SolverError& e) {
    outcome = {kCaseSolverFailure, e.report(), 0.0};
  }
  outcome.wall_s = seconds_since(start);
  record["status"] = outcome.status;
  record["message"] = outcome.message;
  record["case_wall_s"] = outcome.wall_s;
  write_file_atomically(partial / "case.json", record.dump(2) + '\n');
  fs::rename(partial, cases_dir / c.id);
  return outcome;
}

std::string duration_text(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

/// Progress on stderr: a bar with done/total and ETA on a terminal, else a line per case.
class Progress {
 public:
  Progress(std::ostream& log, std::size_t total, std::size_t threads, bool terminal, std::string prefix)
      : log_(log), total_(total), threads_(std::max<std::size_t>(1, threads)), terminal_(terminal),
        prefix_(std::move(prefix)), start_(Clock::now()) {}

  void finished(const SweepCase& c, const CaseOutcome& outcome) {
    const std::lock_guard lock(mutex_);
    ++done_;
    case_seconds_ += outcome.wall_s;
    // The mean case so far, for the cases left, shared among the threads.
    const double elapsed = seconds_since(start_);
    const std::size_t left = total_ - done_;
    const std::string eta = duration_text(case_seconds_ / static_cast<double>(done_) * static_cast<double>(left) /
                                          static_cast<double>(std::min(threads_, std::max<std::size_t>(1, left))));
    if (terminal_ && !outcome.warnings.empty()) fmt::print(log_, "\r\033[K");
    print_warnings(log_, outcome.warnings, prefix_ + "case " + c.id + ": ");
    if (!terminal_) {
      fmt::print(log_, "{}case {} {} ({}/{}, {:.1f} s, ETA {}){}\n", prefix_, c.id, outcome.status, done_, total_,
                 outcome.wall_s, eta, outcome.message.empty() ? "" : ": " + outcome.message);
      return;
    }
    if (!outcome.message.empty()) fmt::print(log_, "\r\033[K{}case {}: {}\n", prefix_, c.id, outcome.message);
    constexpr std::size_t width = 30;
    const std::size_t filled = width * done_ / total_;
    fmt::print(log_, "\r\033[K{}[{}{}] {}/{} cases, {} elapsed, ETA {}", prefix_, std::string(filled, '#'),
               std::string(width - filled, '.'), done_, total_, duration_text(elapsed), eta);
    if (done_ == total_) fmt::print(log_, "\n");
    log_.flush();
  }

 private:
  std::ostream& log_;
  std::size_t total_, threads_, done_ = 0;
  double case_seconds_ = 0.0;
  bool terminal_;
  std::string prefix_;
  Clock::time_point start_;
  std::mutex mutex_;
};

/// Runs the cases on `jobs` threads; the first error other than a solver failure stops
/// the others from starting new cases and is rethrown.
void run_cases(const SweepDefinition& sweep, const std::vector<const SweepCase*>& todo, int jobs,
               const fs::path& cases_dir, Progress& progress) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto worker = [&] {
    while (!stop) {
      const std::size_t i = next++;
      if (i >= todo.size()) return;
      try {
        progress.finished(*todo[i], run_case(sweep, *todo[i], cases_dir));
      } catch (const ScenarioError& e) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::make_exception_ptr(ScenarioError(fmt::format("case {}: {}", todo[i]->id, e.what())));
        stop = true;
      } catch (const std::exception& e) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::make_exception_ptr(std::runtime_error(fmt::format("case {}: {}", todo[i]->id, e.what())));
        stop = true;
      }
    }
  };
  std::vector<std::thread> threads;
  const auto count = std::min<std::size_t>(static_cast<std::size_t>(jobs), todo.size());
  for (std::size_t t = 0; t < count; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

/// Rank 0 writes the tables from the case folders; returns 0 or kSolverFailure.
int write_tables(const SweepDefinition& sweep, const fs::path& dir, std::ostream& log) {
  const SweepTable table = tabulate_sweep(sweep, dir);
  std::ostringstream csv;
  write_sweep_csv(csv, table);
  write_file_atomically(dir / "sweep.csv", csv.str());
  const std::vector<SeedGroup> groups = aggregate_over_seeds(table);
  if (!groups.empty()) {
    std::ostringstream aggregate;
    write_aggregate_csv(aggregate, table, groups);
    write_file_atomically(dir / "sweep_aggregate.csv", aggregate.str());
  }
  const auto failed = std::count_if(table.rows.begin(), table.rows.end(),
                                    [](const SweepRow& r) { return r.status != kCaseOk; });
  fmt::print(log, "wrote {}/sweep.csv{} ({} cases: {} ok, {} solver failures)\n", dir.string(),
             groups.empty() ? "" : " and sweep_aggregate.csv", table.rows.size(),
             table.rows.size() - static_cast<std::size_t>(failed), failed);
  return failed > 0 ? kSolverFailure : 0;
}

int exit_code_of(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const ScenarioError&) {
    return kBadInput;
  } catch (...) {
    return kOtherError;
  }
}

}  // namespace

int run_sweep(const SweepDefinition& sweep, const SweepOptions& options, SweepProcesses& processes,
              std::ostream& log) {
  const int rank = processes.rank(), ranks = processes.size();
  // Every collective call below is reached by every rank, errors or not, so that no rank
  // waits forever for one that gave up.
  std::exception_ptr error;
  if (rank == 0) {
    try {
      prepare_folder(sweep, options);
    } catch (...) {
      error = std::current_exception();
    }
  }
  if (const int code = processes.from_rank0(error ? exit_code_of(error) : 0); code != 0) {
    if (error) std::rethrow_exception(error);
    return code;
  }

  const fs::path cases_dir = options.out / "cases";
  std::vector<const SweepCase*> todo;
  std::size_t mine = 0;
  for (std::size_t i = 0; i < sweep.cases.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(ranks)) != rank) continue;
    ++mine;
    if (!fs::is_directory(cases_dir / sweep.cases[i].id)) todo.push_back(&sweep.cases[i]);
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = options.jobs > 0 ? options.jobs
                                    : std::max(1, static_cast<int>(cores) / std::max(1, processes.local_size()));
  const std::string prefix = ranks > 1 ? fmt::format("rank {}/{}: ", rank, ranks) : "";
  fmt::print(log, "{}sweep {}: {} cases{}, {} complete already, {} to run{}\n", prefix, sweep.file.string(), mine,
             ranks > 1 ? fmt::format(" of {}", sweep.cases.size()) : "", mine - todo.size(), todo.size(),
             todo.empty() ? "" : fmt::format(" on {} thread(s)", std::min<std::size_t>(static_cast<std::size_t>(jobs),
                                                                                       todo.size())));
  Progress progress(log, todo.size(), static_cast<std::size_t>(jobs), ::isatty(STDERR_FILENO) && &log == &std::cerr,
                    prefix);
  try {
    run_cases(sweep, todo, jobs, cases_dir, progress);
  } catch (...) {
    error = std::current_exception();
  }
  if (const int worst = processes.max_over_ranks(error ? exit_code_of(error) : 0); worst != 0) {
    if (error) {
      fmt::print(log, "{}sweep stopped: no sweep.csv written; complete cases are kept: fix the cause and rerun "
                 "with --resume\n", prefix);
      std::rethrow_exception(error);
    }
    return worst;  // another rank failed and said why
  }

  int code = 0;
  if (rank == 0) {
    try {
      code = write_tables(sweep, options.out, log);
    } catch (...) {
      error = std::current_exception();
      code = exit_code_of(error);
    }
  }
  code = processes.from_rank0(code);
  if (error) std::rethrow_exception(error);
  return code;
}

}  // namespace monovbi
