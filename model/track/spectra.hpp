#pragma once
// Track irregularity spectra: the one-sided PSDs S(Ω) of the surfaces' deviations, in the
// conventions of model/track/irregularity.hpp.

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "model/track/profile.hpp"

namespace monovbi {

/// 2π: a wavelength λ (m) is the circular wavenumber Ω = 2π/λ (rad/m).
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// A value a spectrum or a sampling can use as a length, a wavenumber or a density: > 0 and finite.
[[nodiscard]] inline bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

/// FRA (US Federal Railroad Administration) profile or alignment spectrum,
/// S(Ω) = k·A·Ω_c² / (Ω²(Ω² + Ω_c²)) with k = 0.25.
struct FraSpectrum {
  double roughness = 0.0;   ///< A, m²·rad/m (the table's cm²·rad/m × 1e-4)
  double omega_c = 0.8245;  ///< Ω_c, rad/m
  static constexpr double k = 0.25;

  /// Class 1 … 6; the kind picks A_v (vertical profile) or A_a (alignment).
  /// Throws std::invalid_argument for another class.
  static FraSpectrum of_class(int track_class, ProfileKind kind);
  [[nodiscard]] double density(double omega) const;
  [[nodiscard]] double variance(double omega_min, double omega_max) const;  ///< closed form
};

/// ISO 8608 road class, G_d(n) = G_d(n₀)(n/n₀)^−2 in m³ (m²/(cycle/m), one-sided over n
/// in cycle/m, n₀ = 0.1 cycle/m), written over Ω: S(Ω) = G_d(Ω/2π)/(2π).
struct Iso8608Spectrum {
  double g_n0 = 16e-6;               ///< G_d(n₀), m³
  static constexpr double n0 = 0.1;  ///< cycle/m

  /// Class 'A' … 'H' (either case): G_d(n₀) = 16e-6·4^k m³, k = 0 … 7.
  /// Throws std::invalid_argument for another letter.
  static Iso8608Spectrum of_class(char letter);
  [[nodiscard]] double density(double omega) const;
  [[nodiscard]] double variance(double omega_min, double omega_max) const;  ///< closed form
};

/// S(Ω) = α/(Ω^n + β^n), the form the source paper's group uses for track-beam spectra:
/// α in m²/(rad/m)·(rad/m)^n, β in rad/m, n dimensionless.
struct RationalSpectrum {
  double alpha = 0.0, beta = 0.0, n = 0.0;

  /// Throws std::invalid_argument naming the first coefficient that is not finite and > 0.
  static RationalSpectrum make(double alpha, double beta, double n);
  [[nodiscard]] double density(double omega) const;
  /// By Gauss–Legendre quadrature over ln Ω (no closed form for general n).
  [[nodiscard]] double variance(double omega_min, double omega_max) const;
};

struct SpectrumPoint {
  double omega = 0.0;    ///< rad/m, > 0
  double density = 0.0;  ///< m²/(rad/m), ≥ 0
};

/// A user table: log–log (piecewise power-law) interpolation between the points, zero
/// outside them, and zero on a segment with a zero end (a power law cannot reach 0).
struct TabulatedSpectrum {
  std::vector<SpectrumPoint> points;

  /// At least 2 points, Ω finite, > 0 and strictly increasing, S finite and ≥ 0; throws
  /// std::invalid_argument naming the first offending point (1-based).
  static TabulatedSpectrum make(std::vector<SpectrumPoint> points);
  /// Two columns under the header `omega_rad_per_m,psd_m2_per_rad_per_m`; errors
  /// (std::invalid_argument) read "FILE:LINE: reason".
  static TabulatedSpectrum read_csv(const std::filesystem::path& path);
  [[nodiscard]] double density(double omega) const;
  [[nodiscard]] double variance(double omega_min, double omega_max) const;  ///< exact per segment
};

/// Any of the forms above, times a constant factor, with a label that says what it is
/// (for plots, output headers and docs). Spectrum::none() is zero everywhere.
class Spectrum {
 public:
  using Form = std::variant<std::monostate, FraSpectrum, Iso8608Spectrum, RationalSpectrum, TabulatedSpectrum>;

  Spectrum() = default;  ///< none
  Spectrum(Form form, std::string label, double factor = 1.0);
  static Spectrum none() { return {}; }

  /// m²/(rad/m); 0 for Ω ≤ 0 (a one-sided density has no zero-frequency part).
  [[nodiscard]] double density(double omega) const;
  /// m², ∫ S dΩ over [omega_min, omega_max] (0 < omega_min ≤ omega_max).
  [[nodiscard]] double variance(double omega_min, double omega_max) const;
  [[nodiscard]] double rms(double wavelength_min, double wavelength_max) const;  ///< m, over a wavelength band
  [[nodiscard]] bool is_zero() const;
  [[nodiscard]] const std::string& label() const { return label_; }
  [[nodiscard]] const Form& form() const { return form_; }
  [[nodiscard]] double factor() const { return factor_; }

 private:
  Form form_;
  std::string label_ = "none";
  double factor_ = 1.0;
};

/// The named cases a scenario may give for a surface:
///   "none";  "fra-1" … "fra-6" (the kind picks the vertical-profile or the alignment
///   spectrum);  "iso-a" … "iso-h";
///   "irregularity-1": the source paper's steel track-beam spectrum (vertical and lateral),
///     whose coefficients are not published in the text we have. STAND-IN: FRA class 6 of
///     the same kind at half amplitude (PSD × 0.25); replace it with the real α/(Ω^n + β^n)
///     coefficients when they are known;
///   "irregularity-2": vertical FRA class 6; lateral the irregularity-1 stand-in.
/// Throws std::invalid_argument naming an unknown name and listing the known ones.
Spectrum spectrum_by_name(std::string_view name, ProfileKind kind);
/// The names spectrum_by_name accepts, in documentation order.
std::vector<std::string> spectrum_names();

}  // namespace monovbi
