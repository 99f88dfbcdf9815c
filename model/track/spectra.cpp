#include "model/track/spectra.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "model/track/csv.hpp"

namespace monovbi {
namespace {

constexpr double cm2 = 1e-4;  // m² per cm²

// Hamid & Yang (1981): A_v, A_a in cm²·rad/m; Ω_c = 0.8245 rad/m for
// every class. (The table's Ω_s belongs to the cross-level spectrum, not modelled here.)
constexpr std::array<std::array<double, 2>, 6> fra_roughness_cm2{
    {{1.2107, 3.3634}, {1.0181, 1.2107}, {0.6816, 0.4128}, {0.5376, 0.3027}, {0.2095, 0.0762}, {0.0339, 0.0339}}};

// The "irregularity-1" stand-in: FRA class 6 at half amplitude.
constexpr double stand_in_psd_factor = 0.25;

// 8-point Gauss–Legendre on [−1, 1]: nodes (positive half) and weights.
constexpr std::array<double, 4> gauss8_half_node{0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> gauss8_half_weight{0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                          0.1012285362903763};


// ∫ S₀(Ω/Ω₀)^p dΩ over [a, b] inside one power-law segment, stable for p near −1.
double power_law_integral(double s0, double omega0, double p, double a, double b) {
  const double la = std::log(a / omega0), lb = std::log(b / omega0), q = p + 1.0, span = lb - la;
  const double scaled = std::abs(q * span) < 1e-8 ? span * (1.0 + 0.5 * q * span) : std::expm1(q * span) / q;
  return s0 * omega0 * std::exp(q * la) * scaled;
}

}  // namespace

// ---- spectra

FraSpectrum FraSpectrum::of_class(int track_class, ProfileKind kind) {
  if (track_class < 1 || track_class > 6)
    throw std::invalid_argument(fmt::format("FRA track class {} does not exist (1 … 6)", track_class));
  const double a = fra_roughness_cm2[track_class - 1][kind == ProfileKind::vertical ? 0 : 1];
  return {a * cm2, 0.8245};
}

double FraSpectrum::density(double omega) const {
  const double w2 = omega * omega, c2 = omega_c * omega_c;
  return k * roughness * c2 / (w2 * (w2 + c2));
}

double FraSpectrum::variance(double omega_min, double omega_max) const {
  // Ω_c²/(Ω²(Ω² + Ω_c²)) = 1/Ω² − 1/(Ω² + Ω_c²).
  return k * roughness *
         ((1.0 / omega_min - 1.0 / omega_max) -
          (std::atan(omega_max / omega_c) - std::atan(omega_min / omega_c)) / omega_c);
}

Iso8608Spectrum Iso8608Spectrum::of_class(char letter) {
  const char upper = (letter >= 'a' && letter <= 'h') ? static_cast<char>(letter - 'a' + 'A') : letter;
  if (upper < 'A' || upper > 'H')
    throw std::invalid_argument(fmt::format("ISO 8608 class '{}' does not exist (A … H)", letter));
  return {16e-6 * std::pow(4.0, upper - 'A')};
}

// S(Ω) = G_d(n₀)(n/n₀)^−2 /(2π) with n = Ω/2π, i.e. 2π n₀² G_d(n₀)/Ω².
double Iso8608Spectrum::density(double omega) const { return kTwoPi * n0 * n0 * g_n0 / (omega * omega); }

double Iso8608Spectrum::variance(double omega_min, double omega_max) const {
  return kTwoPi * n0 * n0 * g_n0 * (1.0 / omega_min - 1.0 / omega_max);
}

RationalSpectrum RationalSpectrum::make(double alpha, double beta, double n) {
  for (auto [name, value] : {std::pair{"alpha", alpha}, std::pair{"beta", beta}, std::pair{"n", n}})
    if (!positive_finite(value))
      throw std::invalid_argument(
          fmt::format("spectrum α/(Ω^n + β^n): {} must be finite and > 0, got {}", name, value));
  return {alpha, beta, n};
}

double RationalSpectrum::density(double omega) const { return alpha / (std::pow(omega, n) + std::pow(beta, n)); }

double RationalSpectrum::variance(double omega_min, double omega_max) const {
  // ∫ S(e^u) e^u du: smooth in u = ln Ω; 16 panels per unit of ln Ω is far past round-off.
  const double u0 = std::log(omega_min), u1 = std::log(omega_max);
  const int panels = std::max(16, static_cast<int>(std::ceil(16.0 * (u1 - u0))));
  const double width = (u1 - u0) / panels;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double centre = u0 + (p + 0.5) * width;
    for (std::size_t i = 0; i < gauss8_half_node.size(); ++i)
      for (double sign : {-1.0, 1.0}) {
        const double w = std::exp(centre + sign * gauss8_half_node[i] * 0.5 * width);
        sum += gauss8_half_weight[i] * density(w) * w;
      }
  }
  return sum * 0.5 * width;
}

TabulatedSpectrum TabulatedSpectrum::make(std::vector<SpectrumPoint> points) {
  if (points.size() < 2)
    throw std::invalid_argument(fmt::format("a spectrum table needs at least 2 points, got {}", points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!positive_finite(p.omega))
      throw std::invalid_argument(
          fmt::format("spectrum table point {}: Ω must be finite and > 0, got {}", i + 1, p.omega));
    if (i > 0 && !(p.omega > points[i - 1].omega))
      throw std::invalid_argument(
          fmt::format("spectrum table point {}: Ω = {} does not exceed the previous {} (Ω must "
                      "increase strictly)",
                      i + 1, p.omega, points[i - 1].omega));
    if (!std::isfinite(p.density) || p.density < 0.0)
      throw std::invalid_argument(
          fmt::format("spectrum table point {}: S must be finite and ≥ 0, got {}", i + 1, p.density));
  }
  return {std::move(points)};
}

TabulatedSpectrum TabulatedSpectrum::read_csv(const std::filesystem::path& path) {
  const auto rows = csv::read_numbers(path, {"omega_rad_per_m", "psd_m2_per_rad_per_m"});
  const std::string file = path.string();
  std::vector<SpectrumPoint> points;
  for (const auto& row : rows) {
    const double omega = row.values[0], s = row.values[1];
    if (!(omega > 0.0))
      throw std::invalid_argument(fmt::format("{}:{}: omega must be > 0, got {}", file, row.line, omega));
    if (!points.empty() && !(omega > points.back().omega))
      throw std::invalid_argument(
          fmt::format("{}:{}: omega = {} does not exceed the previous row's {} (omega must "
                      "increase strictly)",
                      file, row.line, omega, points.back().omega));
    if (s < 0.0) throw std::invalid_argument(fmt::format("{}:{}: the PSD must be ≥ 0, got {}", file, row.line, s));
    points.push_back({omega, s});
  }
  if (points.size() < 2)
    throw std::invalid_argument(
        fmt::format("{}: {} data rows; a spectrum table needs at least 2", file, points.size()));
  return make(std::move(points));
}

double TabulatedSpectrum::density(double omega) const {
  if (!(omega >= points.front().omega && omega <= points.back().omega)) return 0.0;
  const auto upper = std::upper_bound(points.begin(), points.end(), omega,
                                      [](double w, const SpectrumPoint& p) { return w < p.omega; });
  if (upper == points.end()) return points.back().density;  // Ω at the last point
  const SpectrumPoint& a = *(upper - 1);
  const SpectrumPoint& b = *upper;
  if (omega == a.omega) return a.density;
  if (a.density == 0.0 || b.density == 0.0) return 0.0;
  const double p = std::log(b.density / a.density) / std::log(b.omega / a.omega);
  return a.density * std::exp(p * std::log(omega / a.omega));
}

double TabulatedSpectrum::variance(double omega_min, double omega_max) const {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const SpectrumPoint& a = points[i];
    const SpectrumPoint& b = points[i + 1];
    const double lo = std::max(omega_min, a.omega), hi = std::min(omega_max, b.omega);
    if (!(hi > lo) || a.density == 0.0 || b.density == 0.0) continue;
    const double p = std::log(b.density / a.density) / std::log(b.omega / a.omega);
    sum += power_law_integral(a.density, a.omega, p, lo, hi);
  }
  return sum;
}

