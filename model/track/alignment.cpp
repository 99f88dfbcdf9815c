#include "model/track/alignment.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace monovbi {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double max_superelevation = 0.2;

// Clothoid sub-intervals are at most this long and turn the tangent by at most about
// max_knot_turn (rad) through either κ·h or κ'·h²/2, so that the 4-point Gauss–Legendre
// rule (order 8) on one sub-interval is exact to round-off: its error is of order
// h·(turn)⁸/(8!·…) ≈ 1e-17 m (measured in tests/test_alignment.cpp).
constexpr double max_knot_spacing = 10.0;  // m
constexpr double max_knot_turn = 0.1;      // rad

// Gauss–Legendre nodes and weights on [−1, 1], 4 points.
constexpr std::array<double, 4> gauss4_node{-0.8611363115940526, -0.3399810435848563,
                                        0.3399810435848563, 0.8611363115940526};
constexpr std::array<double, 4> gauss4_weight{0.3478548451374538, 0.6521451548625461,
                                          0.6521451548625461, 0.3478548451374538};

const char* name_of(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::straight: return "straight";
    case SegmentKind::arc: return "arc";
    case SegmentKind::clothoid: return "clothoid";
  }
  return "?";
}

[[noreturn]] void reject(std::size_t index, std::string_view field, const std::string& value,
                         std::string_view problem) {
  throw std::invalid_argument(
      fmt::format("alignment segment {}: {} = {}: {}", index + 1, field, value, problem));
}
[[noreturn]] void reject(std::size_t index, std::string_view field, double value,
                         std::string_view problem) {
  reject(index, field, fmt::format("{}", value), problem);
}

[[noreturn]] void station_out_of_range(double s, double low, double high) {
  throw std::out_of_range(
      fmt::format("alignment station s = {} m outside [{}, {}] m", s, low, high));
}

double direction_sign(CurveDirection direction) {
  return direction == CurveDirection::right ? 1.0 : -1.0;
}

// Curvature and cant of a straight or an arc (both constant along it).
double constant_curvature(const AlignmentSegmentSpec& spec) {
  return spec.kind == SegmentKind::arc ? direction_sign(spec.direction) / spec.radius : 0.0;
}
double constant_cant(const AlignmentSegmentSpec& spec) {
  const double theta = std::atan(spec.superelevation);
  return spec.kind == SegmentKind::arc ? direction_sign(spec.direction) * theta : theta;
}

void validate(const std::vector<AlignmentSegmentSpec>& segments) {
  if (segments.empty()) throw std::invalid_argument("an alignment needs at least one segment");
  const std::size_t n = segments.size();
  for (std::size_t i = 0; i < n; ++i) {
    const AlignmentSegmentSpec& spec = segments[i];
    const int kind = static_cast<int>(spec.kind);
    if (kind < 0 || kind > static_cast<int>(SegmentKind::clothoid))
      reject(i, "kind", std::to_string(kind), "not straight, arc or clothoid");
    if (!std::isfinite(spec.length) || spec.length <= 0)
      reject(i, "length", spec.length, "must be finite and > 0 m");
    if (!std::isfinite(spec.superelevation) || std::abs(spec.superelevation) > max_superelevation)
      reject(i, "superelevation", spec.superelevation, "must be a slope of at most 0.2 in size");
    switch (spec.kind) {
      case SegmentKind::arc: {
        if (!(std::isfinite(spec.radius) && spec.radius > 0))
          reject(i, "radius", spec.radius, "an arc needs a finite radius > 0 m");
        const int direction = static_cast<int>(spec.direction);
        if (direction < 0 || direction > static_cast<int>(CurveDirection::left))
          reject(i, "direction", std::to_string(direction), "not right or left");
        if (spec.superelevation < 0)
          reject(i, "superelevation", spec.superelevation,
                 "an arc's superelevation is a magnitude >= 0 (it lifts the outer side)");
        break;
      }
      case SegmentKind::straight:
      case SegmentKind::clothoid:
        if (!(std::isinf(spec.radius) && spec.radius > 0))
          reject(i, "radius", spec.radius, fmt::format("only an arc has a radius, not a {}",
                                                       name_of(spec.kind)));
        break;
    }
    if (spec.kind != SegmentKind::clothoid) continue;
    const int ramp = static_cast<int>(spec.ramp);
    if (ramp < 0 || ramp > static_cast<int>(CantRamp::cosine))
      reject(i, "ramp", std::to_string(ramp), "not linear or cosine");
    if (spec.superelevation != 0)
      reject(i, "superelevation", spec.superelevation,
             "a clothoid's cant ramps between its neighbours' and takes none of its own");
    if (i == 0 || i + 1 == n)
      reject(i, "kind", "clothoid",
             fmt::format("a clothoid needs a straight or an arc {} it", i == 0 ? "before" : "after"));
    if (segments[i + 1].kind == SegmentKind::clothoid)
      reject(i, "kind", "clothoid",
             fmt::format("segment {} is a clothoid too; a clothoid joins a straight or an arc "
                         "to a straight or an arc", i + 2));
  }
  // Without a transition the cant would jump, and with it the track frame.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const AlignmentSegmentSpec &a = segments[i], &b = segments[i + 1];
    if (a.kind == SegmentKind::clothoid || b.kind == SegmentKind::clothoid) continue;
    if (std::abs(constant_cant(a) - constant_cant(b)) > 1e-12)
      reject(i + 1, "superelevation", b.superelevation,
             fmt::format("the cant jumps from {} rad (segment {}) to {} rad; put a clothoid "
                         "between them", constant_cant(a), i + 1, constant_cant(b)));
  }
}

