#include "analysis/filter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace monovbi::analysis {

namespace {

constexpr double pi = std::numbers::pi;

void check_edge(double frequency_hz, double sample_rate_hz, const char* what) {
  if (!(sample_rate_hz > 0) || !(frequency_hz > 0) || !(frequency_hz < sample_rate_hz / 2))
    throw std::invalid_argument(
        fmt::format("{} {:g} Hz must lie in (0, fs/2) at fs = {:g} Hz", what, frequency_hz, sample_rate_hz));
}

void check_order(int order) {
  if (order < 1) throw std::invalid_argument(fmt::format("filter order {} must be at least 1", order));
}

/// Damping term 2 sin((2k − 1)π/(2N)) of the k-th conjugate pole pair of the normalised
/// Butterworth low-pass, s² + (that) s + 1, k = 1 … ⌊N/2⌋.
double pair_damping(int k, int order) { return 2 * std::sin((2 * k - 1) * pi / (2 * order)); }

}  // namespace

double prewarp(double frequency_hz, double sample_rate_hz) {
  return 2 * sample_rate_hz * std::tan(pi * frequency_hz / sample_rate_hz);
}

Biquad bilinear(const AnalogSection& s, double sample_rate_hz) {
  const double K = 2 * sample_rate_hz, K2 = K * K;
  // Multiply numerator and denominator by (1 + z⁻¹)² and collect powers of z⁻¹.
  const double n0 = s.n2 * K2 + s.n1 * K + s.n0, n1 = 2 * (s.n0 - s.n2 * K2), n2 = s.n2 * K2 - s.n1 * K + s.n0;
  const double d0 = s.d2 * K2 + s.d1 * K + s.d0, d1 = 2 * (s.d0 - s.d2 * K2), d2 = s.d2 * K2 - s.d1 * K + s.d0;
  return {n0 / d0, n1 / d0, n2 / d0, d1 / d0, d2 / d0};
}

SosFilter::SosFilter(std::vector<Biquad> sections, double sample_rate_hz)
    : sections_(std::move(sections)), sample_rate_hz_(sample_rate_hz) {}

std::complex<double> SosFilter::response(double frequency_hz) const {
  const std::complex<double> z1 = std::polar(1.0, -2 * pi * frequency_hz / sample_rate_hz_);  // z⁻¹
  std::complex<double> h = 1.0;
  for (const Biquad& q : sections_) h *= (q.b0 + z1 * (q.b1 + z1 * q.b2)) / (1.0 + z1 * (q.a1 + z1 * q.a2));
  return h;
}

std::vector<double> SosFilter::pass(const std::vector<double>& x, bool steady_start) const {
  std::vector<double> y = x;
  for (const Biquad& q : sections_) {
    double z1 = 0, z2 = 0;  // transposed direct form II
    if (steady_start && !y.empty()) {
      // The state this section would hold after a long constant input y[0].
      const double in = y[0], gain = (q.b0 + q.b1 + q.b2) / (1 + q.a1 + q.a2), out = gain * in;
      z2 = q.b2 * in - q.a2 * out;
      z1 = (q.b1 + q.b2) * in - (q.a1 + q.a2) * out;
    }
    for (double& v : y) {
      const double in = v, out = q.b0 * in + z1;
      z1 = q.b1 * in - q.a1 * out + z2;
      z2 = q.b2 * in - q.a2 * out;
      v = out;
    }
  }
  return y;
}

std::vector<double> SosFilter::apply(const std::vector<double>& x) const { return pass(x, false); }

std::vector<double> SosFilter::apply_zero_phase(const std::vector<double>& x) const {
  const std::size_t n = x.size();
  if (n < 2) return x;
  // Odd-reflection padding of 3 (2S + 1) samples, as is customary (e.g. SciPy's sosfiltfilt).
  const std::size_t pad = std::min(n - 1, 3 * (2 * sections_.size() + 1));
  std::vector<double> extended;
  extended.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) extended.push_back(2 * x.front() - x[i]);
  extended.insert(extended.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) extended.push_back(2 * x.back() - x[n - 1 - i]);
  std::vector<double> y = pass(extended, true);
  std::reverse(y.begin(), y.end());
  y = pass(y, true);
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<std::ptrdiff_t>(pad), y.begin() + static_cast<std::ptrdiff_t>(pad + n)};
}

SosFilter butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz) {
  check_order(order);
  check_edge(cutoff_hz, sample_rate_hz, "low-pass cut-off");
  const double w = prewarp(cutoff_hz, sample_rate_hz);
  std::vector<Biquad> sections;
  for (int k = 1; k <= order / 2; ++k)
    sections.push_back(bilinear({0, 0, w * w, 1, pair_damping(k, order) * w, w * w}, sample_rate_hz));
  if (order % 2 == 1) sections.push_back(bilinear({0, 0, w, 0, 1, w}, sample_rate_hz));
  return {sections, sample_rate_hz};
}

SosFilter butterworth_highpass(int order, double cutoff_hz, double sample_rate_hz) {
  check_order(order);
  check_edge(cutoff_hz, sample_rate_hz, "high-pass cut-off");
  const double w = prewarp(cutoff_hz, sample_rate_hz);
  std::vector<Biquad> sections;  // s → w/s in the normalised low-pass
  for (int k = 1; k <= order / 2; ++k)
    sections.push_back(bilinear({1, 0, 0, 1, pair_damping(k, order) * w, w * w}, sample_rate_hz));
  if (order % 2 == 1) sections.push_back(bilinear({0, 1, 0, 0, 1, w}, sample_rate_hz));
  return {sections, sample_rate_hz};
}

SosFilter butterworth_bandpass(int order, double low_hz, double high_hz, double sample_rate_hz) {
  check_order(order);
  check_edge(low_hz, sample_rate_hz, "band-pass lower edge");
  check_edge(high_hz, sample_rate_hz, "band-pass upper edge");
  if (!(low_hz < high_hz))
    throw std::invalid_argument(fmt::format("band-pass edges {:g} and {:g} Hz must be increasing", low_hz, high_hz));
  const double w1 = prewarp(low_hz, sample_rate_hz), w2 = prewarp(high_hz, sample_rate_hz);
  const double B = w2 - w1, w0sq = w1 * w2;
  std::vector<Biquad> sections;
  // Each prototype pole p gives the roots of s² − pB s + Ω₀²; each root q (with its
  // conjugate) one section B s / (s² − 2 Re q s + |q|²).
  auto add = [&](std::complex<double> q) {
    sections.push_back(bilinear({0, B, 0, 1, -2 * q.real(), std::norm(q)}, sample_rate_hz));
  };
  for (int k = 1; k <= order / 2; ++k) {
    const double theta = pi * (2 * k + order - 1) / (2.0 * order);
    const std::complex<double> p = std::polar(1.0, theta), pb = p * B;
    const std::complex<double> root = std::sqrt(pb * pb - 4.0 * w0sq);
    add(0.5 * (pb + root));
    add(0.5 * (pb - root));
  }
  if (order % 2 == 1) sections.push_back(bilinear({0, B, 0, 1, B, w0sq}, sample_rate_hz));  // p = −1
  return {sections, sample_rate_hz};
}

}  // namespace monovbi::analysis
