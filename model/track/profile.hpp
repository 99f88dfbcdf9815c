#pragma once
// A track surface's deviation from its design position as a function of the station: the
// interface that random samples, measured profiles and beam joints implement (conventions:
// model/track/irregularity.hpp).

namespace monovbi {

/// Which surface a spectrum or profile describes: the running surface (vertical profile)
/// or the guide and stabilising surfaces (alignment, lateral).
enum class ProfileKind { vertical, lateral };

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

}  // namespace monovbi