// ∫₀^v (cos φ, sin φ) dw with φ(w) = −w(κ + κ'w/2): the position change in the frame of
// the tangent at w = 0, by 4-point Gauss–Legendre.
struct LocalStep {
  double dx, dy;
};
inline LocalStep clothoid_step(double v, double curvature, double curvature_rate) {
  double sum_cos = 0.0, sum_sin = 0.0;
  for (std::size_t j = 0; j < gauss4_node.size(); ++j) {
    const double w = 0.5 * v * (1.0 + gauss4_node[j]);
    const double phi = -w * (curvature + 0.5 * curvature_rate * w);
    sum_cos += gauss4_weight[j] * std::cos(phi);
    sum_sin += gauss4_weight[j] * std::sin(phi);
  }
  return {0.5 * v * sum_cos, 0.5 * v * sum_sin};
}

}  // namespace

std::optional<SegmentKind> segment_kind_from_name(std::string_view name) {
  if (name == "straight") return SegmentKind::straight;
  if (name == "arc") return SegmentKind::arc;
  if (name == "clothoid") return SegmentKind::clothoid;
  return std::nullopt;
}

std::optional<CurveDirection> curve_direction_from_name(std::string_view name) {
  if (name == "right") return CurveDirection::right;
  if (name == "left") return CurveDirection::left;
  return std::nullopt;
}

std::optional<CantRamp> cant_ramp_from_name(std::string_view name) {
  if (name == "linear") return CantRamp::linear;
  if (name == "cosine") return CantRamp::cosine;
  return std::nullopt;
}

Alignment Alignment::from_segments(const std::vector<AlignmentSegmentSpec>& specs) {
  validate(specs);
  Alignment alignment;
  alignment.segments_.reserve(specs.size());
  double start = 0.0, x = 0.0, y = 0.0, heading = 0.0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const AlignmentSegmentSpec& spec = specs[i];
    Segment seg{};
    seg.kind = spec.kind;
    seg.ramp = spec.ramp;
    seg.start = start;
    seg.length = spec.length;
    seg.end = start + spec.length;
    seg.x0 = x;
    seg.y0 = y;
    seg.heading0 = heading;
    seg.cos_heading0 = std::cos(heading);
    seg.sin_heading0 = std::sin(heading);
    if (spec.kind == SegmentKind::clothoid) {
      // Neighbours are straights or arcs (validated): their κ and θ₀ are constants.
      seg.curvature0 = constant_curvature(specs[i - 1]);
      seg.curvature_rate = (constant_curvature(specs[i + 1]) - seg.curvature0) / spec.length;
      seg.cant0 = constant_cant(specs[i - 1]);
      seg.cant1 = constant_cant(specs[i + 1]);
    } else {
      seg.curvature0 = constant_curvature(spec);
      seg.curvature_rate = 0.0;
      seg.cant0 = seg.cant1 = constant_cant(spec);
    }
    seg.cos_cant = std::cos(seg.cant0);
    seg.sin_cant = std::sin(seg.cant0);
    alignment.add_segment(seg);
    const AlignmentPoint end = alignment.evaluate(seg.end, alignment.segments_.back());
    start = seg.end;
    x = end.position.x();
    y = end.position.y();
    heading = end.heading;
  }
  return alignment;
}

