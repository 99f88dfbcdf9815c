#pragma once
// Measured track profiles: a CSV of stations and deviations, read into C² splines.

#include <filesystem>
#include <memory>
#include <vector>

#include "model/track/profile.hpp"

namespace monovbi {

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

}  // namespace monovbi
