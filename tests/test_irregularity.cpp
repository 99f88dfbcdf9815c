// Track irregularity: spectra and their conventions against the reference check values,
// reproducible spectral-representation samples, the grid interpolant against the exact
// cosine sum, measured profiles from CSV, and the Welch estimate's scaling.
// (The 50-seed statistics are in tests/slow/test_irregularity_statistics.cpp.)

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "analysis/welch.hpp"
#include "model/track/irregularity.hpp"
#include "tests/support/error_message.hpp"
#include "tests/support/sampling_band.hpp"
#include "tests/support/temp_files.hpp"

namespace monovbi {
namespace {

using std::numbers::pi;

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  return testing::write_temp_file("irregularity", name, text);
}

// The message of the std::invalid_argument that `f` throws ("" if it throws none).
template <class F>
std::string error_of(F&& f) {
  return testing::error_message<std::invalid_argument>(std::forward<F>(f));
}

using testing::band;

// Simpson's rule over ln Ω with n (even) panels: an independent check of the closed forms.
double simpson_log(const Spectrum& s, double a, double b, int n = 20000) {
  const double u0 = std::log(a), h = (std::log(b) - u0) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = std::exp(u0 + i * h), f = s.density(w) * w;
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * f;
  }
  return sum * h / 3.0;
}

// ---- spectra

// The check values of docs/irregularity.md: with S one-sided over Ω in rad/m (no factor 2 or 2π),
// the closed-form ∫S dΩ gives FRA class 6 over wavelengths 1–50 m 2.30 mm RMS for both the
// vertical profile and the alignment, 1–30 m 1.64 mm, and class 5 vertical 1–50 m 5.71 mm,
// each within 0.5 %.
TEST(IrregularitySpectrum, FraRmsReproducesTheReferenceCheckValues) {
  struct Case {
    const char* name;
    ProfileKind kind;
    double lambda_max, expected_mm;
  };
  for (const Case& c :
       {Case{"fra-6", ProfileKind::vertical, 50.0, 2.30}, Case{"fra-6", ProfileKind::lateral, 50.0, 2.30},
        Case{"fra-6", ProfileKind::vertical, 30.0, 1.64}, Case{"fra-6", ProfileKind::lateral, 30.0, 1.64},
        Case{"fra-5", ProfileKind::vertical, 50.0, 5.71}}) {
    const double rms_mm = 1e3 * spectrum_by_name(c.name, c.kind).rms(1.0, c.lambda_max);
    EXPECT_NEAR(rms_mm / c.expected_mm, 1.0, 0.005) << c.name << " 1–" << c.lambda_max << " m: " << rms_mm << " mm";
  }
}

// The SI density is the source's formula with A in cm²·rad/m times 1e-4 (cm² → m²):
// class 6 at Ω = 1 rad/m is 0.25·0.0339·Ω_c²/(1 + Ω_c²) cm²/(rad/m). Its closed-form
// variance equals Simpson's rule on the density within 1e-9 for every class and kind.
TEST(IrregularitySpectrum, FraDensityIsInSiUnitsAndItsVarianceIsItsIntegral) {
  const double c2 = 0.8245 * 0.8245;
  EXPECT_NEAR(spectrum_by_name("fra-6", ProfileKind::vertical).density(1.0) / (1e-4 * 0.25 * 0.0339 * c2 / (1 + c2)),
              1.0, 1e-14);
  EXPECT_NEAR(spectrum_by_name("fra-1", ProfileKind::lateral).density(1.0) / (1e-4 * 0.25 * 3.3634 * c2 / (1 + c2)),
              1.0, 1e-14);
  for (int c = 1; c <= 6; ++c)
    for (ProfileKind kind : {ProfileKind::vertical, ProfileKind::lateral}) {
      const Spectrum s(FraSpectrum::of_class(c, kind), "fra");
      EXPECT_NEAR(s.variance(0.1, 7.0) / simpson_log(s, 0.1, 7.0), 1.0, 1e-9) << c;
    }
  EXPECT_NE(error_of([] { (void)FraSpectrum::of_class(7, ProfileKind::vertical); }).find("class 7"), std::string::npos);
}

// ISO 8608 in rad/m: G_d(n₀) = 16e-6·4^k m³ for classes A … H; S(Ω₀ = 2π·0.1) = G_d(n₀)/(2π);
// S ∝ Ω^−2; and ∫S dΩ over a band equals ∫G_d dn = G_d(n₀) n₀² (1/n_a − 1/n_b) over the
// same band in cycle/m (to round-off).
TEST(IrregularitySpectrum, Iso8608ClassesInRadPerMetre) {
  const double omega0 = 2 * pi * 0.1;
  for (int k = 0; k < 8; ++k) {
    const char letter = static_cast<char>('a' + k);
    const double g0 = 16e-6 * std::pow(4.0, k);
    const Spectrum s = spectrum_by_name(fmt::format("iso-{}", letter), ProfileKind::vertical);
    EXPECT_NEAR(s.density(omega0) / (g0 / (2 * pi)), 1.0, 1e-14) << letter;
    EXPECT_NEAR(s.density(2 * omega0) / s.density(omega0), 0.25, 1e-14);
    const double na = 0.02, nb = 1.0;
    EXPECT_NEAR(s.variance(2 * pi * na, 2 * pi * nb) / (g0 * 0.01 * (1 / na - 1 / nb)), 1.0, 1e-13);
    EXPECT_EQ(s.density(1.3), spectrum_by_name(fmt::format("iso-{}", letter), ProfileKind::lateral).density(1.3));
  }
  EXPECT_EQ(Iso8608Spectrum::of_class('C').g_n0, 256e-6);
  EXPECT_NE(error_of([] { (void)Iso8608Spectrum::of_class('I'); }).find("'I'"), std::string::npos);
}

