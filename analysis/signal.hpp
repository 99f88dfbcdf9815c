#pragma once
// Uniformly sampled records and the few reductions that comfort and validation share:
// a time window, peak |x|, RMS and resampling to another rate.

#include <optional>
#include <vector>

namespace monovbi::analysis {

/// Samples x[i] at t = t0 + i / rate (s, Hz).
struct Record {
  std::vector<double> x;
  double sample_rate_hz = 1.0;
  double t0 = 0.0;  ///< s, time of x[0]

  [[nodiscard]] double time(std::size_t i) const { return t0 + static_cast<double>(i) / sample_rate_hz; }
  [[nodiscard]] double duration() const;  ///< s, from the first to the last sample
};

/// [start, end] in s; an unset end means the end of the record.
struct TimeWindow {
  double start = 0.0;
  std::optional<double> end;
};

/// The samples with start ≤ t ≤ end (a 1e-9/rate slack keeps the ends on the grid).
Record window(const Record& record, const TimeWindow& window);

double peak_abs(const std::vector<double>& x);
double rms(const std::vector<double>& x);

/// The record at `rate_hz` over the same span, by linear interpolation. When the new rate is
/// lower, the record is first low-passed (zero-phase Butterworth, order 8, at 0.4 × rate_hz),
/// so that content above the new Nyquist frequency does not alias into the band.
Record resample(const Record& record, double rate_hz);
/// The same onto the grid start_s + i / rate_hz, for the times within both [start_s, end_s]
/// and the record (e.g. a measurement's own sample times).
Record resample(const Record& record, double rate_hz, double start_s, double end_s);

}  // namespace monovbi::analysis
