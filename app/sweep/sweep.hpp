#pragma once
// `monovbi sweep`: one base scenario run over a grid, paired lists and/or a list of cases
// (docs/sweep.md). This header reads and expands a sweep file; sweep_table.hpp tabulates
// the finished cases; run_sweep runs them.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "app/scenario/scenario.hpp"

namespace monovbi {

class SweepProcesses;

/// One case: its stable id (the folder DIR/cases/<id>/) and the value of each varied key as
/// TOML text, parallel to SweepDefinition::keys ("" where an explicit [[case]] leaves a key
/// unset, so that the base scenario's value holds).
struct SweepCase {
  std::string id;
  std::vector<std::string> values;
};

struct SweepDefinition {
  std::filesystem::path file;      ///< the sweep file
  std::filesystem::path scenario;  ///< the base scenario, resolved against the sweep file's folder
  std::vector<Override> fixed;     ///< [set]: applied to every case, before its own keys
  std::vector<std::string> keys;   ///< the varied keys in the file's order: sweep.csv's key columns
  std::vector<SweepCase> cases;    ///< in run order; the first dimension in the file varies slowest

  /// The overrides that make a case's scenario: the fixed ones, then the case's own.
  [[nodiscard]] std::vector<Override> overrides(const SweepCase& c) const;
};

/// Reads and expands a sweep file, then checks every case's scenario with load_scenario, so
/// that a typo fails before anything runs. Throws ScenarioError naming the sweep file, the
/// line and the key.
SweepDefinition load_sweep(const std::filesystem::path& file);

/// TOML text of a case value shown in a CSV cell: strings without their quotes.
std::string display_value(const std::string& toml_text);

struct SweepOptions {
  std::filesystem::path out;
  int jobs = 0;         ///< worker threads per process; 0: all cores (shared among the ranks on a node)
  bool resume = false;  ///< continue in a folder holding this sweep's earlier, interrupted run
};

/// Runs the cases not yet complete in options.out, then writes sweep.csv (and
/// sweep_aggregate.csv when irregularity.seed varies). Returns the exit code: 0, or 3 when a
/// case's solver failed. Throws ScenarioError for a bad folder (exit 2); any other error
/// stops the sweep without writing sweep.csv.
int run_sweep(const SweepDefinition& sweep, const SweepOptions& options, SweepProcesses& processes,
              std::ostream& log);

}  // namespace monovbi