// S(Ω) = α/(Ω^n + β^n): the density is the formula; for n = 2 the quadrature variance equals
// the closed form (α/β)(atan(b/β) − atan(a/β)) within 1e-12; each coefficient that is not
// finite and > 0 is rejected by name.
TEST(IrregularitySpectrum, RationalFormAndItsCoefficientChecks) {
  const Spectrum s(RationalSpectrum::make(2e-6, 0.5, 2.0), "rational");
  EXPECT_DOUBLE_EQ(s.density(1.5), 2e-6 / (1.5 * 1.5 + 0.25));
  const double a = 2 * pi / 50, b = 2 * pi;
  EXPECT_NEAR(s.variance(a, b) / (2e-6 / 0.5 * (std::atan(b / 0.5) - std::atan(a / 0.5))), 1.0, 1e-12);
  const Spectrum s3(RationalSpectrum::make(1e-6, 0.3, 3.5), "rational");
  EXPECT_NEAR(s3.variance(a, b) / simpson_log(s3, a, b), 1.0, 1e-10);
  EXPECT_NE(error_of([] { (void)RationalSpectrum::make(-1.0, 1.0, 2.0); }).find("alpha"), std::string::npos);
  EXPECT_NE(error_of([] { (void)RationalSpectrum::make(1.0, 0.0, 2.0); }).find("beta"), std::string::npos);
  EXPECT_NE(error_of([] { (void)RationalSpectrum::make(1.0, 1.0, NAN); }).find("n must"), std::string::npos);
}

// A table interpolates log–log: between points of a power law C Ω^−3 it reproduces the law
// to 1e-12, and its variance is that law's exact integral; zero outside the table and on a
// segment with a zero end; a table with fewer than 2 points, non-increasing Ω, Ω ≤ 0 or
// S < 0 is rejected naming the point.
TEST(IrregularitySpectrum, TableInterpolatesLogLog) {
  const auto law = [](double w) { return 1e-6 * std::pow(w, -3.0); };
  const Spectrum s(TabulatedSpectrum::make({{0.1, law(0.1)}, {1.0, law(1.0)}, {10.0, law(10.0)}}), "table");
  for (double w : {0.1, 0.17, 0.9, 1.0, 3.3, 10.0}) EXPECT_NEAR(s.density(w) / law(w), 1.0, 1e-12) << w;
  EXPECT_EQ(s.density(0.099), 0.0);
  EXPECT_EQ(s.density(10.01), 0.0);
  EXPECT_NEAR(s.variance(0.2, 5.0) / (1e-6 / 2 * (1 / 0.04 - 1 / 25.0)), 1.0, 1e-12);
  EXPECT_NEAR(s.variance(0.01, 100.0) / (1e-6 / 2 * (1 / 0.01 - 1 / 100.0)), 1.0, 1e-12);  // clipped to the table
  const Spectrum flat(TabulatedSpectrum::make({{1.0, 2e-6}, {2.0, 2e-6}}), "flat");        // p = 0
  EXPECT_NEAR(flat.variance(1.2, 1.7), 2e-6 * 0.5, 1e-18);
  const Spectrum inverse(TabulatedSpectrum::make({{1.0, 2e-6}, {2.0, 1e-6}}), "1/Ω");  // p = −1: the log case
  EXPECT_NEAR(inverse.variance(1.0, 2.0) / (2e-6 * std::log(2.0)), 1.0, 1e-12);
  const Spectrum gap(TabulatedSpectrum::make({{1.0, 1e-6}, {2.0, 0.0}, {3.0, 1e-6}}), "gap");
  EXPECT_EQ(gap.density(1.5), 0.0);
  EXPECT_EQ(gap.density(1.0), 1e-6);
  EXPECT_EQ(gap.variance(1.0, 3.0), 0.0);
  EXPECT_NE(error_of([] { (void)TabulatedSpectrum::make({{1.0, 1.0}}); }).find("at least 2"), std::string::npos);
  EXPECT_NE(error_of([] {
              (void)TabulatedSpectrum::make({{1.0, 1.0}, {1.0, 1.0}});
            }).find("point 2"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              (void)TabulatedSpectrum::make({{0.0, 1.0}, {1.0, 1.0}});
            }).find("point 1"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              (void)TabulatedSpectrum::make({{1.0, 1.0}, {2.0, -1.0}});
            }).find("point 2"),
            std::string::npos);
}

