#pragma once
// Digital IIR filters as cascades of second-order sections (biquads): Butterworth low-,
// high- and band-pass designs by the bilinear transform with pre-warped edges, causal and
// zero-phase (forward–backward) filtering, and the frequency response (docs/comfort.md).

#include <complex>
#include <vector>

namespace monovbi::analysis {

/// H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²).
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

/// An analog section H(s) = (n2 s² + n1 s + n0) / (d2 s² + d1 s + d0); a first-order
/// section has n2 = d2 = 0.
struct AnalogSection {
  double n2 = 0, n1 = 0, n0 = 1, d2 = 0, d1 = 0, d0 = 1;
};

/// The bilinear transform s = 2 fs (1 − z⁻¹)/(1 + z⁻¹) of one analog section. It maps the
/// analog frequency 2 fs tan(π f/fs) to f; callers pre-warp the frequencies they need exact.
Biquad bilinear(const AnalogSection& section, double sample_rate_hz);

/// Analog angular frequency (rad/s) that the bilinear transform at sample_rate_hz maps to
/// frequency_hz: 2 fs tan(π f/fs). Needs 0 < f < fs/2.
double prewarp(double frequency_hz, double sample_rate_hz);

/// A cascade of biquads at a fixed sampling rate.
class SosFilter {
 public:
  SosFilter() = default;
  SosFilter(std::vector<Biquad> sections, double sample_rate_hz);

  [[nodiscard]] const std::vector<Biquad>& sections() const { return sections_; }
  [[nodiscard]] double sample_rate_hz() const { return sample_rate_hz_; }

  /// Complex gain at frequency_hz.
  [[nodiscard]] std::complex<double> response(double frequency_hz) const;
  /// Causal filtering from rest (the instrument's view; starts with a transient).
  [[nodiscard]] std::vector<double> apply(const std::vector<double>& x) const;
  /// Zero-phase forward–backward filtering: gain |H|², no phase shift, no delay. The record
  /// is extended at both ends by its odd reflection and each pass starts in the steady state
  /// of its first sample, so that edge transients stay small.
  [[nodiscard]] std::vector<double> apply_zero_phase(const std::vector<double>& x) const;

 private:
  std::vector<double> pass(const std::vector<double>& x, bool steady_start) const;
  std::vector<Biquad> sections_;
  double sample_rate_hz_ = 1.0;
};

/// Butterworth designs of order ≥ 1 (maximally flat; |H| = 1/√2, i.e. −3.01 dB, at each
/// edge after pre-warping). Throws std::invalid_argument for an order < 1 or an edge outside
/// (0, fs/2).
SosFilter butterworth_lowpass(int order, double cutoff_hz, double sample_rate_hz);
SosFilter butterworth_highpass(int order, double cutoff_hz, double sample_rate_hz);
/// Band-pass from the order-N low-pass prototype by s → (s² + Ω₀²)/(B s): 2N poles, N
/// sections, |H| = 1 at the geometric centre of the pre-warped edges.
SosFilter butterworth_bandpass(int order, double low_hz, double high_hz, double sample_rate_hz);

}  // namespace monovbi::analysis
