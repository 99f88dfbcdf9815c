#include "analysis/comfort.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/FFT>

namespace monovbi::analysis {

namespace {


/// Annex A, Table A.2 parameters (Hz, Q). f5 = f6 = 0: no upward step.
struct WeightingParameters {
  double f1, f2, f3, f4, q4, f5, q5, f6, q6;
};
constexpr double kButterworthQ = 0.70710678118654752;  // band limits, Q1 = Q2 = 1/√2

WeightingParameters parameters(Iso2631Weighting w) {
  if (w == Iso2631Weighting::Wk) return {0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91};
  return {0.4, 100.0, 2.0, 2.0, 0.63, 0.0, 0.0, 0.0, 0.0};
}

/// The analog sections with angular frequencies produced by `omega` (Hz → rad/s): 2πf for
/// the analog response, the pre-warped 2 fs tan(πf/fs) for the digital filter.
template <class Omega>
std::vector<AnalogSection> sections(Iso2631Weighting w, Omega omega) {
  const WeightingParameters p = parameters(w);
  const double w1 = omega(p.f1), w2 = omega(p.f2), w3 = omega(p.f3), w4 = omega(p.f4);
  std::vector<AnalogSection> s = {
      {1, 0, 0, 1, w1 / kButterworthQ, w1 * w1},          // H_h: high-pass
      {0, 0, w2 * w2, 1, w2 / kButterworthQ, w2 * w2},    // H_l: low-pass
      {0, w4 * w4 / w3, w4 * w4, 1, w4 / p.q4, w4 * w4},  // H_t: (s + ω3) ω4²/ω3 / (…)
  };
  if (p.f5 > 0) {
    const double w5 = omega(p.f5), w6 = omega(p.f6);
    s.push_back({1, w5 / p.q5, w5 * w5, 1, w6 / p.q6, w6 * w6});  // H_s: gain (f5/f6)² → 1
  }
  return s;
}

}  // namespace

Iso2631Weighting comfort_weighting(Axis axis) {
  return axis == Axis::vertical ? Iso2631Weighting::Wk : Iso2631Weighting::Wd;
}

std::complex<double> iso2631_analog_response(Iso2631Weighting weighting, double frequency_hz) {
  const std::complex<double> s(0.0, 2 * std::numbers::pi * frequency_hz);
  std::complex<double> h = 1.0;
  for (const AnalogSection& q : sections(weighting, [](double f) { return 2 * std::numbers::pi * f; }))
    h *= (q.n2 * s * s + q.n1 * s + q.n0) / (q.d2 * s * s + q.d1 * s + q.d0);
  return h;
}

SosFilter iso2631_filter(Iso2631Weighting weighting, double sample_rate_hz) {
  if (!(sample_rate_hz >= kIso2631MinimumRateHz))
    throw std::invalid_argument(
        fmt::format("ISO 2631-1 weighting needs a sampling rate of at least {:g} Hz, got {:g} Hz",
                    kIso2631MinimumRateHz, sample_rate_hz));
  std::vector<Biquad> biquads;
  for (const AnalogSection& q : sections(weighting, [&](double f) { return prewarp(f, sample_rate_hz); }))
    biquads.push_back(bilinear(q, sample_rate_hz));
  return {biquads, sample_rate_hz};
}

double weighted_rms(const Record& acceleration, Iso2631Weighting weighting) {
  return rms(iso2631_filter(weighting, acceleration.sample_rate_hz).apply(acceleration.x));
}

double sperling_correction(Axis axis, double f) {
  if (axis == Axis::vertical) return f <= 5.9 ? 0.325 * f * f : f <= 20.0 ? 400.0 / (f * f) : 1.0;
  return f <= 5.4 ? 0.8 * f * f : f <= 26.0 ? 650.0 / (f * f) : 1.0;
}

namespace {

/// The largest m ≤ n whose prime factors are all 2, 3, 5 or 7: kissfft's DFT of a length with
/// a large prime factor costs O(n·p) (a 8411-sample record, 13·647, took longer than the
/// whole staggered solve of it). Such lengths lie within a few per cent of any n.
std::size_t fft_friendly_length(std::size_t n) {
  for (std::size_t m = n; m > 1; --m) {
    std::size_t r = m;
    for (std::size_t p : {2u, 3u, 5u, 7u})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
  return n;
}

}  // namespace

double sperling_index(const Record& acceleration, Axis axis) {
  const double fs = acceleration.sample_rate_hz;
  // The record's first n samples, n FFT-friendly: the last (at most a few per cent) are left out.
  const std::size_t n = fft_friendly_length(acceleration.x.size());
  if (!(fs > 2 * kSperlingHighHz))
    throw std::invalid_argument(
        fmt::format("Sperling index needs a sampling rate above {:g} Hz, got {:g} Hz", 2 * kSperlingHighHz, fs));
  if (static_cast<double>(n) / fs < 1.0 / kSperlingLowHz)
    throw std::invalid_argument(fmt::format("Sperling index needs a record of at least {:g} s, got {:g} s",
                                            1.0 / kSperlingLowHz, static_cast<double>(n) / fs));
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += acceleration.x[i];
  mean /= static_cast<double>(n);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = acceleration.x[i] - mean;
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, x);
  double sum = 0.0;  // Σ W_i¹⁰ = Σ 0.896¹⁰ a_i³ F(f_i)/f_i
  const double df = fs / static_cast<double>(n), w10 = std::pow(0.896, 10);
  for (std::size_t k = 1; 2 * k < n; ++k) {
    const double f = static_cast<double>(k) * df;
    if (f < kSperlingLowHz || f > kSperlingHighHz) continue;
    const double amplitude_cm = 100.0 * 2.0 * std::abs(spectrum[k]) / static_cast<double>(n);
    sum += w10 * amplitude_cm * amplitude_cm * amplitude_cm * sperling_correction(axis, f) / f;
  }
  return std::pow(sum, 0.1);
}

}  // namespace monovbi::analysis
