#pragma once
// `monovbi validate`: simulated histories against measured records, each processed the same
// way (docs/measured.md), and the analytical cases against their closed forms. Every
// comparison ends as a row with a tolerance and a pass/fail.

#include <cmath>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/output/comfort_summary.hpp"
#include "app/validate/measured.hpp"
#include "app/run/simulation.hpp"

namespace monovbi {

/// One compared number: |simulated − reference| ≤ tolerance passes.
struct Comparison {
  std::string case_name;
  std::optional<double> speed_kmh;
  std::string quantity;    ///< e.g. "span2.mid.az peak", "mid-span DAF"
  std::string unit;        ///< of reference, simulated and tolerance ("-" for ratios)
  double reference = 0.0;  ///< the measurement or the closed form
  double simulated = 0.0;
  double tolerance = 0.0;  ///< absolute, in unit
  /// The estimated error of the reference itself (a monovbi reference run), in unit.
  std::optional<double> reference_error{};

  [[nodiscard]] bool pass() const { return std::abs(simulated - reference) <= tolerance; }
};

/// Exit code of `monovbi validate` when some comparison fails (0: all pass).
inline constexpr int kValidationFailed = 4;

/// The processing of one channel: band-pass (zero phase) then window then peak or RMS.
/// Throws ScenarioError (naming `where`) when the band does not fit below the rate's Nyquist
/// frequency or the window holds no sample.
double process(const analysis::Record& record, const Processing& processing, const std::string& where);

/// The same processing up to the metric: the band-passed record cut to the window.
analysis::Record filter_and_window(const analysis::Record& record, const Processing& processing,
                                   const std::string& where);

/// The processing that the options band (LOW HIGH, Hz; 0: no edge), window (START END, s;
/// empty: all) and order give, metric and tolerance at their defaults; `prefix` is "--" for
/// the command line, "" for the Python module's arguments. Throws ScenarioError naming the
/// option for a band or window that is not two numbers.
Processing processing_from(const std::vector<double>& band, const std::vector<double>& window, int order,
                           std::string_view prefix = "--");

/// The override that runs `scenario` at speed_kmh, in the speed key the file itself uses.
Override speed_override(const std::filesystem::path& scenario, double speed_kmh);

/// Throws ScenarioError (naming `where`) when a band edge is not below fs/2.
void check_band_fits(const Processing& processing, double sample_rate_hz, const std::string& where);

/// Compares a measured time history with the simulated history of its scenario: the
/// simulation is resampled onto the measurement's own sample times (anti-aliased when the
/// measurement's rate is lower), both are cut to the time they share, then processed alike.
std::vector<Comparison> compare_history(const std::string& case_name, const MeasuredHistory& measured,
                                        const History& simulated, double simulated_rate_hz,
                                        const Processing& processing);

/// Compares the rows of a peak table at one speed with a simulated history at that speed.
std::vector<Comparison> compare_peaks(const std::string& case_name, const PeakTable& table, double speed_kmh,
                                      const History& simulated, double simulated_rate_hz, const Processing& processing);

/// Runs the case's scenario (at each measured speed) and compares.
std::vector<Comparison> run_case(const ValidationCase& validation_case);

/// The analytical cases, from the scenarios in scenarios_dir: Frýba's dynamic amplification
/// (fryba.toml, α = 0.5 and 1), Yang & Yau's sprung mass (yang-yau.toml), the bare span's
/// frequencies (pc-span.toml, straight and on an R = 150 m arc) against the closed forms.
std::vector<Comparison> analytical_cases(const std::filesystem::path& scenarios_dir);

/// DIR/validation.csv, written through a temporary file renamed into place.
void write_validation_csv(const std::filesystem::path& dir, const std::vector<Comparison>& rows);
/// write_validation_csv, then with `plot` DIR/validation.png through data_dir's
/// scripts/plot_validation.py, and the line that names what was written.
void write_validation_results(const std::filesystem::path& dir, const std::vector<Comparison>& rows, bool plot,
                              const std::filesystem::path& data_dir);
void print_validation(std::ostream& out, const std::vector<Comparison>& rows);

/// The command line of `monovbi validate` (docs/measured.md).
struct ValidateArguments {
  std::string cases;               ///< a validation TOML, or empty
  std::string measured, scenario;  ///< a single case from the command line
  std::vector<std::string> sets;   ///< --set overrides of that case
  std::vector<double> band;        ///< --band LOW HIGH (Hz; 0: no edge)
  int order = 4;
  std::vector<double> window;  ///< --window START END (s)
  std::string metric = "peak";
  double tolerance = 0.10;  ///< relative
  bool tolerance_given = false;  ///< --tolerance was on the command line
  std::string out;  ///< --out; empty: default_validation_dir()
  bool plot = true;
  // --history: another code's history against a monovbi reference (app/validate/history_check.hpp)
  std::string history;
  std::string reference_solver = "ida";
  double reference_rtol = 1e-8;
  std::optional<double> shift_tolerance;  ///< s; unset: one sample of the scenario's output
};

/// Where `validate` writes without --out: a folder per input under out/validate/, named by
/// the file compared (history, measured record or validation file), or out/validate/analytical/,
/// so that one check does not overwrite another's table.
[[nodiscard]] std::filesystem::path default_validation_dir(const ValidateArguments& args);

/// --tolerance of a history check when none is given: 1 % of the peak, and 0.01 normalised RMS.
inline constexpr double kHistoryTolerance = 0.01;

/// Runs the cases (or the analytical ones), prints the table, writes DIR/validation.csv and,
/// with plot, DIR/validation.png through scripts/plot_validation.py. Returns 0 when every
/// comparison passes, kValidationFailed otherwise; bad input throws ScenarioError before
/// anything is written.
int validate_command(const ValidateArguments& args, const std::filesystem::path& data_dir);

}  // namespace monovbi