// A table written to CSV and read back gives the same points (17 significant digits are
// exact); each malformed file is rejected with "FILE:LINE: reason" (or "FILE: reason").
TEST(IrregularitySpectrum, TableCsvRoundTripAndErrors) {
  const std::vector<SpectrumPoint> points{{0.12566370614359174, 3.1e-5}, {1.0, 2.5e-7}, {6.283185307179586, 1.0e-9}};
  std::string text = "omega_rad_per_m,psd_m2_per_rad_per_m\n";
  for (const auto& p : points) text += fmt::format("{:.17g},{:.17g}\n", p.omega, p.density);
  const auto table = TabulatedSpectrum::read_csv(write_file("table.csv", text));
  ASSERT_EQ(table.points.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(table.points[i].omega, points[i].omega);
    EXPECT_EQ(table.points[i].density, points[i].density);
  }
  const std::string header = "omega_rad_per_m,psd_m2_per_rad_per_m\n";
  struct Bad {
    const char* name;
    std::string text, expected;
  };
  for (const Bad& bad :
       {Bad{"t_header.csv", "omega,psd\n1,1\n2,1\n", ":1: expected the header line"},
        Bad{"t_columns.csv", header + "1,1\n2\n", ":3: expected 2 comma-separated values"},
        Bad{"t_text.csv", header + "1,1\n2,abc\n", ":3: column 'psd_m2_per_rad_per_m': 'abc' is not a number"},
        Bad{"t_order.csv", header + "2,1\n1,1\n", ":3: omega = 1 does not exceed"},
        Bad{"t_zero.csv", header + "0,1\n1,1\n", ":2: omega must be > 0"},
        Bad{"t_negative.csv", header + "1,1\n2,-1\n", ":3: the PSD must be ≥ 0"},
        Bad{"t_short.csv", header + "1,1\n", ": 1 data rows"}, Bad{"t_empty.csv", "", ": the file is empty"}}) {
    const auto path = write_file(bad.name, bad.text);
    const std::string message = error_of([&] { (void)TabulatedSpectrum::read_csv(path); });
    EXPECT_NE(message.find(path.string() + bad.expected), std::string::npos) << bad.name << ": " << message;
  }
  EXPECT_NE(error_of([] {
              (void)TabulatedSpectrum::read_csv("/nonexistent/table.csv");
            }).find("/nonexistent/table.csv: cannot open"),
            std::string::npos);
}

// The named cases: fra-c picks A_v or A_a by kind; irregularity-1 is 0.25 × FRA class 6
// of the same kind (half amplitude), labelled STAND-IN; irregularity-2 is FRA class 6 for
// the vertical profile and the stand-in for the lateral one; none is zero; every listed
// name resolves.
TEST(IrregularitySpectrum, NamedCases) {
  const double w = 0.7;
  const auto fra = [&](int c, ProfileKind k) { return FraSpectrum::of_class(c, k).density(w); };
  EXPECT_EQ(spectrum_by_name("fra-1", ProfileKind::vertical).density(w), fra(1, ProfileKind::vertical));
  EXPECT_EQ(spectrum_by_name("fra-1", ProfileKind::lateral).density(w), fra(1, ProfileKind::lateral));
  EXPECT_NE(fra(1, ProfileKind::vertical), fra(1, ProfileKind::lateral));  // A_v = 1.2107, A_a = 3.3634
  for (ProfileKind k : {ProfileKind::vertical, ProfileKind::lateral}) {
    const Spectrum one = spectrum_by_name("irregularity-1", k);
    EXPECT_EQ(one.density(w), 0.25 * fra(6, k));
    EXPECT_NE(one.label().find("STAND-IN"), std::string::npos);
    EXPECT_NEAR(one.rms(1.0, 50.0) / spectrum_by_name("fra-6", k).rms(1.0, 50.0), 0.5, 1e-14);
  }
  EXPECT_EQ(spectrum_by_name("irregularity-2", ProfileKind::vertical).density(w), fra(6, ProfileKind::vertical));
  EXPECT_EQ(spectrum_by_name("irregularity-2", ProfileKind::vertical).label().find("STAND-IN"), std::string::npos);
  EXPECT_EQ(spectrum_by_name("irregularity-2", ProfileKind::lateral).density(w),
            spectrum_by_name("irregularity-1", ProfileKind::lateral).density(w));
  EXPECT_TRUE(spectrum_by_name("none", ProfileKind::vertical).is_zero());
  EXPECT_EQ(spectrum_by_name("none", ProfileKind::lateral).variance(0.1, 10.0), 0.0);
  for (const auto& name : spectrum_names())
    EXPECT_EQ(spectrum_by_name(name, ProfileKind::lateral).is_zero(), name == "none") << name;
  EXPECT_EQ(spectrum_names().size(), 1u + 6u + 8u + 2u);
}

// An unknown name throws std::invalid_argument that quotes it and lists the known names.
TEST(IrregularitySpectrum, UnknownNameIsRejectedByName) {
  for (const char* name : {"fra-7", "FRA-6", "iso-i", "irregularity-3", ""}) {
    const std::string message = error_of([&] { (void)spectrum_by_name(name, ProfileKind::vertical); });
    EXPECT_NE(message.find(fmt::format("'{}'", name)), std::string::npos) << message;
    EXPECT_NE(message.find("irregularity-2"), std::string::npos) << message;
  }
}

