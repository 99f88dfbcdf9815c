#include "model/irregularity.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <complex>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <unsupported/Eigen/FFT>
#include <utility>

namespace monovbi {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double cm2 = 1e-4;  // m² per cm²

// Hamid & Yang (1981): A_v, A_a in cm²·rad/m; Ω_c = 0.8245 rad/m for
// every class. (The table's Ω_s belongs to the cross-level spectrum, not modelled here.)
constexpr std::array<std::array<double, 2>, 6> fra_roughness_cm2{
    {{1.2107, 3.3634}, {1.0181, 1.2107}, {0.6816, 0.4128}, {0.5376, 0.3027}, {0.2095, 0.0762}, {0.0339, 0.0339}}};

// The "irregularity-1" stand-in: FRA class 6 at half amplitude.
constexpr double stand_in_psd_factor = 0.25;

// 8-point Gauss–Legendre on [−1, 1]: nodes (positive half) and weights.
constexpr std::array<double, 4> gl_node{0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> gl_weight{0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                          0.1012285362903763};

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// ∫ S₀(Ω/Ω₀)^p dΩ over [a, b] inside one power-law segment, stable for p near −1.
double power_law_integral(double s0, double omega0, double p, double a, double b) {
  const double la = std::log(a / omega0), lb = std::log(b / omega0), q = p + 1.0, span = lb - la;
  const double scaled = std::abs(q * span) < 1e-8 ? span * (1.0 + 0.5 * q * span) : std::expm1(q * span) / q;
  return s0 * omega0 * std::exp(q * la) * scaled;
}

// ---- CSV

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const auto comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

struct CsvRow {
  int line;
  std::vector<double> values;
};

// Rows of numbers under an exact header; every error names the file and the line.
std::vector<CsvRow> read_numeric_csv(const std::filesystem::path& path, const std::vector<std::string_view>& header) {
  const std::string file = path.string();
  const std::string expected = fmt::format("{}", fmt::join(header, ","));
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open the file for reading", file));
  std::string text;
  int line = 0;
  bool have_header = false;
  std::vector<CsvRow> rows;
  while (std::getline(in, text)) {
    ++line;
    std::string_view view = text;
    if (line == 1 && view.starts_with("\xEF\xBB\xBF")) view.remove_prefix(3);  // a spreadsheet's UTF-8 BOM
    if (trim(view).empty()) continue;
    const auto fields = split_fields(view);
    if (!have_header) {
      if (fields != header)
        throw std::invalid_argument(
            fmt::format("{}:{}: expected the header line '{}', found '{}'", file, line, expected, trim(view)));
      have_header = true;
      continue;
    }
    if (fields.size() != header.size())
      throw std::invalid_argument(fmt::format("{}:{}: expected {} comma-separated values ({}), found {}", file, line,
                                              header.size(), expected, fields.size()));
    CsvRow row{line, {}};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      std::string_view field = fields[i];
      if (field.starts_with('+')) field.remove_prefix(1);
      double value = 0.0;
      const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
      if (field.empty() || error != std::errc{} || end != field.data() + field.size())
        throw std::invalid_argument(
            fmt::format("{}:{}: column '{}': '{}' is not a number", file, line, header[i], fields[i]));
      if (!std::isfinite(value))
        throw std::invalid_argument(
            fmt::format("{}:{}: column '{}': '{}' is not a finite number", file, line, header[i], fields[i]));
      row.values.push_back(value);
    }
    rows.push_back(std::move(row));
  }
  if (!have_header)
    throw std::invalid_argument(fmt::format("{}: the file is empty; expected the header line '{}'", file, expected));
  return rows;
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
double Iso8608Spectrum::density(double omega) const { return two_pi * n0 * n0 * g_n0 / (omega * omega); }

double Iso8608Spectrum::variance(double omega_min, double omega_max) const {
  return two_pi * n0 * n0 * g_n0 * (1.0 / omega_min - 1.0 / omega_max);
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
    for (std::size_t i = 0; i < gl_node.size(); ++i)
      for (double sign : {-1.0, 1.0}) {
        const double w = std::exp(centre + sign * gl_node[i] * 0.5 * width);
        sum += gl_weight[i] * density(w) * w;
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
  const auto rows = read_numeric_csv(path, {"omega_rad_per_m", "psd_m2_per_rad_per_m"});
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
  return std::sqrt(variance(two_pi / wavelength_max, two_pi / wavelength_min));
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

// ---- sampling

void SamplingSpec::validate() const {
  const auto fail = [](const std::string& message) {
    throw std::invalid_argument("irregularity sampling: " + message);
  };
  if (!positive_finite(wavelength_min))
    fail(fmt::format("wavelength_min must be finite and > 0 (m), got {}", wavelength_min));
  if (!positive_finite(wavelength_max))
    fail(fmt::format("wavelength_max must be finite and > 0 (m), got {}", wavelength_max));
  if (!(wavelength_min < wavelength_max))
    fail(fmt::format("wavelength_min ({} m) must be less than wavelength_max ({} m)", wavelength_min, wavelength_max));
  if (components < 1) fail(fmt::format("components must be ≥ 1, got {}", components));
  if (grid_intervals_per_wavelength < 2)
    fail(fmt::format("grid_intervals_per_wavelength must be ≥ 2, got {}", grid_intervals_per_wavelength));
  if (!std::isfinite(x_start) || !std::isfinite(x_end) || !(x_start < x_end))
    fail(fmt::format("the station range [{}, {}] m must be finite with x_start < x_end", x_start, x_end));
  if (x_end - x_start > period())
    fail(
        fmt::format("the station range ({} m) is longer than the sample's period ({} m): with midpoint frequencies "
                    "the profile would repeat; raise components to at least {}",
                    x_end - x_start, period(),
                    static_cast<long long>(std::ceil((x_end - x_start) * (omega_max() - omega_min()) / two_pi))));
}

double SamplingSpec::omega_min() const { return two_pi / wavelength_max; }
double SamplingSpec::omega_max() const { return two_pi / wavelength_min; }
double SamplingSpec::period() const { return two_pi * components / (omega_max() - omega_min()); }

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) { return splitmix64(splitmix64(seed) ^ stream); }

double unit_interval(std::uint64_t raw) { return static_cast<double>(raw >> 11) * 0x1p-53; }

std::vector<double> random_phases(std::uint64_t seed, std::uint64_t stream, int count) {
  std::mt19937_64 engine(stream_seed(seed, stream));
  std::vector<double> phases(static_cast<std::size_t>(std::max(count, 0)));
  for (double& phase : phases) phase = two_pi * unit_interval(engine());
  return phases;
}

SpectralComponents SpectralComponents::make(const Spectrum& spectrum, const SamplingSpec& sampling, std::uint64_t seed,
                                            std::uint64_t stream) {
  sampling.validate();
  const int n = sampling.components;
  const double lo = sampling.omega_min(), d_omega = (sampling.omega_max() - lo) / n;
  SpectralComponents c;
  c.omega.resize(n);
  c.amplitude.resize(n);
  for (int k = 0; k < n; ++k) {
    c.omega[k] = lo + (k + 0.5) * d_omega;
    c.amplitude[k] = std::sqrt(2.0 * spectrum.density(c.omega[k]) * d_omega);
  }
  c.phase = random_phases(seed, stream, n);
  return c;
}

double SpectralComponents::variance() const {
  double sum = 0.0;
  for (double a : amplitude) sum += 0.5 * a * a;
  return sum;
}

ProfilePoint SpectralComponents::exact(double x) const {
  ProfilePoint p;
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const double theta = omega[k] * x + phase[k], c = std::cos(theta), s = std::sin(theta);
    p.value += amplitude[k] * c;
    p.slope -= amplitude[k] * omega[k] * s;
    p.curvature -= amplitude[k] * omega[k] * omega[k] * c;
  }
  return p;
}

SpectralProfile::SpectralProfile(const Spectrum& spectrum, const SamplingSpec& sampling, std::uint64_t seed,
                                 std::uint64_t stream)
    : components_(SpectralComponents::make(spectrum, sampling, seed, stream)),
      x_start_(sampling.x_start),
      x_end_(sampling.x_end) {
  const double length = x_end_ - x_start_;
  const auto intervals =
      static_cast<std::size_t>(std::ceil(length * sampling.grid_intervals_per_wavelength / sampling.wavelength_min));
  h_ = length / static_cast<double>(intervals);
  const std::size_t nodes = intervals + 1;

  // r, r', r'' at the nodes. Each component's phasor turns by Ω_k h from node to node and
  // is restarted from cos/sin every `block` nodes, so the rotation's rounding cannot grow.
  // Components go in groups of four independent rotations (the recurrence is latency-
  // bound), but every node still adds its components in increasing k, as exact() does.
  std::vector<double> r(nodes, 0.0), r1(nodes, 0.0), r2(nodes, 0.0);
  constexpr std::size_t block = 256, group = 4;
  std::vector<std::size_t> active;
  for (std::size_t k = 0; k < components_.omega.size(); ++k)
    if (components_.amplitude[k] != 0.0) active.push_back(k);
  for (std::size_t start = 0; start < nodes; start += block) {
    const std::size_t stop = std::min(nodes, start + block);
    const double x0 = x_start_ + static_cast<double>(start) * h_;
    for (std::size_t first = 0; first < active.size(); first += group) {
      // A short last group is padded with a = 0 terms, which add exactly nothing.
      std::array<double, group> c{}, s{}, tc{}, ts{}, a0{}, a1{}, a2{};
      for (std::size_t q = 0; q < group; ++q) {
        c[q] = 1.0, tc[q] = 1.0;
        if (first + q >= active.size()) continue;
        const std::size_t k = active[first + q];
        const double w = components_.omega[k], a = components_.amplitude[k], theta = w * x0 + components_.phase[k];
        c[q] = std::cos(theta), s[q] = std::sin(theta), tc[q] = std::cos(w * h_), ts[q] = std::sin(w * h_);
        a0[q] = a, a1[q] = a * w, a2[q] = a * w * w;
      }
      for (std::size_t j = start; j < stop; ++j)
        for (std::size_t q = 0; q < group; ++q) {
          r[j] += a0[q] * c[q];
          r1[j] -= a1[q] * s[q];
          r2[j] -= a2[q] * c[q];
          const double next_c = c[q] * tc[q] - s[q] * ts[q];
          s[q] = s[q] * tc[q] + c[q] * ts[q];
          c[q] = next_c;
        }
    }
  }

  // Quintic in t ∈ [0, 1] matching r, h r', h² r'' at both ends of each interval.
  coefficients_.resize(6 * intervals);
  const double h2 = h_ * h_;
  for (std::size_t j = 0; j < intervals; ++j) {
    const double a0 = r[j], a1 = h_ * r1[j], a2 = 0.5 * h2 * r2[j];
    const double d0 = r[j + 1] - (a0 + a1 + a2), d1 = h_ * r1[j + 1] - (a1 + 2.0 * a2), d2 = h2 * r2[j + 1] - 2.0 * a2;
    double* c = &coefficients_[6 * j];
    c[0] = a0;
    c[1] = a1;
    c[2] = a2;
    c[3] = 10.0 * d0 - 4.0 * d1 + 0.5 * d2;
    c[4] = -15.0 * d0 + 7.0 * d1 - d2;
    c[5] = 6.0 * d0 - 3.0 * d1 + 0.5 * d2;
  }
}

ProfilePoint SpectralProfile::at(double x) const {
  if (!on_grid(x)) return components_.exact(x);
  const double u = (x - x_start_) / h_;
  const std::size_t intervals = coefficients_.size() / 6;
  const std::size_t j = std::min(static_cast<std::size_t>(u), intervals - 1);
  const double t = u - static_cast<double>(j);
  const double* c = &coefficients_[6 * j];
  const double value = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  const double d1 = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
  const double d2 = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
  return {value, d1 / h_, d2 / (h_ * h_)};
}

// ---- measured profiles

SplineProfile::SplineProfile(std::vector<double> x, std::vector<double> r) : x_(std::move(x)), r_(std::move(r)) {
  const std::size_t n = x_.size();
  if (n < 2 || r_.size() != n)
    throw std::invalid_argument(
        fmt::format("a spline profile needs at least 2 points and as many values as stations "
                    "(got {} stations, {} values)",
                    n, r_.size()));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(r_[i]))
      throw std::invalid_argument(fmt::format("spline profile point {}: not finite", i + 1));
    if (i > 0 && !(x_[i] > x_[i - 1]))
      throw std::invalid_argument(fmt::format("spline profile point {}: x must increase strictly", i + 1));
  }
  // Natural spline: h_{i-1} M_{i-1} + 2(h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (δ_i − δ_{i-1}),
  // M_0 = M_{n-1} = 0; the system is diagonally dominant, so Thomas' algorithm is stable.
  second_.assign(n, 0.0);
  if (n < 3) return;
  std::vector<double> diag(n, 0.0), rhs(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double hl = x_[i] - x_[i - 1], hr = x_[i + 1] - x_[i];
    diag[i] = 2.0 * (hl + hr);
    rhs[i] = 6.0 * ((r_[i + 1] - r_[i]) / hr - (r_[i] - r_[i - 1]) / hl);
  }
  for (std::size_t i = 2; i + 1 < n; ++i) {  // eliminate the sub-diagonal h_{i-1}
    const double hl = x_[i] - x_[i - 1], m = hl / diag[i - 1];
    diag[i] -= m * hl;
    rhs[i] -= m * rhs[i - 1];
  }
  for (std::size_t i = n - 2; i >= 1; --i) {
    const double hr = x_[i + 1] - x_[i];
    second_[i] = (rhs[i] - hr * second_[i + 1]) / diag[i];
  }
}

