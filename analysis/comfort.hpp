#pragma once
// Ride comfort measures of an acceleration record (docs/comfort.md):
// - ISO 2631-1:1997 frequency weightings Wk (vertical) and Wd (horizontal), realised from the
//   standard's Annex A transfer functions and discretised by the bilinear transform, and the
//   weighted RMS a_w;
// - the Sperling ride index Wz (vertical and lateral), per spectral line of an FFT, in the
//   GB 5599-1985 form W = 0.896 (a³ F(f)/f)^(1/10), a in cm/s², over 0.5–40 Hz.

#include <complex>

#include "analysis/filter.hpp"
#include "analysis/signal.hpp"

namespace monovbi::analysis {

enum class Axis { vertical, lateral };

enum class Iso2631Weighting {
  Wk,  ///< vertical (z), seated/standing/recumbent, health and comfort
  Wd,  ///< horizontal (x, y)
};

/// The weighting for a direction: Wk vertical, Wd lateral.
Iso2631Weighting comfort_weighting(Axis axis);

/// The standard's analog weighting H(j2πf) = H_h H_l H_t H_s (Annex A, Table A.2): band
/// limiting (0.4 Hz high-pass, 100 Hz low-pass, both Butterworth Q = 1/√2), the
/// acceleration–velocity transition and, for Wk, the upward step (normalised to a gain of 1
/// at high frequency, as the standard's Table 3 values are).
std::complex<double> iso2631_analog_response(Iso2631Weighting weighting, double frequency_hz);

/// Lowest sampling rate (Hz) accepted for the ISO 2631-1 weighting. The bilinear transform
/// compresses frequencies near Nyquist; at 500 Hz the digital gain is within 0.5 % of the
/// analog one up to 20 Hz, 1.7 % at 40 Hz and 5.8 % at 80 Hz, the top of the comfort band
/// (error ≈ 2–3 (f/fs)², docs/comfort.md has the table).
inline constexpr double kIso2631MinimumRateHz = 500.0;

/// The weighting as four biquads at sample_rate_hz: each analog section by the bilinear
/// transform with its characteristic frequencies pre-warped, so that the 0.4 Hz and 100 Hz
/// band limits and the transition corners sit exactly where the standard puts them. Throws
/// std::invalid_argument below kIso2631MinimumRateHz.
SosFilter iso2631_filter(Iso2631Weighting weighting, double sample_rate_hz);

/// Frequency-weighted RMS acceleration a_w (units of the record, e.g. m/s²): the record
/// filtered causally from rest (as a vibration meter does), RMS over the whole record.
double weighted_rms(const Record& acceleration, Iso2631Weighting weighting);

/// Band of the Sperling evaluation, Hz (GB 5599-1985: 0.5–40 Hz).
inline constexpr double kSperlingLowHz = 0.5, kSperlingHighHz = 40.0;

/// The correction (frequency weighting) factor F(f) of the Sperling index.
/// vertical: 0.325 f² (0.5–5.9 Hz), 400/f² (5.9–20 Hz), 1 (> 20 Hz);
/// lateral:  0.8 f² (0.5–5.4 Hz), 650/f² (5.4–26 Hz), 1 (> 26 Hz).
double sperling_correction(Axis axis, double frequency_hz);

/// Sperling ride index of an acceleration record in m/s²: the mean is removed, the record
/// transformed by an FFT (rectangular window), and each line f_i in [0.5, 40] Hz with
/// single-sided amplitude a_i (cm/s²) contributes W_i = 0.896 (a_i³ F(f_i)/f_i)^(1/10);
/// W = (Σ W_i¹⁰)^(1/10). Throws std::invalid_argument when the rate is at most 80 Hz (the
/// band would reach Nyquist) or the record is shorter than 2 s (no line below 0.5 Hz).
double sperling_index(const Record& acceleration, Axis axis);

}  // namespace monovbi::analysis
