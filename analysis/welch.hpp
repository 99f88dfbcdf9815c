#pragma once
// Welch's estimate of a uniformly sampled profile's one-sided PSD, over the spatial circular
// frequency Ω in rad/m (the conventions of model/track/irregularity.hpp).

#include <cstddef>
#include <span>
#include <vector>

namespace monovbi {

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
