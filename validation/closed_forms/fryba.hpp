#pragma once
// Frýba's closed form for a constant force crossing a simply supported beam
// (docs/validation.md), on the beam of scenarios/fryba.toml.

#include <algorithm>
#include <cmath>
#include <numbers>

namespace monovbi::closed_forms::fryba {

constexpr double pi = std::numbers::pi;
// Frýba's beam (scenarios/fryba.toml): L = 25 m, EI = 2.87e9 × 2.9 N·m², m = 2303 kg/m.
constexpr double L = 25.0, EI = 2.87e9 * 2.9, m = 2303.0;
inline const double omega1 = pi * pi / (L * L) * std::sqrt(EI / m);
inline const double f1 = omega1 / (2 * pi);

/// Frýba's modal series for the mid-span deflection under a force crossing an undamped
/// simply supported beam, over the static deflection P L³/(48 EI), maximised over the
/// crossing on a fine grid. At α = 1 the first term's 0/0 is the limit α → 1, taken
/// symmetrically at α = 1 ± 1e-6 (error O(1e-12)).
inline double fryba_daf(double alpha) {
  if (alpha == 1.0) return 0.5 * (fryba_daf(1.0 - 1e-6) + fryba_daf(1.0 + 1e-6));
  const double v = alpha * 2 * f1 * L, crossing = L / v;
  double best = 0.0;
  constexpr int samples = 100000;
  for (int i = 0; i <= samples; ++i) {
    const double t = crossing * i / samples;
    double w = 0.0;
    for (int j = 1; j <= 199; j += 2) {  // sin(jπ/2) = 0 for even j
      const double jj = j * j;
      w += std::sin(j * pi / 2) / (jj * (jj - alpha * alpha)) *
           (std::sin(j * pi * v * t / L) - alpha / j * std::sin(jj * omega1 * t));
    }
    best = std::max(best, w * 2 / std::pow(pi, 4) * 48);  // (2PL³/π⁴EI)/(PL³/48EI)
  }
  return best;
}

}  // namespace monovbi::closed_forms::fryba
