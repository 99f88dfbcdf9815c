#include "model/track/irregularity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace monovbi {

// ---- the track

TrackIrregularity::TrackIrregularity(std::shared_ptr<const Profile> vertical, std::shared_ptr<const Profile> lateral)
    : vertical_(std::move(vertical)), lateral_(std::move(lateral)) {}

TrackIrregularity::TrackIrregularity(std::shared_ptr<const Profile> vertical, std::shared_ptr<const Profile> lateral,
                                     std::shared_ptr<const Profile> stabilising)
    : vertical_(std::move(vertical)),
      lateral_(std::move(lateral)),
      stabilising_(std::move(stabilising)),
      own_stabilising_(true) {}

TrackIrregularity TrackIrregularity::sample(const Spectrum& vertical, const Spectrum& lateral, std::uint64_t seed,
                                            const SamplingSpec& sampling, const std::optional<Spectrum>& stabilising) {
  sampling.validate();
  const auto make = [&](const Spectrum& s, IrregularityStream stream) -> std::shared_ptr<const Profile> {
    if (s.is_zero()) return nullptr;
    return std::make_shared<const SpectralProfile>(s, sampling, seed, static_cast<std::uint64_t>(stream));
  };
  auto v = make(vertical, IrregularityStream::vertical);
  auto l = make(lateral, IrregularityStream::lateral);
  if (!stabilising) return {std::move(v), std::move(l)};
  return {std::move(v), std::move(l), make(*stabilising, IrregularityStream::stabilising)};
}

TrackIrregularity TrackIrregularity::measured(const MeasuredProfiles& profiles) {
  return {profiles.vertical, profiles.lateral};
}

// ---- Beam joints

void JointSpec::validate() const {
  if (span_starts.size() < 2) throw std::invalid_argument("joints need a bridge of at least one span");
  const std::size_t joints = span_starts.size() - 2;
  for (const auto* values : {&vertical_step, &lateral_step, &kink})
    if (values->size() != joints)
      throw std::invalid_argument(fmt::format("{} value(s) for {} joint(s)", values->size(), joints));
  if (!(length > 0.0) || !std::isfinite(length)) throw std::invalid_argument("the blending length must be positive (m)");
  for (std::size_t i = 0; i + 1 < span_starts.size(); ++i)
    if (!(span_starts[i + 1] - span_starts[i] > length))
      throw std::invalid_argument(fmt::format("the blending length ({} m) must be shorter than every span", length));
}

namespace {

/// The quintic smoothstep S(t) = 10t³ − 15t⁴ + 6t⁵ on [0, 1] (0 below, 1 above) with its
/// first two derivatives in t: C² at both ends.
std::array<double, 3> smoothstep(double t) {
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  if (t >= 1.0) return {1.0, 0.0, 0.0};
  const double t2 = t * t;
  return {t2 * t * (10.0 - 15.0 * t + 6.0 * t2), 30.0 * t2 * (1.0 - t) * (1.0 - t), 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t)};
}

}  // namespace

JointProfile::JointProfile(const JointSpec& spec, ProfileKind kind)
    : stations_(spec.span_starts.begin() + 1, spec.span_starts.end() - 1),
      steps_(kind == ProfileKind::vertical ? spec.vertical_step : spec.lateral_step),
      kinks_(kind == ProfileKind::vertical ? spec.kink : std::vector<double>(stations_.size(), 0.0)),
      span_starts_(spec.span_starts),
      length_(spec.length) {
  spec.validate();
  passed_steps_.assign(1, 0.0);
  for (double h : steps_) passed_steps_.push_back(passed_steps_.back() + h);
}