Spectrum::Spectrum(Form form, std::string label, double factor)
    : form_(std::move(form)), label_(std::move(label)), factor_(factor) {
  if (!std::isfinite(factor) || factor < 0.0)
    throw std::invalid_argument(
        fmt::format("spectrum '{}': the factor must be finite and ≥ 0, got {}", label_, factor));
}

double Spectrum::density(double omega) const {
  if (!(omega > 0.0) || !std::isfinite(omega)) return 0.0;
  return std::visit(
      [&](const auto& f) -> double {
        if constexpr (std::is_same_v<std::decay_t<decltype(f)>, std::monostate>)
          return 0.0;
        else
          return factor_ * f.density(omega);
      },
      form_);
}

double Spectrum::variance(double omega_min, double omega_max) const {
  if (!(omega_min > 0.0) || !(omega_max >= omega_min) || !std::isfinite(omega_max))
    throw std::invalid_argument(
        fmt::format("spectrum variance: need 0 < Ω_min ≤ Ω_max < ∞, got [{}, {}] rad/m", omega_min, omega_max));
  return std::visit(
      [&](const auto& f) -> double {
        if constexpr (std::is_same_v<std::decay_t<decltype(f)>, std::monostate>)
          return 0.0;
        else
          return factor_ * f.variance(omega_min, omega_max);
      },
      form_);
}

