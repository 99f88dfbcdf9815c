#pragma once
// Measured records for `monovbi validate` (docs/measured.md): peak tables and time
// histories in CSV, and validation files (TOML) that list cases. Every reading error is a
// ScenarioError of one line naming the file, the line (or key) and the offending value.

#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "analysis/signal.hpp"
#include "app/scenario/scenario.hpp"

namespace monovbi {

/// What a channel measures, from its history.csv column suffix: .az/.ay acceleration (m/s²),
/// .uz/.uy displacement (m), anything else a force (N).
enum class Quantity { acceleration, displacement, force };
Quantity quantity_of(const std::string& channel);
const char* si_unit(Quantity quantity);

/// One row of a peak table, its value and tolerance converted to SI.
struct PeakRow {
  int line = 0;
  double speed_kmh = 0.0;
  std::string channel;
  double value = 0.0;               ///< SI (m/s², m or N)
  std::optional<double> tolerance;  ///< SI, absolute; unset: the case's relative tolerance
};

struct PeakTable {
  std::filesystem::path file;
  std::vector<PeakRow> rows;
};

/// A uniformly sampled multi-channel record, values in SI.
struct MeasuredHistory {
  std::filesystem::path file;
  int header_line = 0;
  double sample_rate_hz = 0.0;
  double t0 = 0.0;                  ///< s, first sample on the simulation's clock
  std::optional<double> speed_kmh;  ///< run the scenario at this speed
  std::vector<std::string> channels;
  std::vector<std::vector<double>> values;  ///< values[channel][sample]

  [[nodiscard]] analysis::Record record(std::size_t channel) const { return {values[channel], sample_rate_hz, t0}; }
};

using MeasuredRecord = std::variant<PeakTable, MeasuredHistory>;

/// Reads either format: a file with a `# sampling_rate_hz = …` line is a time history,
/// otherwise a peak table.
MeasuredRecord read_measured(const std::filesystem::path& file);

/// How a record is reduced to the number compared, applied alike to the measurement and to
/// the simulated history (docs/measured.md).
struct Processing {
  double band_low_hz = 0.0;   ///< Hz; 0: no high-pass edge
  double band_high_hz = 0.0;  ///< Hz; 0: no low-pass edge
  int filter_order = 4;       ///< Butterworth order, applied forward and backward (zero phase)
  analysis::TimeWindow window;
  enum class Metric { peak, rms } metric = Metric::peak;
  double tolerance = 0.10;  ///< relative to |measured|, where a row gives no tolerance

  [[nodiscard]] bool filtered() const { return band_low_hz > 0 || band_high_hz > 0; }
};
const char* to_string(Processing::Metric metric);

/// One comparison to run: a scenario (with overrides) against a measured file.
struct ValidationCase {
  std::string name;
  std::filesystem::path scenario;
  std::vector<Override> overrides;
  std::filesystem::path measured;
  Processing processing;
};

/// A validation file: [[case]] tables with name, scenario, measured (paths relative to the
/// file), set, band_hz, filter_order, window_s, metric, tolerance.
std::vector<ValidationCase> read_validation_file(const std::filesystem::path& file);

/// Checks a processing's values; `where` names their origin in the error ("--band", "x.toml: case[1].band_hz").
void check_processing(const Processing& processing, const std::string& where);

}  // namespace monovbi