// ---- sampling

// Portability of the phases: the standard fixes mt19937_64's sequence (10000th output of
// the default seed = 9981545732273789042); unit_interval is exactly (raw >> 11)·2⁻⁵³;
// the first phases of seed 1 are pinned bit for bit (a platform that draws others fails
// here); and the FRA 6 sample of seed 1 at x = 12.345 m is pinned to 1e-15 m (its cosines
// come from the platform's libm, which may differ in the last bit).
TEST(IrregularitySampling, PhasesArePortable) {
  std::mt19937_64 reference;
  reference.discard(9999);
  EXPECT_EQ(reference(), 9981545732273789042ULL);
  EXPECT_EQ(unit_interval(0), 0.0);
  EXPECT_EQ(unit_interval(~0ULL), 1.0 - 0x1p-53);
  EXPECT_EQ(unit_interval(1ULL << 11), 0x1p-53);
  EXPECT_EQ(stream_seed(1, 1), 16860738450190168606ULL);
  const auto vertical = random_phases(1, static_cast<std::uint64_t>(IrregularityStream::vertical), 3);
  EXPECT_EQ(vertical[0], 0x1.55d128ced2f16p+2);
  EXPECT_EQ(vertical[1], 0x1.fe408ab7a7d3dp+0);
  EXPECT_EQ(vertical[2], 0x1.0057709a81c8ap+2);
  const auto lateral = random_phases(1, static_cast<std::uint64_t>(IrregularityStream::lateral), 3);
  EXPECT_EQ(lateral[0], 0x1.34afd84590df9p+2);
  SamplingSpec s;
  s.x_end = 100.0;
  const SpectralProfile sample(spectrum_by_name("fra-6", ProfileKind::vertical), s, 1, 1);
  EXPECT_NEAR(sample.exact(12.345).value, -8.53250093000296e-4, 1e-15);
  EXPECT_NEAR(sample.exact(12.345).slope, 7.5928808965607835e-4, 1e-15);
  for (double p : random_phases(7, 1, 10000)) {
    ASSERT_GE(p, 0.0);
    ASSERT_LT(p, 2 * pi);
  }
}

// Same seed and stream → bit-identical components and profile (value, slope, curvature
// compared with ==) at 2000 stations, on and off the grid; another seed or another stream
// → other phases, uncorrelated with the first: |ρ(cos φ, cos ψ)| < 0.1 over the 2000
// components (4.5 standard deviations), and a profile that differs everywhere.
TEST(IrregularitySampling, SameSeedSameProfileDifferentSeedsDiffer) {
  const Spectrum fra6 = spectrum_by_name("fra-6", ProfileKind::vertical);
  const SamplingSpec s = band(1.0, 50.0, 1000.0);
  const SpectralProfile a(fra6, s, 42, 1), b(fra6, s, 42, 1), other_seed(fra6, s, 43, 1), other_stream(fra6, s, 42, 2);
  EXPECT_EQ(a.components().phase, b.components().phase);
  EXPECT_EQ(a.components().amplitude, b.components().amplitude);
  for (int i = 0; i < 2000; ++i) {
    const double x = -5.0 + 1010.0 * i / 1999.0;  // ends outside the grid: the exact sum
    const ProfilePoint p = a.at(x), q = b.at(x);
    ASSERT_EQ(p.value, q.value);
    ASSERT_EQ(p.slope, q.slope);
    ASSERT_EQ(p.curvature, q.curvature);
    ASSERT_NE(p.value, other_seed.at(x).value);
    ASSERT_NE(p.value, other_stream.at(x).value);
  }
  const auto correlation = [](const std::vector<double>& u, const std::vector<double>& v) {
    double uu = 0, vv = 0, uv = 0;
    for (std::size_t k = 0; k < u.size(); ++k)
      uu += std::cos(u[k]) * std::cos(u[k]), vv += std::cos(v[k]) * std::cos(v[k]),
          uv += std::cos(u[k]) * std::cos(v[k]);
    return uv / std::sqrt(uu * vv);
  };
  const auto& phase = a.components().phase;
  EXPECT_LT(std::abs(correlation(phase, other_seed.components().phase)), 0.1);
  EXPECT_LT(std::abs(correlation(phase, other_stream.components().phase)), 0.1);
}

// Midpoint frequencies: the sample's variance Σ a_k²/2 (the same for every seed) equals the
// closed-form variance of FRA class 6 over 1–50 m within 1e-4 (N = 2000), and the
// frequencies are the bin midpoints of [2π/50, 2π] rad/m.
TEST(IrregularitySampling, ComponentVarianceIsTheTargetVariance) {
  const Spectrum fra6 = spectrum_by_name("fra-6", ProfileKind::vertical);
  const SamplingSpec s = band(1.0, 50.0, 100.0);
  const auto c = SpectralComponents::make(fra6, s, 1, 1);
  ASSERT_EQ(c.omega.size(), 2000u);
  const double d = (2 * pi - 2 * pi / 50) / 2000;
  EXPECT_NEAR(c.omega.front(), 2 * pi / 50 + d / 2, 1e-15);
  EXPECT_NEAR(c.omega.back(), 2 * pi - d / 2, 1e-13);
  EXPECT_NEAR(c.variance() / fra6.variance(2 * pi / 50, 2 * pi), 1.0, 1e-4);
  EXPECT_NEAR(s.period(), 2 * pi / d, 1e-9);
}