ProfilePoint JointProfile::at(double x) const {
  ProfilePoint p;
  const double l = length_;
  // The joints whose blend lies behind x add their whole step; at most one blends at x, since
  // every span is longer than the blend (validate).
  const auto passed = static_cast<std::size_t>(
      std::upper_bound(stations_.begin(), stations_.end(), x - 0.5 * l) - stations_.begin());
  p.value = passed_steps_[passed];
  if (passed < stations_.size() && x - stations_[passed] > -0.5 * l) {
    const std::size_t j = passed;
    const double u = x - stations_[j], t = u / l + 0.5;
    const auto [S, dS, d2S] = smoothstep(t);
    // The step, blended: h·S.
    p.value += steps_[j] * S, p.slope += steps_[j] * dS / l, p.curvature += steps_[j] * d2S / (l * l);
    if (kinks_[j] != 0.0) {
      // The kink's corner replaced by the smooth a(u), a' = 2S − 1, equal to |u| outside the
      // blend: (θ/2)(a − |u|) added to the spans' cubics below.
      const double I = t * t * t * t * (2.5 + t * (-3.0 + t));  // ∫₀ᵗ S
      const double a = l * (2.0 * I - t) + 0.5 * l;
      p.value += 0.5 * kinks_[j] * (a - std::abs(u));
      p.slope += 0.5 * kinks_[j] * (2.0 * S - 1.0 - (u > 0.0 ? 1.0 : -1.0));
      p.curvature += kinks_[j] * dS / l;
    }
  }
  // Each span's cubic: zero at its ends, slope +θ/2 after the joint it starts at and −θ/2
  // before the joint it ends at, so that the slope rises by θ across a joint.
  const auto span = std::upper_bound(span_starts_.begin(), span_starts_.end(), x) - span_starts_.begin() - 1;
  if (span >= 0 && span + 1 < static_cast<std::ptrdiff_t>(span_starts_.size())) {
    const auto i = static_cast<std::size_t>(span);
    const double start = span_starts_[i], L = span_starts_[i + 1] - start, xi = (x - start) / L;
    const double s0 = i >= 1 ? 0.5 * kinks_[i - 1] : 0.0;            // the joint at its start
    const double s1 = i < kinks_.size() ? -0.5 * kinks_[i] : 0.0;    // the joint at its end
    if (s0 != 0.0 || s1 != 0.0) {
      const double xi2 = xi * xi;
      p.value += L * (s0 * (xi - 2.0 * xi2 + xi2 * xi) + s1 * (xi2 * xi - xi2));
      p.slope += s0 * (1.0 - 4.0 * xi + 3.0 * xi2) + s1 * (3.0 * xi2 - 2.0 * xi);
      p.curvature += (s0 * (-4.0 + 6.0 * xi) + s1 * (6.0 * xi - 2.0)) / L;
    }
  }
  return p;
}

ProfilePoint SumProfile::at(double x) const {
  const ProfilePoint a = a_->at(x), b = b_->at(x);
  return {a.value + b.value, a.slope + b.slope, a.curvature + b.curvature};
}

ProfilePoint ScaledProfile::at(double x) const {
  const ProfilePoint p = profile_->at(x);
  return {factor_ * p.value, factor_ * p.slope, factor_ * p.curvature};
}

TrackIrregularity TrackIrregularity::scaled(double vertical, double lateral) const {
  const auto scale = [](const std::shared_ptr<const Profile>& profile,
                        double factor) -> std::shared_ptr<const Profile> {
    if (!profile || factor == 1.0) return profile;
    return std::make_shared<const ScaledProfile>(profile, factor);
  };
  TrackIrregularity result = *this;
  result.vertical_ = scale(vertical_, vertical);
  result.lateral_ = scale(lateral_, lateral);
  result.stabilising_ = scale(stabilising_, lateral);
  return result;
}

TrackIrregularity TrackIrregularity::with_joints(const JointSpec& joints) const {
  const auto add = [](const std::shared_ptr<const Profile>& base,
                      std::shared_ptr<const Profile> joint) -> std::shared_ptr<const Profile> {
    return base ? std::make_shared<const SumProfile>(base, std::move(joint)) : joint;
  };
  const auto vertical = std::make_shared<const JointProfile>(joints, ProfileKind::vertical);
  const auto lateral = std::make_shared<const JointProfile>(joints, ProfileKind::lateral);
  if (!own_stabilising_) return {add(vertical_, vertical), add(lateral_, lateral)};
  return {add(vertical_, vertical), add(lateral_, lateral), add(stabilising_, lateral)};
}

}  // namespace monovbi
