#include "model/track/measured_profiles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/track/csv.hpp"

namespace monovbi {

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
  const auto rows = csv::read_numbers(path, {"x", "vertical", "lateral"});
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

}  // namespace monovbi
