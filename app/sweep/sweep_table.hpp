#pragma once
// sweep.csv and sweep_aggregate.csv: built from the finished case folders alone, so that a
// resumed sweep and an MPI sweep give the same files as one uninterrupted threaded run
// (apart from the timing.* columns). Columns and units: docs/sweep.md.

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/sweep/sweep.hpp"

namespace monovbi {

/// What DIR/cases/<id>/case.json records about a finished case.
inline constexpr const char* kCaseOk = "ok";
inline constexpr const char* kCaseSolverFailure = "solver_failure";

/// Named columns in order of first appearance (cases may differ, e.g. in their car count).
class ColumnSet {
 public:
  std::size_t index(const std::string& name);
  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
};

struct SweepRow {
  std::string id;
  std::vector<std::string> keys;  ///< display values of the varied keys ("" = the base scenario's)
  std::string status;             ///< kCaseOk or kCaseSolverFailure
  std::string message;            ///< the solver failure, one line
  std::vector<std::optional<double>> metrics, counters, timings;  ///< by column index; absent = empty cell
};

/// sweep.csv in memory.
struct SweepTable {
  std::vector<std::string> keys;  ///< varied scenario keys
  ColumnSet metrics;              ///< response peaks from summary.json, each name ending in its unit
  ColumnSet counters;             ///< solver counters: deterministic, compared like the peaks
  ColumnSet timings;              ///< wall-clock seconds: differ from run to run
  std::vector<SweepRow> rows;

  /// Adds a row's metrics, counters and timings from a case's summary.json.
  void add_summary(SweepRow& row, const nlohmann::ordered_json& summary);
};

/// Reads DIR/cases/<id>/ for every case; throws std::runtime_error naming a missing case.
SweepTable tabulate_sweep(const SweepDefinition& sweep, const std::filesystem::path& dir);

void write_sweep_csv(std::ostream& out, const SweepTable& table);

/// Count, mean, sample standard deviation (n − 1; NaN for one value), min and max.
struct Statistics {
  std::size_t count = 0;
  double mean = 0.0, standard_deviation = 0.0, min = 0.0, max = 0.0;
};
Statistics statistics(const std::vector<double>& values);

/// Cases that differ only in irregularity.seed, with statistics of each metric over their
/// successful cases.
struct SeedGroup {
  std::vector<std::string> keys;  ///< the table's keys without irregularity.seed
  std::size_t ok = 0, failed = 0;
  std::vector<Statistics> metrics;  ///< by the table's metric column
};

/// The key that aggregate_over_seeds groups over.
inline constexpr const char* kSeedKey = "irregularity.seed";

/// Groups in order of first appearance; empty when irregularity.seed is not a varied key.
std::vector<SeedGroup> aggregate_over_seeds(const SweepTable& table);

void write_aggregate_csv(std::ostream& out, const SweepTable& table, const std::vector<SeedGroup>& groups);

/// A CSV cell, quoted when it holds a comma, a quote or a line break.
std::string csv_cell(const std::string& text);

}  // namespace monovbi
