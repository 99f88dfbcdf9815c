#include "model/track/spectral_sampling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>

namespace monovbi {
namespace {

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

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
                    static_cast<long long>(std::ceil((x_end - x_start) * (omega_max() - omega_min()) / kTwoPi))));
}

double SamplingSpec::omega_min() const { return kTwoPi / wavelength_max; }
double SamplingSpec::omega_max() const { return kTwoPi / wavelength_min; }
double SamplingSpec::period() const { return kTwoPi * components / (omega_max() - omega_min()); }

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) { return splitmix64(splitmix64(seed) ^ stream); }

double unit_interval(std::uint64_t raw) { return static_cast<double>(raw >> 11) * 0x1p-53; }

std::vector<double> random_phases(std::uint64_t seed, std::uint64_t stream, int count) {
  std::mt19937_64 engine(stream_seed(seed, stream));
  std::vector<double> phases(static_cast<std::size_t>(std::max(count, 0)));
  for (double& phase : phases) phase = kTwoPi * unit_interval(engine());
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

}  // namespace monovbi