// The exact cosine sum's analytic slope and curvature match central differences of its
// value and slope (step 1e-4 m) within 1e-6 of each quantity's RMS.
TEST(IrregularitySampling, ExactSumDerivativesMatchFiniteDifferences) {
  const Spectrum fra6 = spectrum_by_name("fra-6", ProfileKind::vertical);
  const auto c = SpectralComponents::make(fra6, band(1.0, 50.0, 100.0), 3, 1);
  double slope_ms = 0, curv_ms = 0;
  for (std::size_t k = 0; k < c.omega.size(); ++k) {
    slope_ms += 0.5 * std::pow(c.amplitude[k] * c.omega[k], 2);
    curv_ms += 0.5 * std::pow(c.amplitude[k] * c.omega[k] * c.omega[k], 2);
  }
  const double e = 1e-4;
  for (double x : {0.0, 3.7, 41.2, 99.9}) {
    const ProfilePoint p = c.exact(x), plus = c.exact(x + e), minus = c.exact(x - e);
    EXPECT_NEAR(p.slope, (plus.value - minus.value) / (2 * e), 1e-6 * std::sqrt(slope_ms)) << x;
    EXPECT_NEAR(p.curvature, (plus.slope - minus.slope) / (2 * e), 1e-6 * std::sqrt(curv_ms)) << x;
  }
}

// The grid interpolant (quintic Hermite, 8 intervals per λ_min) against the exact sum at
// 5000 random stations over 500 m: value error < 1e-4 of the RMS (measured ~1e-8), slope
// and curvature errors < 1e-3 of their RMS; for FRA 6 and for a white table spectrum (the
// worst case: all the variance at the shortest wavelengths). Its own slope matches central
// differences of its value.
TEST(IrregularitySampling, GridInterpolantMatchesTheExactSum) {
  const Spectrum white(TabulatedSpectrum::make({{0.05, 1e-6}, {20.0, 1e-6}}), "white");
  for (const Spectrum& spectrum : {spectrum_by_name("fra-6", ProfileKind::vertical), white}) {
    const SpectralProfile p(spectrum, band(1.0, 50.0, 500.0), 5, 1);
    const auto& c = p.components();
    double value_ms = 0, slope_ms = 0, curv_ms = 0;
    for (std::size_t k = 0; k < c.omega.size(); ++k) {
      value_ms += 0.5 * c.amplitude[k] * c.amplitude[k];
      slope_ms += 0.5 * std::pow(c.amplitude[k] * c.omega[k], 2);
      curv_ms += 0.5 * std::pow(c.amplitude[k] * c.omega[k] * c.omega[k], 2);
    }
    std::mt19937_64 engine(11);
    double e0 = 0, e1 = 0, e2 = 0, fd = 0;
    for (int i = 0; i < 5000; ++i) {
      const double x = 500.0 * unit_interval(engine());
      const ProfilePoint g = p.at(x), ex = p.exact(x);
      e0 = std::max(e0, std::abs(g.value - ex.value));
      e1 = std::max(e1, std::abs(g.slope - ex.slope));
      e2 = std::max(e2, std::abs(g.curvature - ex.curvature));
      if (i < 200 && x > 1e-3 && x < 500.0 - 1e-3)
        fd = std::max(fd, std::abs(g.slope - (p.at(x + 1e-5).value - p.at(x - 1e-5).value) / 2e-5));
    }
    const double r0 = e0 / std::sqrt(value_ms), r1 = e1 / std::sqrt(slope_ms), r2 = e2 / std::sqrt(curv_ms);
    std::printf("[ measured ] %s, h = %.4g m: max error / RMS: value %.2e, slope %.2e, curvature %.2e\n",
                spectrum.label().c_str(), p.grid_spacing(), r0, r1, r2);
    EXPECT_LT(r0, 1e-4);
    EXPECT_LT(r1, 1e-3);
    EXPECT_LT(r2, 1e-3);
    EXPECT_LT(fd / std::sqrt(slope_ms), 1e-5);
  }
}

// C²: at interior grid nodes the interpolant's value, slope and curvature just left and just
// right of the node agree to round-off (1e-9 of the RMS of each), and equal the exact sum
// at the node.
TEST(IrregularitySampling, GridInterpolantIsTwiceContinuouslyDifferentiable) {
  const SpectralProfile p(spectrum_by_name("fra-6", ProfileKind::vertical), band(1.0, 50.0, 100.0), 9, 1);
  const double h = p.grid_spacing();
  ASSERT_NEAR(h, 1.0 / 8, 1e-12);
  for (int j : {1, 17, 400, 799}) {
    const double node = j * h;
    const ProfilePoint left = p.at(std::nextafter(node, -1e9)), right = p.at(std::nextafter(node, 1e9)),
                       exact = p.exact(node);
    EXPECT_NEAR(left.value, right.value, 1e-9 * 2.3e-3);
    EXPECT_NEAR(left.slope, right.slope, 1e-9 * 2e-3);
    EXPECT_NEAR(left.curvature, right.curvature, 1e-9 * 4e-3);
    EXPECT_NEAR(right.value, exact.value, 1e-12);
    EXPECT_NEAR(right.curvature, exact.curvature, 1e-11);
  }
  EXPECT_EQ(p.at(-1.0).value, p.exact(-1.0).value);  // off the grid: the exact sum
  EXPECT_EQ(p.at(100.5).slope, p.exact(100.5).slope);
}

