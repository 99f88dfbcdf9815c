#include "analysis/signal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/filter.hpp"

namespace monovbi::analysis {

double Record::duration() const { return x.empty() ? 0.0 : static_cast<double>(x.size() - 1) / sample_rate_hz; }

Record window(const Record& record, const TimeWindow& w) {
  const double slack = 1e-9 / record.sample_rate_hz;
  Record out{{}, record.sample_rate_hz, 0.0};
  bool first = true;
  for (std::size_t i = 0; i < record.x.size(); ++i) {
    const double t = record.time(i);
    if (t < w.start - slack || (w.end && t > *w.end + slack)) continue;
    if (first) out.t0 = t, first = false;
    out.x.push_back(record.x[i]);
  }
  return out;
}

double peak_abs(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

double rms(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  double s = 0.0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

Record resample(const Record& record, double rate_hz) {
  return resample(record, rate_hz, record.t0, record.t0 + record.duration());
}

Record resample(const Record& record, double rate_hz, double start_s, double end_s) {
  if (!(rate_hz > 0)) throw std::invalid_argument("resampling rate must be positive");
  if (record.x.size() < 2) return {record.x, rate_hz, record.t0};
  std::vector<double> source = record.x;
  if (rate_hz < record.sample_rate_hz)
    source = butterworth_lowpass(8, 0.4 * rate_hz, record.sample_rate_hz).apply_zero_phase(source);
  const double slack = 1e-9 / rate_hz, first = std::max(start_s, record.t0 - slack);
  const double last_time = std::min(end_s, record.t0 + record.duration() + slack);
  // Grid points start_s + i/rate in [first, last_time].
  const double i0 = std::ceil((first - start_s) * rate_hz - 1e-9);
  Record out{{}, rate_hz, start_s + i0 / rate_hz};
  const std::size_t last = source.size() - 1;
  for (double i = i0; start_s + i / rate_hz <= last_time + slack; i += 1) {
    const double position =
        std::clamp((start_s + i / rate_hz - record.t0) * record.sample_rate_hz, 0.0, static_cast<double>(last));
    const auto j = std::min(static_cast<std::size_t>(position), last - 1);
    const double f = position - static_cast<double>(j);
    out.x.push_back((1 - f) * source[j] + f * source[j + 1]);
  }
  return out;
}

}  // namespace monovbi::analysis
