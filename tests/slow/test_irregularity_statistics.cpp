// Track irregularity samples over many seeds (label "slow"): the RMS of the spectral-
// representation samples against the check values of docs/irregularity.md, and the Welch estimate
// against the target spectrum, each averaged over 50 seeds.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "analysis/welch.hpp"
#include "model/track/irregularity.hpp"
#include "tests/support/sampling_band.hpp"

namespace monovbi {
namespace {

using std::numbers::pi;
constexpr int seeds = 50;

using testing::band;

// Uniform samples of a profile on [0, length] at spacing dx (the last one at length).
std::vector<double> samples(const Profile& p, double length, double dx) {
  const auto n = static_cast<std::size_t>(std::llround(length / dx));
  std::vector<double> r(n + 1);
  for (std::size_t i = 0; i <= n; ++i) r[i] = p.at(static_cast<double>(i) * dx).value;
  return r;
}

// Mean square of uniform samples r[0 … n] (trapezoid rule over the stations they span).
double mean_square(const std::vector<double>& r, std::size_t n) {
  double sum = 0.0;
  for (std::size_t i = 0; i <= n; ++i) sum += (i == 0 || i == n ? 0.5 : 1.0) * r[i] * r[i];
  return sum / static_cast<double>(n);
}

// The RMS of a 2000 m sample (N = 2000 components, default grid), averaged over seeds
// 1 … 50, lies within 2 % of the check values of docs/irregularity.md: FRA class 6 over wavelengths
// 1–50 m 2.30 mm, for the vertical profile and for the alignment (lateral stream);
// 1–30 m 1.64 mm (both); class 5 vertical over 1–50 m 5.71 mm. (2000 m is nearly one period
// 2π/ΔΩ ≈ 2040 m, over which a midpoint-frequency sample's mean square hardly depends on
// the seed: this checks amplitudes and conventions, not luck.) Over the first 500 m, a
// realistic run, the 50-seed mean of the mean square lies within 3 standard errors
// (estimated from the same 50 seeds) of the target variance: no bias on short tracks.
TEST(IrregularityStatistics, SampleRmsOverFiftySeedsMatchesTheCheckValues) {
  struct Case {
    const char* name;
    ProfileKind kind;
    double lambda_max, expected_mm;
  };
  const double length = 2000.0, dx = 0.125;
  const std::size_t n_full = 16000, n_1000 = 8000, n_500 = 4000;
  for (const Case& c :
       {Case{"fra-6", ProfileKind::vertical, 50.0, 2.30}, Case{"fra-6", ProfileKind::lateral, 50.0, 2.30},
        Case{"fra-6", ProfileKind::vertical, 30.0, 1.64}, Case{"fra-6", ProfileKind::lateral, 30.0, 1.64},
        Case{"fra-5", ProfileKind::vertical, 50.0, 5.71}}) {
    const Spectrum spectrum = spectrum_by_name(c.name, c.kind);
    const auto stream = static_cast<std::uint64_t>(c.kind == ProfileKind::vertical ? IrregularityStream::vertical
                                                                                   : IrregularityStream::lateral);
    const double target = spectrum.variance(2 * pi / c.lambda_max, 2 * pi);
    double rms_full = 0.0, rms_1000 = 0.0, ms_500 = 0.0, ms2_500 = 0.0, lowest = INFINITY, highest = 0.0;
    for (int seed = 1; seed <= seeds; ++seed) {
      const SpectralProfile p(spectrum, band(1.0, c.lambda_max, length), static_cast<std::uint64_t>(seed), stream);
      const auto r = samples(p, length, dx);
      const double rms_mm = 1e3 * std::sqrt(mean_square(r, n_full)), ms = mean_square(r, n_500);
      rms_full += rms_mm / seeds;
      rms_1000 += 1e3 * std::sqrt(mean_square(r, n_1000)) / seeds;
      ms_500 += ms / seeds;
      ms2_500 += ms * ms / seeds;
      lowest = std::min(lowest, rms_mm);
      highest = std::max(highest, rms_mm);
    }
    const double standard_error = std::sqrt((ms2_500 - ms_500 * ms_500) / (seeds - 1));
    const char* kind = c.kind == ProfileKind::vertical ? "vertical" : "lateral";
    std::printf(
        "[ measured ] %s %s 1–%g m, %d seeds: mean RMS over 2000 m %.4f mm (%+.2f %%; seeds %.3f–%.3f), "
        "over 1000 m %.4f mm (%+.2f %%); 500 m mean square %+.2f %% ± %.2f %% (1 s.e.); target %.2f mm\n",
        c.name, kind, c.lambda_max, seeds, rms_full, 100 * (rms_full / c.expected_mm - 1), lowest, highest, rms_1000,
        100 * (rms_1000 / c.expected_mm - 1), 100 * (ms_500 / target - 1), 100 * standard_error / target,
        c.expected_mm);
    EXPECT_NEAR(rms_full / c.expected_mm, 1.0, 0.02) << c.name << " " << kind << " 1–" << c.lambda_max << " m";
    EXPECT_LT(std::abs(ms_500 - target), 3 * standard_error) << c.name << " " << kind << " 1–" << c.lambda_max << " m";
  }
}

// The Welch estimate (Hann, 50 % overlap, 400 m segments of a 2000 m sample at 0.25 m),
// averaged over seeds 1 … 50, lies within ±1 dB of the target S(Ω) at every bin from one
// bin above 2π/λ_max to one bin below 2π/λ_min (λ = 1–50 m), for FRA class 6 (vertical
// and alignment streams) and for ISO 8608 class C (a different slope).
TEST(IrregularityStatistics, WelchEstimateOverFiftySeedsWithinOneDecibel) {
  const double length = 2000.0, dx = 0.25;
  const std::size_t segment = 1600;
  const SamplingSpec s = band(1.0, 50.0, length);
  struct Case {
    const char* name;
    ProfileKind kind;
  };
  for (const Case& c : {Case{"fra-6", ProfileKind::vertical}, Case{"fra-6", ProfileKind::lateral},
                        Case{"iso-c", ProfileKind::vertical}}) {
    const Spectrum spectrum = spectrum_by_name(c.name, c.kind);
    const auto stream = static_cast<std::uint64_t>(c.kind == ProfileKind::vertical ? IrregularityStream::vertical
                                                                                   : IrregularityStream::lateral);
    PsdEstimate mean;
    for (int seed = 1; seed <= seeds; ++seed) {
      const SpectralProfile p(spectrum, s, static_cast<std::uint64_t>(seed), stream);
      const PsdEstimate e = welch_psd(samples(p, length, dx), dx, segment);
      if (mean.omega.empty()) mean = PsdEstimate{e.omega, std::vector<double>(e.density.size(), 0.0)};
      for (std::size_t b = 0; b < e.density.size(); ++b) mean.density[b] += e.density[b] / seeds;
    }
    const double width = mean.bin_width();
    double worst = 0.0, worst_omega = 0.0, sum_db = 0.0;
    int bins = 0;
    for (std::size_t b = 0; b < mean.omega.size(); ++b) {
      const double w = mean.omega[b];
      if (w < s.omega_min() + width || w > s.omega_max() - width) continue;
      const double db = 10.0 * std::log10(mean.density[b] / spectrum.density(w));
      EXPECT_LT(std::abs(db), 1.0) << c.name << " at Ω = " << w << " rad/m";
      if (std::abs(db) > std::abs(worst)) worst = db, worst_omega = w;
      sum_db += db;
      ++bins;
    }
    std::printf("[ measured ] Welch, %s %s, %d seeds: %d bins, worst %+.2f dB at Ω = %.4f rad/m, mean %+.3f dB\n",
                c.name, c.kind == ProfileKind::vertical ? "vertical" : "lateral", seeds, bins, worst, worst_omega,
                sum_db / bins);
    EXPECT_GT(bins, 350);
  }
}

}  // namespace
}  // namespace monovbi