// Bad sampling input is rejected naming the field: λ_min ≥ λ_max, a non-positive
// wavelength, no components, an empty or reversed station range, a range longer than the
// period 2π/ΔΩ (with the number of components it would need), a grid under 2 per λ_min.
TEST(IrregularitySampling, BadSamplingIsRejectedNamingTheField) {
  const Spectrum fra6 = spectrum_by_name("fra-6", ProfileKind::vertical);
  const auto message = [&](auto change) {
    SamplingSpec s = band(1.0, 50.0, 100.0);
    change(s);
    return error_of([&] { (void)SpectralProfile(fra6, s, 1, 1); });
  };
  EXPECT_NE(message([](SamplingSpec& s) { s.wavelength_min = 50.0; }).find("wavelength_min (50 m) must be less"),
            std::string::npos);
  EXPECT_NE(message([](SamplingSpec& s) { s.wavelength_min = -1.0; }).find("wavelength_min must be"),
            std::string::npos);
  EXPECT_NE(message([](SamplingSpec& s) { s.wavelength_max = INFINITY; }).find("wavelength_max must be"),
            std::string::npos);
  EXPECT_NE(message([](SamplingSpec& s) { s.components = 0; }).find("components"), std::string::npos);
  EXPECT_NE(message([](SamplingSpec& s) { s.x_end = 0.0; }).find("x_start < x_end"), std::string::npos);
  EXPECT_NE(message([](SamplingSpec& s) { s.grid_intervals_per_wavelength = 1; }).find("grid_intervals_per_wavelength"),
            std::string::npos);
  const std::string too_long = message([](SamplingSpec& s) { s.x_end = 3000.0; });
  EXPECT_NE(too_long.find("longer than the sample's period"), std::string::npos) << too_long;
  EXPECT_NE(too_long.find("at least 2940"), std::string::npos) << too_long;  // 3000·(2π − 2π/50)/2π
  EXPECT_EQ(message([](SamplingSpec& s) { s.x_end = 2040.0; }), "");         // period 2040.8 m
}

// Cost of one evaluation (value and slope, curvature included) on the grid interpolant,
// over stations spread along 1000 m as the tyres of a train spread: measured, printed, and
// checked only loosely (< 1 µs) so that a sanitizer build passes.
TEST(IrregularitySampling, EvaluationCost) {
  const SpectralProfile p(spectrum_by_name("fra-6", ProfileKind::vertical), band(1.0, 50.0, 1000.0), 1, 1);
  constexpr int n = 2'000'000;
  double sink = 0.0, x = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    x += 61.803398875;  // a large irrational stride: no cache-friendly walk
    if (x >= 1000.0) x -= 1000.0;
    const ProfilePoint q = p.at(x);
    sink += q.value + q.slope;
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / n;
  std::printf("[ measured ] grid interpolant: %.1f ns per evaluation (value, slope, curvature); sink %g\n", ns, sink);
  EXPECT_LT(ns, 1000.0);
}

// ---- measured profiles

