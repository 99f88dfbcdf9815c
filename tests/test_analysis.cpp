// Signal analysis (analysis/): Butterworth designs against their exact digital magnitude,
// zero-phase filtering, the ISO 2631-1 weightings against the standard's Table 3, the
// Sperling index against hand calculations, and the window/resampling helpers.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/comfort.hpp"
#include "analysis/filter.hpp"
#include "analysis/signal.hpp"

namespace monovbi::analysis {
namespace {

using std::numbers::pi;

std::vector<double> sine(double amplitude, double frequency_hz, double rate_hz, std::size_t count) {
  std::vector<double> x(count);
  for (std::size_t i = 0; i < count; ++i)
    x[i] = amplitude * std::sin(2 * pi * frequency_hz * static_cast<double>(i) / rate_hz);
  return x;
}

/// The largest |y/x − 1|-style deviation of y from g·x over the middle half of the record,
/// relative to the amplitude, away from the edge transients.
double interior_deviation(const std::vector<double>& y, const std::vector<double>& x, double gain, double amplitude) {
  double worst = 0.0;
  for (std::size_t i = x.size() / 4; i < 3 * x.size() / 4; ++i) worst = std::max(worst, std::abs(y[i] - gain * x[i]));
  return worst / amplitude;
}

// A bilinear Butterworth with pre-warped edges has |H(f)|² = 1/(1 + r^(2N)) exactly, with
// r = tan(πf/fs)/tan(πfc/fs) (low-pass), its inverse (high-pass), or (Ω² − Ω₀²)/(BΩ) with
// Ω = 2fs tan(πf/fs) (band-pass): so the gain at an edge is 1/√2 (−3.01 dB) to round-off
// and the slope far above fc is −20N dB per decade of r.
TEST(Butterworth, MagnitudeIsTheExactDigitalButterworth) {
  const double fs = 1000.0, fc = 20.0;
  for (int order = 1; order <= 8; ++order) {
    const SosFilter lp = butterworth_lowpass(order, fc, fs), hp = butterworth_highpass(order, fc, fs);
    EXPECT_NEAR(std::abs(lp.response(fc)), 1 / std::sqrt(2.0), 1e-12) << order;
    EXPECT_NEAR(std::abs(hp.response(fc)), 1 / std::sqrt(2.0), 1e-12) << order;
    EXPECT_NEAR(20 * std::log10(std::abs(lp.response(fc))), -3.0103, 1e-4) << order;
    for (double f : {1.0, 5.0, 40.0, 100.0, 300.0}) {
      const double r = std::tan(pi * f / fs) / std::tan(pi * fc / fs);
      EXPECT_NEAR(std::abs(lp.response(f)) * std::sqrt(1 + std::pow(r, 2 * order)), 1.0, 1e-10) << order << " " << f;
      EXPECT_NEAR(std::abs(hp.response(f)) * std::sqrt(1 + std::pow(1 / r, 2 * order)), 1.0, 1e-10)
          << order << " " << f;
    }
  }
}

// Between r = 100 and r = 1000 (r = f/fc) the slope is −20N dB/decade to within the
// remaining 10·log10(1 + r^−2N) ≤ 4.3e-4 dB and the frequency warping (πf/fs)²/3 of the
// bilinear transform, worth 20N·log10(1 + (πf/fs)²/3) dB at the upper frequency.
TEST(Butterworth, RollOffIsTwentyDecibelsPerDecadePerOrder) {
  const double fs = 1e6, fc = 10.0, f1 = 1e3, f2 = 1e4;
  for (int order = 1; order <= 6; ++order) {
    const SosFilter lp = butterworth_lowpass(order, fc, fs);
    const double slope = 20 * std::log10(std::abs(lp.response(f2)) / std::abs(lp.response(f1)));
    const double warp = pi * f2 / fs, tolerance = 20.0 * order * std::log10(1 + warp * warp / 3) +
                                                  10 * std::log10(1 + std::pow(f1 / fc, -2.0 * order));
    EXPECT_NEAR(slope, -20.0 * order, tolerance) << order;
  }
}

TEST(Butterworth, BandPassEdgesAndCentre) {
  const double fs = 500.0, f1 = 0.5, f2 = 30.0;
  const double w1 = prewarp(f1, fs), w2 = prewarp(f2, fs), centre = std::atan(std::sqrt(w1 * w2) / (2 * fs)) * fs / pi;
  for (int order = 1; order <= 6; ++order) {
    const SosFilter bp = butterworth_bandpass(order, f1, f2, fs);
    EXPECT_EQ(bp.sections().size(), static_cast<std::size_t>(order));
    EXPECT_NEAR(std::abs(bp.response(f1)), 1 / std::sqrt(2.0), 1e-10) << order;
    EXPECT_NEAR(std::abs(bp.response(f2)), 1 / std::sqrt(2.0), 1e-10) << order;
    EXPECT_NEAR(std::abs(bp.response(centre)), 1.0, 1e-12) << order;
    for (double f : {0.05, 2.0, 10.0, 80.0, 200.0}) {
      const double w = prewarp(f, fs), r = (w * w - w1 * w2) / ((w2 - w1) * w);
      EXPECT_NEAR(std::abs(bp.response(f)) * std::sqrt(1 + std::pow(r, 2 * order)), 1.0, 1e-9) << order << " " << f;
    }
  }
}

// Forward–backward: gain |H|² = 1/2 (−6.02 dB) at the cut-off, no phase shift. In the
// interior of the record the edge transients have decayed (the slowest pole's time constant
// is ≈ 1/(2π·fc·sin(π/2N)) ≈ 0.04 s against 5 s to the first interior sample).
TEST(Butterworth, ZeroPhaseHalvesTheCutOffAndKeepsPhase) {
  const double fs = 1000.0, fc = 10.0, amplitude = 2.0;
  const std::vector<double> x = sine(amplitude, fc, fs, 20000);
  const std::vector<double> y = butterworth_lowpass(4, fc, fs).apply_zero_phase(x);
  EXPECT_LT(interior_deviation(y, x, 0.5, amplitude), 1e-9);
  // A single causal pass gives −3 dB but shifts the phase (the sine does not line up).
  const std::vector<double> causal = butterworth_lowpass(4, fc, fs).apply(x);
  EXPECT_GT(interior_deviation(causal, x, 1 / std::sqrt(2.0), amplitude), 0.1);
}

// A 5 Hz sine in a 0.5–30 Hz band (order 4): |H|² = 1/(1 + r⁸) with r = 0.067, so the
// forward–backward output equals the input to 1 − 1/(1 + r⁸) ≈ 5e-10 once the edge
// transients have decayed: the slowest poles (near 0.5 Hz) decay as exp(−2π·0.5·sin(π/8)·t)
// = exp(−1.2 t), ≈ 1e-16 at the first interior sample (t = 30 s).
TEST(Butterworth, PassBandSinePassesUnchanged) {
  const double fs = 500.0, amplitude = 0.3;
  const std::vector<double> x = sine(amplitude, 5.0, fs, 60000);
  const std::vector<double> y = butterworth_bandpass(4, 0.5, 30.0, fs).apply_zero_phase(x);
  EXPECT_LT(interior_deviation(y, x, 1.0, amplitude), 1e-8);
}

TEST(Butterworth, RejectsBadDesigns) {
  EXPECT_THROW(butterworth_lowpass(0, 10, 100), std::invalid_argument);
  EXPECT_THROW(butterworth_lowpass(2, 50, 100), std::invalid_argument);  // at Nyquist
  EXPECT_THROW(butterworth_highpass(2, -1, 100), std::invalid_argument);
  EXPECT_THROW(butterworth_bandpass(2, 20, 10, 100), std::invalid_argument);
}

// ISO 2631-1:1997 Table 3, weighting factors ×1000 at nominal 1/3-octave frequencies
// (principal weightings Wk and Wd), as printed in the standard and reproduced in its
// national adoptions (e.g. BS ISO 2631-1, GB/T 13441.1). The table rounds to three
// significant figures: half a unit of the last digit, 0.5/value (≥ 100) or 0.05/value; the
// bilinear transform shifts a frequency by (πf/fs)²/3, which moves the gain by at most
// |d ln|W|/d ln f| ≤ 3 times that. The Annex A parameters are themselves printed to three
// digits (f5 = 2.37 ± 0.005 Hz alone moves Wk above the step by up to 0.4 %); the table and
// those rounded parameters agree to 0.09 % (Wk, 16 Hz), allowed as 0.1 %.
// Tolerance: rounding + 0.1 % + π²(f/fs)².
struct TableRow {
  double f, wk, wd;
};
constexpr TableRow kTable3[] = {
    {0.5, 418, 853},  {1.0, 482, 1011}, {2.0, 531, 890},   {4.0, 967, 512},   {6.3, 1054, 323},
    {8.0, 1036, 253}, {16.0, 768, 125}, {31.5, 405, 63.2}, {63.0, 186, 29.5},
};

/// Relative half-unit of the last printed digit of a Table 3 entry (×1000, 3 significant figures).
/// Plus 0.1 % for the rounding of the Annex A parameters the table was computed from.
double rounding(double entry) { return (entry >= 100 ? 0.5 : 0.05) / entry + 1e-3; }

TEST(Iso2631, WeightingMatchesTable3) {
  for (double fs : {500.0, 1000.0, 2000.0}) {
    const SosFilter wk = iso2631_filter(Iso2631Weighting::Wk, fs), wd = iso2631_filter(Iso2631Weighting::Wd, fs);
    for (const TableRow& row : kTable3) {
      const double warping = pi * pi * (row.f / fs) * (row.f / fs);
      EXPECT_NEAR(std::abs(wk.response(row.f)) / (row.wk / 1000), 1.0, rounding(row.wk) + warping)
          << "Wk " << row.f << " Hz, fs " << fs;
      EXPECT_NEAR(std::abs(wd.response(row.f)) / (row.wd / 1000), 1.0, rounding(row.wd) + warping)
          << "Wd " << row.f << " Hz, fs " << fs;
    }
  }
  // The analog transfer function itself, to the table's rounding alone.
  for (const TableRow& row : kTable3) {
    EXPECT_NEAR(std::abs(iso2631_analog_response(Iso2631Weighting::Wk, row.f)) / (row.wk / 1000), 1.0, rounding(row.wk))
        << row.f;
    EXPECT_NEAR(std::abs(iso2631_analog_response(Iso2631Weighting::Wd, row.f)) / (row.wd / 1000), 1.0, rounding(row.wd))
        << row.f;
  }
}

TEST(Iso2631, RefusesTooLowARate) {
  EXPECT_THROW(iso2631_filter(Iso2631Weighting::Wk, 400.0), std::invalid_argument);
  EXPECT_NO_THROW(iso2631_filter(Iso2631Weighting::Wd, kIso2631MinimumRateHz));
}

// a_w of a sine A sin(2πft) is |W(f)|·A/√2 once the filter's start transient has gone; the
// transient (the 0.4 Hz high-pass rings for ≈ 1/(2π·0.4·0.707) = 0.56 s) adds energy of
// order A²·0.56 s against A²/2·60 s, below 1 % of the mean square, so 0.5 % on the RMS.
TEST(Iso2631, WeightedRmsOfASine) {
  const double fs = 1000.0, A = 0.5;
  for (double f : {1.0, 8.0, 20.0}) {
    const Record record{sine(A, f, fs, 60000), fs, 0.0};
    const double expected = std::abs(iso2631_filter(Iso2631Weighting::Wk, fs).response(f)) * A / std::sqrt(2.0);
    EXPECT_NEAR(weighted_rms(record, Iso2631Weighting::Wk) / expected, 1.0, 5e-3) << f;
  }
}

// Pure sines on an FFT line (integer number of periods), so the line amplitude is exact:
// vertical, 2 Hz, 0.1 m/s² = 10 cm/s²: F = 0.325·2² = 1.3,
//   W = 0.896·(10³·1.3/2)^0.1 = 0.896·650^0.1 = 0.896·1.91114 = 1.7124;
// lateral, 8 Hz, 0.2 m/s² = 20 cm/s²: F = 650/8² = 10.156,
//   W = 0.896·(20³·10.156/8)^0.1 = 0.896·10156.25^0.1 = 0.896·2.51578 = 2.2541.
TEST(Sperling, PureSineMatchesHandCalculation) {
  const double fs = 200.0;
  EXPECT_NEAR(sperling_index({sine(0.1, 2.0, fs, 2000), fs, 0.0}, Axis::vertical), 1.7124, 1e-4);
  EXPECT_NEAR(sperling_index({sine(0.2, 8.0, fs, 2000), fs, 0.0}, Axis::lateral), 2.2541, 1e-4);
}

TEST(Sperling, LinesCombineAsTenthPowerSum) {
  const double fs = 200.0;
  std::vector<double> x = sine(0.1, 2.0, fs, 2000);
  const std::vector<double> y = sine(0.2, 8.0, fs, 2000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += y[i] + 0.05;  // a mean is removed first
  const double w1 = 0.896 * std::pow(1e3 * 0.325 * 4 / 2, 0.1), w2 = 0.896 * std::pow(8e3 * 400.0 / 64 / 8, 0.1);
  EXPECT_NEAR(sperling_index({x, fs, 0.0}, Axis::vertical), std::pow(std::pow(w1, 10) + std::pow(w2, 10), 0.1), 1e-10);
  EXPECT_THROW(sperling_index({x, 60.0, 0.0}, Axis::vertical), std::invalid_argument);        // band above Nyquist
  EXPECT_THROW(sperling_index({{0, 1, 0}, fs, 0.0}, Axis::vertical), std::invalid_argument);  // too short
}

// The standard's breakpoints are rounded: 0.325·5.9² = 11.31 against 400/5.9² = 11.49.
TEST(Sperling, CorrectionFactors) {
  EXPECT_NEAR(sperling_correction(Axis::vertical, 5.9), 0.325 * 5.9 * 5.9, 1e-12);
  EXPECT_NEAR(sperling_correction(Axis::vertical, 6.0), 400 / 36.0, 1e-12);
  EXPECT_NEAR(sperling_correction(Axis::lateral, 30.0), 1.0, 0.0);
  EXPECT_NEAR(sperling_correction(Axis::lateral, 10.0), 6.5, 1e-12);
}

TEST(Signal, WindowPeakRms) {
  const Record r{{0, 1, -3, 2, 0.5}, 10.0, 1.0};  // t = 1.0 … 1.4 s
  const Record w = window(r, {1.1, 1.3});
  ASSERT_EQ(w.x.size(), 3u);
  EXPECT_DOUBLE_EQ(w.t0, 1.1);
  EXPECT_DOUBLE_EQ(peak_abs(w.x), 3.0);
  EXPECT_DOUBLE_EQ(rms(w.x), std::sqrt(14.0 / 3));
  EXPECT_EQ(window(r, {1.25, std::nullopt}).x.size(), 2u);
}

// Decimating a 2 Hz sine from 1 kHz to 100 Hz: the 40 Hz anti-alias filter's |H|² at 2 Hz
// is 1 − (2/40)¹⁶/…≈ 1, and linear interpolation on the 1 kHz grid errs by at most
// A(2πf·Δt)²/8 = 2e-6 A; a 300 Hz component above the new Nyquist frequency is removed
// (|H|² at 300 Hz < 1e-13).
TEST(Signal, ResampleKeepsTheBandAndRemovesAliases) {
  const double fs = 1000.0;
  std::vector<double> x = sine(1.0, 2.0, fs, 10001);
  const std::vector<double> high = sine(0.5, 300.0, fs, 10001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += high[i];
  const Record out = resample({x, fs, 0.0}, 100.0);
  ASSERT_EQ(out.x.size(), 1001u);
  const std::vector<double> expected = sine(1.0, 2.0, 100.0, 1001);
  EXPECT_LT(interior_deviation(out.x, expected, 1.0, 1.0), 1e-5);
}

}  // namespace
}  // namespace monovbi::analysis