void Alignment::add_segment(const Segment& segment) {
  Segment seg = segment;
  if (seg.kind == SegmentKind::clothoid) {
    const double kappa_max =
        std::max(std::abs(seg.curvature0), std::abs(seg.curvature0 + seg.curvature_rate * seg.length));
    double spacing = max_knot_spacing;
    if (kappa_max > 0) spacing = std::min(spacing, max_knot_turn / kappa_max);
    if (seg.curvature_rate != 0)
      spacing = std::min(spacing, std::sqrt(2 * max_knot_turn / std::abs(seg.curvature_rate)));
    seg.knot_count = static_cast<int>(std::ceil(seg.length / spacing));
    seg.knot_spacing = seg.length / seg.knot_count;
    seg.inverse_knot_spacing = 1.0 / seg.knot_spacing;
    seg.first_knot = static_cast<int>(knots_.size());
    // Knot headings and curvatures are closed forms; positions accumulate one quadrature
    // per sub-interval, the same one at() uses, so at(knot station) is the knot exactly.
    double x = seg.x0, y = seg.y0;
    for (int k = 0; k < seg.knot_count; ++k) {
      const double u = k * seg.knot_spacing;
      Knot knot{};
      knot.station = seg.start + u;
      knot.x = x;
      knot.y = y;
      knot.heading = seg.heading0 - u * (seg.curvature0 + 0.5 * seg.curvature_rate * u);
      knot.cos_heading = std::cos(knot.heading);
      knot.sin_heading = std::sin(knot.heading);
      knot.curvature = seg.curvature0 + seg.curvature_rate * u;
      knots_.push_back(knot);
      const LocalStep step = clothoid_step(seg.knot_spacing, knot.curvature, seg.curvature_rate);
      x += knot.cos_heading * step.dx - knot.sin_heading * step.dy;
      y += knot.sin_heading * step.dx + knot.cos_heading * step.dy;
    }
  }
  segments_.push_back(seg);
}

double Alignment::segment_start(int i) const {
  if (i < 0 || i > segment_count())
    throw std::out_of_range(fmt::format("alignment segment index {} outside [0, {}]", i, segment_count()));
  return i == segment_count() ? length() : segments_[i].start;
}

int Alignment::segment_at(double s) const {
  if (!(s >= -station_tolerance && s <= length() + station_tolerance))
    station_out_of_range(s, 0.0, length());
  // Last segment starting at or before s (segments_[0].start = 0).
  const auto it = std::upper_bound(segments_.begin() + 1, segments_.end(), s,
                                   [](double station, const Segment& seg) { return station < seg.start; });
  return static_cast<int>(it - segments_.begin()) - 1;
}

AlignmentPoint Alignment::at(double s) const {
  const int i = segment_at(s);
  return evaluate(std::clamp(s, 0.0, length()), segments_[i]);
}

AlignmentPoint Alignment::at(double s, int segment) const {
  if (segment < 0 || segment >= segment_count())
    throw std::out_of_range(
        fmt::format("alignment segment index {} outside [0, {})", segment, segment_count()));
  const Segment& seg = segments_[segment];
  if (!(s >= seg.start - station_tolerance && s <= seg.end + station_tolerance))
    station_out_of_range(s, seg.start, seg.end);
  return evaluate(std::clamp(s, seg.start, seg.end), seg);
}

