#pragma once
// Track irregularity: power spectral densities of the surfaces' deviations from their
// design position, random profiles sampled from them, measured profiles, and the Welch
// estimate that checks a sample against its target spectrum.
//
// Conventions (SI throughout):
// - Ω is the spatial circular frequency in rad/m (Ω = 2π/λ, λ the wavelength in m).
// - S(Ω) is the ONE-SIDED PSD over Ω > 0 in m²/(rad/m): the variance of the profile in a
//   band is ∫ S(Ω) dΩ over it, with no factor 2 or 2π. This is the FRA formulas' own
//   convention (Hamid & Yang 1981, S in cm²/(rad/m), converted here by 1 cm² = 1e-4 m²),
//   and the one that reproduces the check values of docs/irregularity.md:
//   class 6 over wavelengths 1–50 m gives 2.2988 mm RMS, 1–30 m 1.6392 mm, class 5
//   vertical 1–50 m 5.7146 mm. (Read as two-sided, the same numbers would give √2 less;
//   as a density per cycle/m, √(2π) more.)
// - A profile r(x) in m at station x (m, the contacts' s = v·t − offset, negative on the
//   approach): the vertical profile is the running surface's deviation along the section's
//   up direction; the lateral profile is the guide surfaces' deviation along the section's
//   +y (to the left of travel), both faces together (alignment, not gauge). The sign matters
//   only for measured profiles; a random sample is symmetric.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace monovbi {

/// Which surface a spectrum or profile describes: the running surface (vertical profile)
/// or the guide and stabilising surfaces (alignment, lateral).
enum class ProfileKind { vertical, lateral };

// ---------------------------------------------------------------------------------------
// Spectra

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

// ---------------------------------------------------------------------------------------
// Profiles

/// A profile's value and its derivatives along the station at one point.
struct ProfilePoint {
  double value = 0.0;      ///< m
  double slope = 0.0;      ///< dr/dx (the tyre dampers need v·r')
  double curvature = 0.0;  ///< d²r/dx², 1/m
};

/// A surface's deviation as a function of the station. Implementations are immutable after
/// construction, so that one profile can be read from several threads.
class Profile {
 public:
  virtual ~Profile() = default;
  [[nodiscard]] virtual ProfilePoint at(double x) const = 0;
};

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

/// A natural cubic spline through measured points (C², zero curvature at the ends).
/// Outside [x_min, x_max] it holds the end value (zero slope and curvature): a scenario
/// should reject runs whose contacts leave the measured range.
class SplineProfile final : public Profile {
 public:
  /// At least 2 points, x finite and strictly increasing, r finite; throws
  /// std::invalid_argument otherwise.
  SplineProfile(std::vector<double> x, std::vector<double> r);
  [[nodiscard]] ProfilePoint at(double x) const override;
  [[nodiscard]] double x_min() const { return x_.front(); }
  [[nodiscard]] double x_max() const { return x_.back(); }

 private:
  std::vector<double> x_, r_, second_;  // second_: r'' at the knots
};

struct MeasuredProfiles {
  std::shared_ptr<const SplineProfile> vertical, lateral;
};

/// CSV with the header `x,vertical,lateral` (m), x strictly increasing, at least 4 rows;
/// blank lines are skipped. Errors (std::invalid_argument) read "FILE:LINE: reason", or
/// "FILE: reason" for the file as a whole.
MeasuredProfiles read_measured_profiles(const std::filesystem::path& path);

// ---------------------------------------------------------------------------------------
// The track

/// The irregularity every contact reads at its own station: the running surface's vertical
/// profile, the guide surfaces' lateral profile and the stabilising surfaces' lateral
/// profile (the guide one unless given its own). An unset profile is zero everywhere and
/// costs nothing; a default-constructed TrackIrregularity is a smooth track.
// ---------------------------------------------------------------------------------------
// Beam joints

/// The joints between a viaduct's spans, as profiles: at each joint a step of the surface
/// and an angular kink, every one blended over `length` (the tyres' contact length) by a C²
/// quintic, so that the tyres cross them smoothly.
struct JointSpec {
  std::vector<double> span_starts;  ///< m, stations of the span ends, bridge start and end included
  /// Per joint (span_starts.size() − 2 values, joint k between spans k and k+1):
  std::vector<double> vertical_step;  ///< m, the next span's surface higher by this
  std::vector<double> lateral_step;   ///< m, the next span's guide faces shifted toward +y
  /// rad: the vertical profile's slope rises by this across the joint, from the spans' shape:
  /// the cubic per span that vanishes at its ends with end slopes ∓θ/2 at its joints (a
  /// hogging camber θL/8 high for equal kinks; 0 slope at the abutments).
  std::vector<double> kink;
  double length = 0.3;  ///< m, over which each step and kink is blended
  /// Throws std::invalid_argument naming what is wrong.
  void validate() const;
};

