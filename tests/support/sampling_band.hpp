#pragma once
// A sampling specification over [0, length] for a wavelength band, as the irregularity
// tests use it.

#include "model/track/irregularity.hpp"

namespace monovbi::testing {

inline SamplingSpec band(double lambda_min, double lambda_max, double length) {
  SamplingSpec s;
  s.wavelength_min = lambda_min;
  s.wavelength_max = lambda_max;
  s.x_start = 0.0;
  s.x_end = length;
  return s;
}

}  // namespace monovbi::testing