AlignmentPoint Alignment::evaluate(double s, const Segment& seg) const {
  const double u = s - seg.start;
  AlignmentPoint p;
  double x = 0, y = 0, c = 0, sn = 0;  // position, cos ψ and sin ψ
  switch (seg.kind) {
    case SegmentKind::straight:
      x = seg.x0 + u * seg.cos_heading0;
      y = seg.y0 + u * seg.sin_heading0;
      c = seg.cos_heading0;
      sn = seg.sin_heading0;
      p.heading = seg.heading0;
      break;
    case SegmentKind::arc: {
      // Half the turn a = κu/2: chord u·sin(a)/a at −a from the start tangent, tangent at
      // −2a. One sincos, and no 1/κ cancellation on flat arcs.
      const double a = 0.5 * seg.curvature0 * u;
      const double sa = std::sin(a), ca = std::cos(a);
      const double chord = a == 0.0 ? u : u * (sa / a);
      const double lx = chord * ca, ly = -chord * sa;
      const double tx = ca * ca - sa * sa, ty = -2 * sa * ca;
      x = seg.x0 + seg.cos_heading0 * lx - seg.sin_heading0 * ly;
      y = seg.y0 + seg.sin_heading0 * lx + seg.cos_heading0 * ly;
      c = seg.cos_heading0 * tx - seg.sin_heading0 * ty;
      sn = seg.sin_heading0 * tx + seg.cos_heading0 * ty;
      p.heading = seg.heading0 - seg.curvature0 * u;
      break;
    }
    case SegmentKind::clothoid: {
      const int k = std::clamp(static_cast<int>(u * seg.inverse_knot_spacing), 0, seg.knot_count - 1);
      const Knot& knot = knots_[seg.first_knot + k];
      const double v = s - knot.station;
      const LocalStep step = clothoid_step(v, knot.curvature, seg.curvature_rate);
      const double phi = -v * (knot.curvature + 0.5 * seg.curvature_rate * v);
      const double cp = std::cos(phi), sp = std::sin(phi);
      x = knot.x + knot.cos_heading * step.dx - knot.sin_heading * step.dy;
      y = knot.y + knot.sin_heading * step.dx + knot.cos_heading * step.dy;
      c = knot.cos_heading * cp - knot.sin_heading * sp;
      sn = knot.sin_heading * cp + knot.cos_heading * sp;
      p.heading = knot.heading + phi;
      break;
    }
  }
  p.curvature = seg.curvature0 + seg.curvature_rate * u;
  p.curvature_rate = seg.curvature_rate;

  double cos_cant = seg.cos_cant, sin_cant = seg.sin_cant;
  p.cant = seg.cant0;
  if (seg.cant1 != seg.cant0) {  // a clothoid's ramp
    const double xi = u / seg.length, rise = seg.cant1 - seg.cant0;
    if (seg.ramp == CantRamp::linear) {
      p.cant = seg.cant0 + rise * xi;
      p.cant_rate = rise / seg.length;
    } else {
      const double cx = std::cos(pi * xi), sx = std::sin(pi * xi);
      p.cant = seg.cant0 + 0.5 * rise * (1.0 - cx);
      p.cant_rate = 0.5 * rise * pi * sx / seg.length;
      p.cant_curvature = 0.5 * rise * pi * pi * cx / (seg.length * seg.length);
    }
    cos_cant = std::cos(p.cant);
    sin_cant = std::sin(p.cant);
  }

  p.position = {x, y, 0.0};
  // Rows t, y = cos θ₀·y_level + sin θ₀·Z, z = −sin θ₀·y_level + cos θ₀·Z, with
  // y_level = (−sin ψ, cos ψ, 0).
  p.frame << c, sn, 0.0,
      -cos_cant * sn, cos_cant * c, sin_cant,
      sin_cant * sn, -sin_cant * c, cos_cant;
  return p;
}

std::vector<double> Alignment::breakpoints() const {
  std::vector<double> stations;
  for (std::size_t i = 0; i + 1 < segments_.size(); ++i) {
    const double b = segments_[i].end;
    const AlignmentPoint before = evaluate(b, segments_[i]), after = evaluate(b, segments_[i + 1]);
    if (before.curvature != after.curvature || before.curvature_rate != after.curvature_rate ||
        before.cant != after.cant || before.cant_rate != after.cant_rate ||
        before.cant_curvature != after.cant_curvature)
      stations.push_back(b);
  }
  return stations;
}

Alignment Alignment::straight(double length) {
  AlignmentSegmentSpec spec;
  spec.kind = SegmentKind::straight;
  spec.length = length;
  return from_segments({spec});
}

Alignment Alignment::circular_arc(double length, double radius, CurveDirection direction,
                                  double superelevation) {
  AlignmentSegmentSpec spec;
  spec.length = length;
  spec.direction = direction;
  spec.superelevation = superelevation;
  if (std::isinf(radius) && radius > 0) {
    if (superelevation < 0)
      reject(0, "superelevation", superelevation,
             "an arc's superelevation is a magnitude >= 0 (it lifts the outer side)");
    spec.kind = SegmentKind::straight;
    spec.superelevation = direction_sign(direction) * superelevation;
  } else {
    spec.kind = SegmentKind::arc;
    spec.radius = radius;
  }
  return from_segments({spec});
}

}  // namespace monovbi
