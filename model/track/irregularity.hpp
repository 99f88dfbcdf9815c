#pragma once
// Track irregularity: the profiles every contact reads, from power spectral densities of the
// surfaces' deviations from their design position (model/track/spectra.hpp), random samples of them
// (model/track/spectral_sampling.hpp), measured profiles (model/track/measured_profiles.hpp) and the beam
// joints. This header includes all of them. The Welch estimate that checks a sample against its
// target spectrum is analysis/welch.hpp.
//
// Conventions (SI throughout):
// - Ω is the spatial circular frequency in rad/m (Ω = 2π/λ, λ the wavelength in m).
// - S(Ω) is the ONE-SIDED PSD over Ω > 0 in m²/(rad/m): the variance of the profile in a
//   band is ∫ S(Ω) dΩ over it, with no factor 2 or 2π. This is the FRA formulas' own
//   convention (Hamid & Yang 1981, S in cm²/(rad/m), converted here by 1 cm² = 1e-4 m²),
//   and the one that reproduces the check values of docs/irregularity.md:
//   class 6 over wavelengths 1–50 m gives 2.2988 mm RMS, 1–30 m 1.6392 mm, class 5
//   vertical 1–50 m 5.7146 mm. (Read as two-sided, the same numbers would give √2 less;
//   as a density per cycle/m, √(2π) more.)
// - A profile r(x) in m at station x (m, the contacts' s = v·t − offset, negative on the
//   approach): the vertical profile is the running surface's deviation along the section's
//   up direction; the lateral profile is the guide surfaces' deviation along the section's
//   +y (to the left of travel), both faces together (alignment, not gauge). The sign matters
//   only for measured profiles; a random sample is symmetric.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "model/track/measured_profiles.hpp"
#include "model/track/profile.hpp"
#include "model/track/spectra.hpp"
#include "model/track/spectral_sampling.hpp"

namespace monovbi {

// ---------------------------------------------------------------------------------------
// Beam joints

/// The joints between a viaduct's spans, as profiles: at each joint a step of the surface
/// and an angular kink, every one blended over `length` (the tyres' contact length) by a C²
/// quintic, so that the tyres cross them smoothly.
struct JointSpec {
  std::vector<double> span_starts;  ///< m, stations of the span ends, bridge start and end included
  /// Per joint (span_starts.size() − 2 values, joint k between spans k and k+1):
  std::vector<double> vertical_step;  ///< m, the next span's surface higher by this
  std::vector<double> lateral_step;   ///< m, the next span's guide faces shifted toward +y
  /// rad: the vertical profile's slope rises by this across the joint, from the spans' shape:
  /// the cubic per span that vanishes at its ends with end slopes ∓θ/2 at its joints (a
  /// hogging camber θL/8 high for equal kinks; 0 slope at the abutments).
  std::vector<double> kink;
  double length = 0.3;  ///< m, over which each step and kink is blended
  /// Throws std::invalid_argument naming what is wrong.
  void validate() const;
};

/// One direction's joint profile (vertical: steps and kinks; lateral: steps).
class JointProfile final : public Profile {
 public:
  JointProfile(const JointSpec& spec, ProfileKind kind);
  [[nodiscard]] ProfilePoint at(double x) const override;

 private:
  std::vector<double> stations_, steps_, kinks_, span_starts_;
  std::vector<double> passed_steps_;  // [j]: the sum of the first j steps
  double length_;
};

/// The sum of two profiles (a random sample and the joints).
class SumProfile final : public Profile {
 public:
  SumProfile(std::shared_ptr<const Profile> a, std::shared_ptr<const Profile> b) : a_(std::move(a)), b_(std::move(b)) {}
  [[nodiscard]] ProfilePoint at(double x) const override;

 private:
  std::shared_ptr<const Profile> a_, b_;
};

/// A profile times a factor: a spectrum's amplitude scaled, its PSD by the factor's square.
class ScaledProfile final : public Profile {
 public:
  ScaledProfile(std::shared_ptr<const Profile> profile, double factor) : profile_(std::move(profile)), factor_(factor) {}
  [[nodiscard]] ProfilePoint at(double x) const override;

 private:
  std::shared_ptr<const Profile> profile_;
  double factor_;
};

/// The irregularity every contact reads at its own station: the running surface's vertical
/// profile, the guide surfaces' lateral profile and the stabilising surfaces' lateral
/// profile (the guide one unless given its own). An unset profile is zero everywhere and
/// costs nothing; a default-constructed TrackIrregularity is a smooth track.
class TrackIrregularity {
 public:
  TrackIrregularity() = default;
  /// A null profile is zero. The stabilising surfaces follow the guide surfaces.
  TrackIrregularity(std::shared_ptr<const Profile> vertical, std::shared_ptr<const Profile> lateral);
  /// The stabilising surfaces with their own profile (null: smooth).
  TrackIrregularity(std::shared_ptr<const Profile> vertical, std::shared_ptr<const Profile> lateral,
                    std::shared_ptr<const Profile> stabilising);

  /// Random samples: vertical from stream `vertical`, lateral from `lateral`, and, when
  /// `stabilising` is given, its own sample from stream `stabilising`. A zero spectrum
  /// (none) leaves its profile null, so it costs nothing to read.
  static TrackIrregularity sample(const Spectrum& vertical, const Spectrum& lateral, std::uint64_t seed,
                                  const SamplingSpec& sampling, const std::optional<Spectrum>& stabilising = {});
  static TrackIrregularity measured(const MeasuredProfiles& profiles);

  [[nodiscard]] ProfilePoint vertical(double x) const { return read(vertical_, x); }
  [[nodiscard]] ProfilePoint lateral(double x) const { return read(lateral_, x); }
  [[nodiscard]] ProfilePoint stabilising(double x) const { return read(own_stabilising_ ? stabilising_ : lateral_, x); }
  [[nodiscard]] bool is_smooth() const { return !vertical_ && !lateral_ && !stabilising_; }
  /// This irregularity with the joints' profiles added: the vertical one to the running
  /// surface, the lateral one to the guide and the stabilising faces alike (a joint's step
  /// shifts the whole beam end).
  [[nodiscard]] TrackIrregularity with_joints(const JointSpec& joints) const;
  /// This irregularity with its vertical profile times `vertical` and its lateral ones (guide
  /// and stabilising faces) times `lateral`; a factor of 1 leaves its profile as it is.
  [[nodiscard]] TrackIrregularity scaled(double vertical, double lateral) const;

 private:
  static ProfilePoint read(const std::shared_ptr<const Profile>& p, double x) { return p ? p->at(x) : ProfilePoint{}; }
  std::shared_ptr<const Profile> vertical_, lateral_, stabilising_;
  bool own_stabilising_ = false;
};

}  // namespace monovbi
