#pragma once
// Random profiles sampled from a spectrum: the seeded phase streams, the spectral-
// representation sum and its tabulated, interpolated profile.

#include <cstdint>
#include <vector>

#include "model/track/profile.hpp"
#include "model/track/spectra.hpp"

namespace monovbi {

/// Wavelength band, number of components and interpolation grid of a random sample.
struct SamplingSpec {
  double wavelength_min = 1.0;   ///< m
  double wavelength_max = 50.0;  ///< m
  int components = 2000;
  /// m: stations the interpolation grid covers (outside it the profile falls back to the
  /// exact cosine sum: correct, but ~2000 cosines per call). Its length must not exceed the
  /// sample's period 2π/ΔΩ = components · 2π/(Ω_max − Ω_min).
  double x_start = 0.0, x_end = 0.0;
  /// Grid intervals per λ_min. 8 keeps the quintic Hermite interpolant's error below
  /// 1e-5 of the RMS even for a white spectrum ((Ωh)⁶/46080 per component at Ωh = π/4).
  int grid_intervals_per_wavelength = 8;

  /// Throws std::invalid_argument naming the field: 0 < λ_min < λ_max finite,
  /// components ≥ 1, x_start < x_end finite and within one period, grid ≥ 2 per λ_min.
  void validate() const;
  [[nodiscard]] double omega_min() const;  ///< 2π/λ_max
  [[nodiscard]] double omega_max() const;  ///< 2π/λ_min
  [[nodiscard]] double period() const;     ///< m, 2π/ΔΩ
};

/// Stream ids that keep the profiles of one seed independent of each other.
enum class IrregularityStream : std::uint64_t { vertical = 1, lateral = 2, stabilising = 3 };

/// The generator's state for (seed, stream): mt19937_64 (its output sequence is fixed by
/// the C++ standard) seeded with splitmix64(splitmix64(seed) ⊕ stream).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);
/// The raw 64-bit output's top 53 bits as a double in [0, 1): exact, and the same on every
/// platform (std::uniform_real_distribution's mapping is implementation-defined).
double unit_interval(std::uint64_t raw);
/// `count` phases 2π·unit_interval(engine()), uniform on [0, 2π), in draw order.
std::vector<double> random_phases(std::uint64_t seed, std::uint64_t stream, int count);

/// The cosines of a spectral-representation sample (Shinozuka & Deodatis 1991):
/// r(x) = Σ_k a_k cos(Ω_k x + φ_k), a_k = √(2 S(Ω_k) ΔΩ), Ω_k at the MIDPOINTS of N equal
/// bins over [2π/λ_max, 2π/λ_min]. Midpoints, not jittered frequencies: the sample's
/// variance Σ a_k²/2 is then the midpoint rule of the target's, the same for every seed,
/// and the period 2π/ΔΩ (about 2 km at the defaults) is checked against the range used.
struct SpectralComponents {
  std::vector<double> omega, amplitude, phase;  // rad/m, m, rad

  static SpectralComponents make(const Spectrum& spectrum, const SamplingSpec& sampling, std::uint64_t seed,
                                 std::uint64_t stream);
  [[nodiscard]] double variance() const;  ///< m², Σ a_k²/2 (the sample's mean square over a period)
  /// The sum and its analytic derivatives, summed in increasing k.
  [[nodiscard]] ProfilePoint exact(double x) const;
};

/// A random sample, tabulated on a uniform grid with the exact r, r', r'' at the nodes and
/// interpolated in between by quintic Hermite polynomials: C² everywhere, with value,
/// slope and curvature consistent by construction, at the cost of one interval lookup and
/// a degree-5 Horner per call (~10–15 ns). Same seed and stream → bit-identical profile
/// on one build; across platforms the phases are bit-identical and the values agree to the
/// last bits of the platform's cos/sin.
class SpectralProfile final : public Profile {
 public:
  SpectralProfile(const Spectrum& spectrum, const SamplingSpec& sampling, std::uint64_t seed, std::uint64_t stream);

  [[nodiscard]] ProfilePoint at(double x) const override;
  /// The full cosine sum (what the grid interpolates).
  [[nodiscard]] ProfilePoint exact(double x) const { return components_.exact(x); }
  [[nodiscard]] bool on_grid(double x) const { return x >= x_start_ && x <= x_end_; }
  [[nodiscard]] double grid_spacing() const { return h_; }
  [[nodiscard]] const SpectralComponents& components() const { return components_; }

 private:
  SpectralComponents components_;
  double x_start_ = 0.0, x_end_ = 0.0, h_ = 0.0;
  std::vector<double> coefficients_;  // 6 per interval: the quintic in t = (x − x_j)/h
};

}  // namespace monovbi
