#pragma once
// `monovbi validate --history FILE --scenario SCENARIO`: a time history computed by another
// code (a Newmark program, a commercial package) checked against a tight-tolerance monovbi
// reference of the same scenario (docs/measured.md, "Checking a Newmark result from
// another code").

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/signal.hpp"
#include "app/validate/measured.hpp"
#include "app/validate/validate.hpp"

namespace monovbi {

/// Another code's history, its columns renamed to ours, values in SI, uniformly sampled.
struct ForeignHistory {
  std::filesystem::path file;
  int header_line = 0;
  double sample_rate_hz = 0.0;  ///< from its t column, or from '# sampling_rate_hz = …'
  double t0 = 0.0;              ///< s, its first sample
  std::vector<std::string> channels;        ///< our history.csv names, "t" excluded
  std::vector<std::vector<double>> values;  ///< values[channel][sample]

  [[nodiscard]] analysis::Record record(std::size_t channel) const { return {values[channel], sample_rate_hz, t0}; }
};

/// Reads FILE: comment lines '# column THEIRS = OURS' rename columns; a 't' column (s) gives
/// the times, which must rise uniformly; without one, '# sampling_rate_hz = …' (and
/// '# t0_s = …') must. Bad input throws ScenarioError "FILE:LINE: …".
ForeignHistory read_foreign_history(const std::filesystem::path& file);

/// Their record against ours on our grid, processed alike (band, window).
struct HistoryDifference {
  double peak_reference = 0.0, peak_theirs = 0.0;  ///< peak |x| in the window
  double normalised_rms = 0.0;  ///< RMS(theirs − reference) / RMS(reference)
  double shift_s = 0.0;         ///< lag of theirs behind ours at the cross-correlation's peak
};

/// `theirs` is resampled onto the reference's grid (anti-aliased where it is finer) over the
/// time both cover; the lag is searched within ±max_lag_s.
HistoryDifference compare_histories(const analysis::Record& reference, const analysis::Record& theirs,
                                    const Processing& processing, double max_lag_s, const std::string& where);

/// The lag (s) that maximises the correlation coefficient Σ reference[i]·theirs[i + lag] over the
/// overlap (normalised by both signals' energies there), refined between samples by a
/// parabola through the peak and its neighbours; positive when theirs comes later.
double cross_correlation_shift(const std::vector<double>& reference, const std::vector<double>& theirs,
                               double sample_rate_hz, std::size_t max_lag);

/// Runs the reference (and the same at 10× its tolerance, for its own error), compares,
/// prints one table per quantity, writes DIR/validation.csv (and the plot). Returns 0 when
/// every quantity passes, kValidationFailed otherwise; bad input throws ScenarioError before
/// anything is written.
int check_history_command(const ValidateArguments& args, const std::filesystem::path& data_dir);

}  // namespace monovbi