ProfilePoint SplineProfile::at(double x) const {
  if (x < x_.front()) return {r_.front(), 0.0, 0.0};
  if (x > x_.back()) return {r_.back(), 0.0, 0.0};
  if (std::isnan(x)) return {x, x, x};
  const auto after = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
  const std::size_t i = std::min(after, x_.size() - 1) - 1;
  const double h = x_[i + 1] - x_[i], a = (x_[i + 1] - x) / h, b = 1.0 - a;
  const double mi = second_[i], mj = second_[i + 1];
  return {a * r_[i] + b * r_[i + 1] + ((a * a * a - a) * mi + (b * b * b - b) * mj) * h * h / 6.0,
          (r_[i + 1] - r_[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * mi + (3.0 * b * b - 1.0) / 6.0 * h * mj,
          a * mi + b * mj};
}

MeasuredProfiles read_measured_profiles(const std::filesystem::path& path) {
  const auto rows = read_numeric_csv(path, {"x", "vertical", "lateral"});
  const std::string file = path.string();
  std::vector<double> x, v, l;
  for (const auto& row : rows) {
    if (!x.empty() && !(row.values[0] > x.back()))
      throw std::invalid_argument(
          fmt::format("{}:{}: x = {} does not exceed the previous row's {} (x must increase "
                      "strictly)",
                      file, row.line, row.values[0], x.back()));
    x.push_back(row.values[0]);
    v.push_back(row.values[1]);
    l.push_back(row.values[2]);
  }
  if (x.size() < 4)
    throw std::invalid_argument(fmt::format("{}: {} data rows; a measured profile needs at least 4", file, x.size()));
  return {std::make_shared<const SplineProfile>(x, v), std::make_shared<const SplineProfile>(x, l)};
}

// ---- the track

TrackIrregularity::TrackIrregularity(std::shared_ptr<const Profile> vertical, std::shared_ptr<const Profile> lateral)
    : vertical_(std::move(vertical)), lateral_(std::move(lateral)) {}

TrackIrregularity::TrackIrregularity(std::shared_ptr<const Profile> vertical, std::shared_ptr<const Profile> lateral,
                                     std::shared_ptr<const Profile> stabilising)
    : vertical_(std::move(vertical)),
      lateral_(std::move(lateral)),
      stabilising_(std::move(stabilising)),
      own_stabilising_(true) {}

TrackIrregularity TrackIrregularity::sample(const Spectrum& vertical, const Spectrum& lateral, std::uint64_t seed,
                                            const SamplingSpec& sampling, const std::optional<Spectrum>& stabilising) {
  sampling.validate();
  const auto make = [&](const Spectrum& s, IrregularityStream stream) -> std::shared_ptr<const Profile> {
    if (s.is_zero()) return nullptr;
    return std::make_shared<const SpectralProfile>(s, sampling, seed, static_cast<std::uint64_t>(stream));
  };
  auto v = make(vertical, IrregularityStream::vertical);
  auto l = make(lateral, IrregularityStream::lateral);
  if (!stabilising) return {std::move(v), std::move(l)};
  return {std::move(v), std::move(l), make(*stabilising, IrregularityStream::stabilising)};
}

TrackIrregularity TrackIrregularity::measured(const MeasuredProfiles& profiles) {
  return {profiles.vertical, profiles.lateral};
}

// ---- Beam joints

void JointSpec::validate() const {
  if (span_starts.size() < 2) throw std::invalid_argument("joints need a bridge of at least one span");
  const std::size_t joints = span_starts.size() - 2;
  for (const auto* values : {&vertical_step, &lateral_step, &kink})
    if (values->size() != joints)
      throw std::invalid_argument(fmt::format("{} value(s) for {} joint(s)", values->size(), joints));
  if (!(length > 0.0) || !std::isfinite(length)) throw std::invalid_argument("the blending length must be positive (m)");
  for (std::size_t i = 0; i + 1 < span_starts.size(); ++i)
    if (!(span_starts[i + 1] - span_starts[i] > length))
      throw std::invalid_argument(fmt::format("the blending length ({} m) must be shorter than every span", length));
}

namespace {

/// The quintic smoothstep S(t) = 10t³ − 15t⁴ + 6t⁵ on [0, 1] (0 below, 1 above) with its
/// first two derivatives in t: C² at both ends.
std::array<double, 3> smoothstep(double t) {
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  if (t >= 1.0) return {1.0, 0.0, 0.0};
  const double t2 = t * t;
  return {t2 * t * (10.0 - 15.0 * t + 6.0 * t2), 30.0 * t2 * (1.0 - t) * (1.0 - t), 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t)};
}

}  // namespace

JointProfile::JointProfile(const JointSpec& spec, ProfileKind kind)
    : stations_(spec.span_starts.begin() + 1, spec.span_starts.end() - 1),
      steps_(kind == ProfileKind::vertical ? spec.vertical_step : spec.lateral_step),
      kinks_(kind == ProfileKind::vertical ? spec.kink : std::vector<double>(stations_.size(), 0.0)),
      span_starts_(spec.span_starts),
      length_(spec.length) {
  spec.validate();
  passed_steps_.assign(1, 0.0);
  for (double h : steps_) passed_steps_.push_back(passed_steps_.back() + h);
}

ProfilePoint JointProfile::at(double x) const {
  ProfilePoint p;
  const double l = length_;
  // The joints whose blend lies behind x add their whole step; at most one blends at x, since
  // every span is longer than the blend (validate).
  const auto passed = static_cast<std::size_t>(
      std::upper_bound(stations_.begin(), stations_.end(), x - 0.5 * l) - stations_.begin());
  p.value = passed_steps_[passed];
  if (passed < stations_.size() && x - stations_[passed] > -0.5 * l) {
    const std::size_t j = passed;
    const double u = x - stations_[j], t = u / l + 0.5;
    const auto [S, dS, d2S] = smoothstep(t);
    // The step, blended: h·S.
    p.value += steps_[j] * S, p.slope += steps_[j] * dS / l, p.curvature += steps_[j] * d2S / (l * l);
    if (kinks_[j] != 0.0) {
      // The kink's corner replaced by the smooth a(u), a' = 2S − 1, equal to |u| outside the
      // blend: (θ/2)(a − |u|) added to the spans' cubics below.
      const double I = t * t * t * t * (2.5 + t * (-3.0 + t));  // ∫₀ᵗ S
      const double a = l * (2.0 * I - t) + 0.5 * l;
      p.value += 0.5 * kinks_[j] * (a - std::abs(u));
      p.slope += 0.5 * kinks_[j] * (2.0 * S - 1.0 - (u > 0.0 ? 1.0 : -1.0));
      p.curvature += kinks_[j] * dS / l;
    }
  }
  // Each span's cubic: zero at its ends, slope +θ/2 after the joint it starts at and −θ/2
  // before the joint it ends at, so that the slope rises by θ across a joint.
  const auto span = std::upper_bound(span_starts_.begin(), span_starts_.end(), x) - span_starts_.begin() - 1;
  if (span >= 0 && span + 1 < static_cast<std::ptrdiff_t>(span_starts_.size())) {
    const auto i = static_cast<std::size_t>(span);
    const double start = span_starts_[i], L = span_starts_[i + 1] - start, xi = (x - start) / L;
    const double s0 = i >= 1 ? 0.5 * kinks_[i - 1] : 0.0;            // the joint at its start
    const double s1 = i < kinks_.size() ? -0.5 * kinks_[i] : 0.0;    // the joint at its end
    if (s0 != 0.0 || s1 != 0.0) {
      const double xi2 = xi * xi;
      p.value += L * (s0 * (xi - 2.0 * xi2 + xi2 * xi) + s1 * (xi2 * xi - xi2));
      p.slope += s0 * (1.0 - 4.0 * xi + 3.0 * xi2) + s1 * (3.0 * xi2 - 2.0 * xi);
      p.curvature += (s0 * (-4.0 + 6.0 * xi) + s1 * (6.0 * xi - 2.0)) / L;
    }
  }
  return p;
}

ProfilePoint SumProfile::at(double x) const {
  const ProfilePoint a = a_->at(x), b = b_->at(x);
  return {a.value + b.value, a.slope + b.slope, a.curvature + b.curvature};
}

TrackIrregularity TrackIrregularity::with_joints(const JointSpec& joints) const {
  const auto add = [](const std::shared_ptr<const Profile>& base,
                      std::shared_ptr<const Profile> joint) -> std::shared_ptr<const Profile> {
    return base ? std::make_shared<const SumProfile>(base, std::move(joint)) : joint;
  };
  const auto vertical = std::make_shared<const JointProfile>(joints, ProfileKind::vertical);
  const auto lateral = std::make_shared<const JointProfile>(joints, ProfileKind::lateral);
  if (!own_stabilising_) return {add(vertical_, vertical), add(lateral_, lateral)};
  return {add(vertical_, vertical), add(lateral_, lateral), add(stabilising_, lateral)};
}

// ---- Welch

PsdEstimate welch_psd(std::span<const double> samples, double dx, std::size_t segment_length) {
  if (!positive_finite(dx))
    throw std::invalid_argument(fmt::format("Welch PSD: dx must be finite and > 0, got {}", dx));
  if (segment_length < 8 || segment_length > samples.size())
    throw std::invalid_argument(
        fmt::format("Welch PSD: the segment length ({}) must be at least 8 and at most the {} "
                    "samples",
                    segment_length, samples.size()));
  const std::size_t m = segment_length, step = std::max<std::size_t>(1, m / 2), bins = m / 2 + 1;
  const std::size_t segments = (samples.size() - m) / step + 1;
  std::vector<double> window(m);
  double window_power = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    window[j] = 0.5 * (1.0 - std::cos(two_pi * static_cast<double>(j) / static_cast<double>(m)));  // periodic Hann
    window_power += window[j] * window[j];
  }
  Eigen::FFT<double> fft;
  std::vector<double> segment(m);
  std::vector<std::complex<double>> spectrum;
  std::vector<double> power(bins, 0.0);
  for (std::size_t s = 0; s < segments; ++s) {
    const auto part = samples.subspan(s * step, m);
    double mean = 0.0;
    for (double v : part) mean += v;
    mean /= static_cast<double>(m);
    for (std::size_t j = 0; j < m; ++j) segment[j] = (part[j] - mean) * window[j];
    fft.fwd(spectrum, segment);
    for (std::size_t b = 0; b < bins; ++b) power[b] += std::norm(spectrum[b]);
  }
  PsdEstimate estimate;
  estimate.omega.resize(bins);
  estimate.density.resize(bins);
  // One-sided over Ω: 2·dx·|X|²/(2π Σw²), not doubled at Ω = 0 and at an even M's Nyquist bin.
  const double scale = dx / (two_pi * window_power * static_cast<double>(segments));
  for (std::size_t b = 0; b < bins; ++b) {
    const bool single = b == 0 || (m % 2 == 0 && b == m / 2);
    estimate.omega[b] = two_pi * static_cast<double>(b) / (static_cast<double>(m) * dx);
    estimate.density[b] = (single ? 1.0 : 2.0) * scale * power[b];
  }
  return estimate;
}

}  // namespace monovbi
