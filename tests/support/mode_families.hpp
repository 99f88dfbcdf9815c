#pragma once
// Frequencies of the bridge's out-of-plane (vertical bending and torsion) and in-plane
// (lateral and axial) mode families, for the curved-girder checks.

#include <functional>
#include <vector>

#include "model/bridge/modal_analysis.hpp"

namespace monovbi::testing {

/// The lowest `count` frequencies (Hz) among the lowest 60 modes whose modal mass is
/// mostly in the family that `share` measures.
inline std::vector<double> family_frequencies(const Bridge& bridge, std::size_t count,
                                              const std::function<double(const Mode&)>& share) {
  std::vector<double> f;
  for (const Mode& m : modal_analysis(bridge, 60))
    if (share(m) > 0.5 && f.size() < count) f.push_back(m.frequency_hz);
  return f;
}

inline std::vector<double> out_of_plane_hz(const Bridge& bridge, std::size_t count) {
  return family_frequencies(bridge, count, [](const Mode& m) { return m.vertical_share + m.torsional_share; });
}

inline std::vector<double> in_plane_hz(const Bridge& bridge, std::size_t count) {
  return family_frequencies(bridge, count, [](const Mode& m) { return m.lateral_share + m.axial_share; });
}

}  // namespace monovbi::testing