// CSV round trip: x, vertical, lateral written with 17 digits and read back; each spline
// passes through its points exactly, has zero curvature at the ends (natural), is C² at
// the knots (left and right limits within 1e-10), reproduces a straight line exactly,
// approximates r = 1 mm·sin(2πx/5) from 0.1 m spacing within 1e-3 of the amplitude in the
// interior, and its slope matches central differences; outside the range it holds the end value.
TEST(MeasuredProfile, CsvRoundTrip) {
  std::string text = "x,vertical,lateral\n";
  std::vector<double> xs;
  for (int i = 0; i <= 200; ++i) {
    const double x = -3.0 + 0.1 * i + (i % 3 == 1 ? 0.013 : 0.0);  // slightly irregular spacing
    xs.push_back(x);
    text += fmt::format("{:.17g}, {:.17g}, {:.17g}\n", x, 1e-3 * std::sin(2 * pi * x / 5.0), 2e-4 * x - 1e-4);
  }
  const auto path = write_file("measured.csv", text + "\n");
  const MeasuredProfiles m = read_measured_profiles(path);
  const TrackIrregularity track = TrackIrregularity::measured(m);
  EXPECT_EQ(m.vertical->x_min(), xs.front());
  EXPECT_EQ(m.vertical->x_max(), xs.back());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    EXPECT_NEAR(m.vertical->at(xs[i]).value, 1e-3 * std::sin(2 * pi * xs[i] / 5.0), 1e-18);
    EXPECT_NEAR(track.lateral(xs[i]).value, 2e-4 * xs[i] - 1e-4, 1e-18);
  }
  EXPECT_NEAR(m.vertical->at(xs.front()).curvature, 0.0, 1e-15);
  EXPECT_NEAR(m.vertical->at(xs.back()).curvature, 0.0, 1e-15);
  for (double x : {-1.7777, 0.5, 12.34}) {
    const ProfilePoint l = m.lateral->at(x);
    EXPECT_NEAR(l.value, 2e-4 * x - 1e-4, 1e-17);
    EXPECT_NEAR(l.slope, 2e-4, 1e-15);
    EXPECT_NEAR(l.curvature, 0.0, 1e-13);
    const ProfilePoint v = m.vertical->at(x);
    EXPECT_NEAR(v.value, 1e-3 * std::sin(2 * pi * x / 5.0), 1e-6);
    EXPECT_NEAR(v.slope, (m.vertical->at(x + 1e-6).value - m.vertical->at(x - 1e-6).value) / 2e-6, 1e-8);
    EXPECT_NEAR(v.curvature, (m.vertical->at(x + 1e-6).slope - m.vertical->at(x - 1e-6).slope) / 2e-6, 1e-5);
  }
  for (std::size_t i = 1; i + 1 < xs.size(); i += 37) {
    const ProfilePoint l = m.vertical->at(std::nextafter(xs[i], -1e9)), r = m.vertical->at(std::nextafter(xs[i], 1e9));
    EXPECT_NEAR(l.value, r.value, 1e-12);
    EXPECT_NEAR(l.slope, r.slope, 1e-10);
    EXPECT_NEAR(l.curvature, r.curvature, 1e-10);
  }
  const ProfilePoint before = m.vertical->at(-10.0), after = m.lateral->at(100.0);
  EXPECT_EQ(before.value, m.vertical->at(xs.front()).value);
  EXPECT_EQ(before.slope, 0.0);
  EXPECT_EQ(after.value, m.lateral->at(xs.back()).value);
  EXPECT_EQ(track.stabilising(0.5).value, track.lateral(0.5).value);
}

// Every malformed measured-profile CSV is rejected with an error that names the file and
// the line and says why: wrong header, wrong number of columns, a non-numeric or non-finite
// value, x equal to or below the previous row's, fewer than 4 rows, an empty or missing file.
TEST(MeasuredProfile, CsvErrorsNameTheFileAndLine) {
  const std::string h = "x,vertical,lateral\n", rows = "0,0,0\n1,0,0\n2,0,0\n";
  struct Bad {
    const char* name;
    std::string text, expected;
  };
  for (const Bad& bad :
       {Bad{"m_header.csv", "x,z,y\n" + rows, ":1: expected the header line 'x,vertical,lateral', found 'x,z,y'"},
        Bad{"m_columns.csv", h + rows + "3,0\n", ":5: expected 3 comma-separated values (x,vertical,lateral), found 2"},
        Bad{"m_extra.csv", h + rows + "3,0,0,0\n", ":5: expected 3 comma-separated values"},
        Bad{"m_text.csv", h + rows + "3,1e-3,left\n", ":5: column 'lateral': 'left' is not a number"},
        Bad{"m_partial.csv", h + "0,0,0\n1,2mm,0\n" + rows, ":3: column 'vertical': '2mm' is not a number"},
        Bad{"m_blankfield.csv", h + rows + "3,,0\n", ":5: column 'vertical': '' is not a number"},
        Bad{"m_nan.csv", h + rows + "3,nan,0\n", ":5: column 'vertical': 'nan' is not a finite number"},
        Bad{"m_equal.csv", h + rows + "2,0,0\n", ":5: x = 2 does not exceed the previous row's 2"},
        Bad{"m_decreasing.csv", h + "\n" + rows + "1.5,0,0\n", ":6: x = 1.5 does not exceed"},
        Bad{"m_short.csv", h + rows, ": 3 data rows; a measured profile needs at least 4"},
        Bad{"m_empty.csv", "\n\n", ": the file is empty; expected the header line 'x,vertical,lateral'"}}) {
    const auto path = write_file(bad.name, bad.text);
    const std::string message = error_of([&] { (void)read_measured_profiles(path); });
    EXPECT_NE(message.find(path.string() + bad.expected), std::string::npos) << bad.name << ": " << message;
  }
  const std::string missing = error_of([] { (void)read_measured_profiles("/nonexistent/profile.csv"); });
  EXPECT_NE(missing.find("/nonexistent/profile.csv: cannot open"), std::string::npos) << missing;
  // Accepted: CRLF line ends, a UTF-8 BOM, spaces around fields, a leading '+'.
  const auto ok =
      write_file("m_ok.csv", "\xEF\xBB\xBFx, vertical ,lateral\r\n0,0,0\r\n1,+1e-3,0\r\n2,0,0\r\n3,0,0\r\n");
  EXPECT_NEAR(read_measured_profiles(ok).vertical->at(1.0).value, 1e-3, 1e-18);
}

// ---- the track