/// One direction's joint profile (vertical: steps and kinks; lateral: steps).
class JointProfile final : public Profile {
 public:
  JointProfile(const JointSpec& spec, ProfileKind kind);
  [[nodiscard]] ProfilePoint at(double x) const override;

 private:
  std::vector<double> stations_, steps_, kinks_, span_starts_;
  std::vector<double> passed_steps_;  // [j]: the sum of the first j steps
  double length_;
};

/// The sum of two profiles (a random sample and the joints).
class SumProfile final : public Profile {
 public:
  SumProfile(std::shared_ptr<const Profile> a, std::shared_ptr<const Profile> b) : a_(std::move(a)), b_(std::move(b)) {}
  [[nodiscard]] ProfilePoint at(double x) const override;

 private:
  std::shared_ptr<const Profile> a_, b_;
};

class TrackIrregularity {
 public:
  TrackIrregularity() = default;
  /// A null profile is zero. The stabilising surfaces follow the guide surfaces.
  TrackIrregularity(std::shared_ptr<const Profile> vertical, std::shared_ptr<const Profile> lateral);
  /// The stabilising surfaces with their own profile (null: smooth).
  TrackIrregularity(std::shared_ptr<const Profile> vertical, std::shared_ptr<const Profile> lateral,
                    std::shared_ptr<const Profile> stabilising);

  /// Random samples: vertical from stream `vertical`, lateral from `lateral`, and, when
  /// `stabilising` is given, its own sample from stream `stabilising`. A zero spectrum
  /// (none) leaves its profile null, so it costs nothing to read.
  static TrackIrregularity sample(const Spectrum& vertical, const Spectrum& lateral, std::uint64_t seed,
                                  const SamplingSpec& sampling, const std::optional<Spectrum>& stabilising = {});
  static TrackIrregularity measured(const MeasuredProfiles& profiles);

  [[nodiscard]] ProfilePoint vertical(double x) const { return read(vertical_, x); }
  [[nodiscard]] ProfilePoint lateral(double x) const { return read(lateral_, x); }
  [[nodiscard]] ProfilePoint stabilising(double x) const { return read(own_stabilising_ ? stabilising_ : lateral_, x); }
  [[nodiscard]] bool is_smooth() const { return !vertical_ && !lateral_ && !stabilising_; }
  /// This irregularity with the joints' profiles added: the vertical one to the running
  /// surface, the lateral one to the guide and the stabilising faces alike (a joint's step
  /// shifts the whole beam end).
  [[nodiscard]] TrackIrregularity with_joints(const JointSpec& joints) const;

 private:
  static ProfilePoint read(const std::shared_ptr<const Profile>& p, double x) { return p ? p->at(x) : ProfilePoint{}; }
  std::shared_ptr<const Profile> vertical_, lateral_, stabilising_;
  bool own_stabilising_ = false;
};

// ---------------------------------------------------------------------------------------
// Checking a sample

struct PsdEstimate {
  std::vector<double> omega;    ///< rad/m, bin m at 2π m/(M dx), m = 0 … M/2
  std::vector<double> density;  ///< m²/(rad/m), one-sided: Σ density·ΔΩ ≈ the mean square
  [[nodiscard]] double bin_width() const { return omega.size() > 1 ? omega[1] - omega[0] : 0.0; }
};

/// Welch's estimate of a uniformly sampled profile's one-sided PSD over Ω: segments of
/// `segment_length` samples with 50 % overlap, each with its mean removed and a periodic
/// Hann window, periodograms averaged. Resolution 2π/(M dx): for a ±1 dB match near the
/// long-wavelength edge take M·dx ≥ 8 λ_max. Throws std::invalid_argument unless dx > 0
/// and 8 ≤ segment_length ≤ samples.size().
PsdEstimate welch_psd(std::span<const double> samples, double dx, std::size_t segment_length);

}  // namespace monovbi