double Spectrum::rms(double wavelength_min, double wavelength_max) const {
  return std::sqrt(variance(kTwoPi / wavelength_max, kTwoPi / wavelength_min));
}

bool Spectrum::is_zero() const {
  if (std::holds_alternative<std::monostate>(form_) || factor_ == 0.0) return true;
  if (const auto* table = std::get_if<TabulatedSpectrum>(&form_))
    return std::all_of(table->points.begin(), table->points.end(), [](const auto& p) { return p.density == 0.0; });
  return false;
}

Spectrum spectrum_by_name(std::string_view name, ProfileKind kind) {
  const char* what = kind == ProfileKind::vertical ? "vertical profile" : "alignment";
  if (name == "none") return Spectrum::none();
  if (name.size() == 5 && name.starts_with("fra-") && name[4] >= '1' && name[4] <= '6') {
    const int c = name[4] - '0';
    return {FraSpectrum::of_class(c, kind), fmt::format("FRA class {}, {}", c, what)};
  }
  if (name.size() == 5 && name.starts_with("iso-") && name[4] >= 'a' && name[4] <= 'h')
    return {Iso8608Spectrum::of_class(name[4]),
            fmt::format("ISO 8608 class {}", static_cast<char>(name[4] - 'a' + 'A'))};
  const auto stand_in = [&] {
    return Spectrum(
        FraSpectrum::of_class(6, kind),
        fmt::format("STAND-IN for the paper's steel track-beam spectrum (coefficients unknown): FRA class 6 "
                    "{} at half amplitude (PSD × 0.25)",
                    what),
        stand_in_psd_factor);
  };
  if (name == "irregularity-1") return stand_in();
  if (name == "irregularity-2")
    return kind == ProfileKind::vertical ? Spectrum(FraSpectrum::of_class(6, kind), "FRA class 6, vertical profile")
                                         : stand_in();
  throw std::invalid_argument(
      fmt::format("unknown irregularity spectrum '{}' (known: {})", name, fmt::join(spectrum_names(), ", ")));
}

std::vector<std::string> spectrum_names() {
  std::vector<std::string> names{"none"};
  for (int c = 1; c <= 6; ++c) names.push_back(fmt::format("fra-{}", c));
  for (char c = 'a'; c <= 'h'; ++c) names.push_back(fmt::format("iso-{}", c));
  names.push_back("irregularity-1");
  names.push_back("irregularity-2");
  return names;
}

}  // namespace monovbi