// "none": a default TrackIrregularity and one sampled from two "none" spectra are zero
// (value, slope, curvature exactly 0) on every surface at every station, and hold no profile.
TEST(TrackIrregularity, NoneIsZeroEverywhere) {
  const Spectrum none = spectrum_by_name("none", ProfileKind::vertical);
  for (const TrackIrregularity& t : {TrackIrregularity{}, TrackIrregularity::sample(none, none, 1, band(1, 50, 100))}) {
    EXPECT_TRUE(t.is_smooth());
    for (double x : {-20.0, 0.0, 33.3, 1e4})
      for (const ProfilePoint& p : {t.vertical(x), t.lateral(x), t.stabilising(x)}) {
        EXPECT_EQ(p.value, 0.0);
        EXPECT_EQ(p.slope, 0.0);
        EXPECT_EQ(p.curvature, 0.0);
      }
  }
  const SpectralProfile zero(none, band(1, 50, 100), 1, 1);
  EXPECT_EQ(zero.at(12.0).value, 0.0);
}

// The stabilising surfaces read the guide surfaces' lateral profile unless given their
// own: then an independent stream (different values), or nothing (smooth). Vertical and
// lateral samples of one seed differ (streams 1 and 2); "none" vertical keeps the lateral one.
TEST(TrackIrregularity, StabilisingFollowsGuideUnlessGivenItsOwn) {
  const Spectrum v = spectrum_by_name("fra-6", ProfileKind::vertical),
                 l = spectrum_by_name("fra-6", ProfileKind::lateral);
  const SamplingSpec s = band(1.0, 50.0, 200.0);
  const TrackIrregularity same = TrackIrregularity::sample(v, l, 7, s);
  const TrackIrregularity own = TrackIrregularity::sample(v, l, 7, s, l);
  const TrackIrregularity smooth_stab = TrackIrregularity::sample(v, l, 7, s, Spectrum::none());
  const TrackIrregularity lateral_only = TrackIrregularity::sample(Spectrum::none(), l, 7, s);
  for (double x : {1.0, 55.5, 150.0}) {
    EXPECT_EQ(same.stabilising(x).value, same.lateral(x).value);
    EXPECT_EQ(own.lateral(x).value, same.lateral(x).value);
    EXPECT_NE(own.stabilising(x).value, own.lateral(x).value);
    EXPECT_EQ(smooth_stab.stabilising(x).value, 0.0);
    EXPECT_NE(same.vertical(x).value, same.lateral(x).value);
    EXPECT_EQ(lateral_only.vertical(x).value, 0.0);
    EXPECT_EQ(lateral_only.lateral(x).value, same.lateral(x).value);
  }
  const auto profile =
      std::make_shared<const SplineProfile>(std::vector<double>{0, 1, 2}, std::vector<double>{0, 1, 0});
  EXPECT_EQ(TrackIrregularity(nullptr, profile).stabilising(1.0).value, 1.0);
  EXPECT_EQ(TrackIrregularity(nullptr, profile, nullptr).stabilising(1.0).value, 0.0);
}

// ---- Welch

// Scaling: a cosine of amplitude a at a bin frequency gives Σ S·ΔΩ = a²/2 within 0.5 %
// (Parseval, one-sided, rad/m) with its peak at that bin; white noise of variance σ² sampled
// at dx gives the level σ² dx/π (one-sided over Ω) within 5 % averaged over the bins.
TEST(WelchPsd, ScalingInRadPerMetre) {
  const double dx = 0.25, a = 2e-3;
  const std::size_t m = 512;
  const double omega = 2 * pi * 37 / (m * dx);  // bin 37
  std::vector<double> x(20 * m);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = a * std::cos(omega * dx * static_cast<double>(i) + 0.3);
  const PsdEstimate e = welch_psd(x, dx, m);
  ASSERT_EQ(e.omega.size(), m / 2 + 1);
  EXPECT_NEAR(e.bin_width(), 2 * pi / (m * dx), 1e-14);
  double total = 0.0;
  std::size_t peak = 0;
  for (std::size_t b = 0; b < e.density.size(); ++b) {
    total += e.density[b] * e.bin_width();
    if (e.density[b] > e.density[peak]) peak = b;
  }
  EXPECT_EQ(peak, 37u);
  EXPECT_NEAR(total / (a * a / 2), 1.0, 0.005);

  std::mt19937_64 engine(3);
  std::vector<double> noise(200 * m);
  for (double& v : noise) v = (unit_interval(engine()) - 0.5) * std::sqrt(12.0);  // variance 1
  const PsdEstimate w = welch_psd(noise, dx, m);
  double level = 0.0;
  for (std::size_t b = 1; b + 1 < w.density.size(); ++b) level += w.density[b];
  level /= static_cast<double>(w.density.size() - 2);
  EXPECT_NEAR(level / (dx / pi), 1.0, 0.05);
}

// Bad arguments: dx ≤ 0, a segment under 8 samples or longer than the data.
TEST(WelchPsd, RejectsBadArguments) {
  const std::vector<double> x(100, 1.0);
  EXPECT_NE(error_of([&] { (void)welch_psd(x, 0.0, 16); }).find("dx"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)welch_psd(x, 0.1, 4); }).find("segment length"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)welch_psd(x, 0.1, 101); }).find("segment length"), std::string::npos);
}

}  // namespace
}  // namespace monovbi
