#pragma once
// Horizontal alignment and superelevation of the track centreline: straights, circular
// arcs and clothoid transitions in travel order. Pure geometry: no mechanics in here.
//
// Conventions (SI: m, rad, 1/m):
// - Global frame X, Y horizontal, Z up. The track starts at the origin heading +X; the
//   centreline stays in the plane Z = 0 (no vertical profile).
// - Station s (m) along the centreline, 0 ≤ s ≤ length().
// - Heading ψ (rad): angle of the tangent from +X, counter-clockwise seen from above,
//   ψ(0) = 0, continuous and not wrapped (it may leave (−π, π]).
// - Signed curvature κ (1/m): κ > 0 for a RIGHT-hand curve (centre on the −y side), so that
//   +y points to the outside of the curve, as the project's "y toward the outside of the
//   curve" requires; κ < 0 for a left-hand curve, where +y points to the INSIDE. The heading
//   turns clockwise on a right-hand curve: ψ(s) = −∫₀ˢ κ ds, X = ∫cos ψ ds, Y = ∫sin ψ ds.
// - Moving frame at s, stored as the rows of a matrix (global components): the unit tangent
//   t (direction of travel), the lateral y (to the LEFT of travel) and z (up), right-handed,
//   then rotated about t by the cant angle θ₀. θ₀ > 0 lifts the +y side:
//     y = cos θ₀·y_level + sin θ₀·Z,   z = −sin θ₀·y_level + cos θ₀·Z.
//   frame·v gives a global vector's components in the track frame, frame.transpose()·v the
//   reverse.
// - Superelevation is a cross slope e (0.12 = 12 %), θ₀ = atan(e), with the sign that lifts
//   the outer side of the curve: on arcs θ₀ has the sign of κ.
//
// Transitions: a clothoid's curvature varies linearly from the previous segment's curvature
// to the next one's, and its cant ramps from the previous segment's cant to the next one's,
// linearly or along a half cosine. Positions on straights and arcs are closed forms; on
// clothoids, Gauss–Legendre quadrature from precomputed knots (see alignment.cpp).

#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

namespace monovbi {

enum class SegmentKind { straight, arc, clothoid };
enum class CurveDirection { right, left };  ///< seen in the direction of travel
/// Shape of a clothoid's cant ramp in ξ = (s − s_start)/L ∈ [0, 1]:
/// linear: θ₀ = θa + (θb − θa)ξ, the usual track practice; θ₀' jumps at the ends, so θ₀''
///         holds a Dirac there (not representable: at() returns 0; the ends are breakpoints).
/// cosine: θ₀ = θa + (θb − θa)(1 − cos πξ)/2, C¹; θ₀'' is bounded but jumps at the ends.
enum class CantRamp { linear, cosine };

/// Names as written in scenario files ("straight", "arc", "clothoid"; "right", "left";
/// "linear", "cosine"); nullopt for any other name.
std::optional<SegmentKind> segment_kind_from_name(std::string_view name);
std::optional<CurveDirection> curve_direction_from_name(std::string_view name);
std::optional<CantRamp> cant_ramp_from_name(std::string_view name);

/// One segment as given by the user. Fields that do not apply to the kind must keep their
/// defaults (radius, superelevation) or are ignored (direction, ramp); see from_segments.
struct AlignmentSegmentSpec {
  SegmentKind kind = SegmentKind::straight;
  double length = 0.0;  ///< m, > 0
  /// m, arcs only: finite and > 0. Straights and clothoids keep +inf.
  double radius = std::numeric_limits<double>::infinity();
  CurveDirection direction = CurveDirection::right;  ///< arcs only
  /// Cross slope, |e| ≤ 0.2. Arc: a magnitude e ≥ 0, lifting the outer side. Straight:
  /// signed, e > 0 lifts the +y (left) side. Clothoid: must stay 0 (its cant ramps).
  double superelevation = 0.0;
  CantRamp ramp = CantRamp::linear;  ///< clothoids only
};

/// The centreline and track frame at one station.
struct AlignmentPoint {
  Eigen::Vector3d position;  ///< m, global
  Eigen::Matrix3d frame;     ///< rows t, y, z (global components), after the cant rotation
  double heading = 0.0;         ///< ψ, rad
  double curvature = 0.0;       ///< κ, 1/m (> 0: right-hand curve)
  double curvature_rate = 0.0;  ///< dκ/ds, 1/m²
  double cant = 0.0;            ///< θ₀, rad (> 0 lifts +y)
  double cant_rate = 0.0;       ///< dθ₀/ds, rad/m
  double cant_curvature = 0.0;  ///< d²θ₀/ds², rad/m²

  [[nodiscard]] Eigen::Vector3d tangent() const { return frame.row(0).transpose(); }
  [[nodiscard]] Eigen::Vector3d lateral() const { return frame.row(1).transpose(); }
  [[nodiscard]] Eigen::Vector3d normal() const { return frame.row(2).transpose(); }
  /// Rate of rotation of the frame per metre of station, global components:
  /// ω = θ₀'·t − κ·Z, so that d(row)/ds = ω × row for each of t, y, z.
  [[nodiscard]] Eigen::Vector3d frame_rotation_rate() const {
    return cant_rate * tangent() - curvature * Eigen::Vector3d::UnitZ();
  }
};

class Alignment {
 public:
  /// Validates the segments and precomputes each one's start. Throws std::invalid_argument
  /// naming the segment (1-based), the field and its value for: a non-finite or
  /// non-positive length; an arc radius that is not finite and > 0; a radius on a straight
  /// or clothoid; |superelevation| > 0.2 (or < 0 on an arc, or ≠ 0 on a clothoid); a
  /// clothoid first, last or next to another clothoid; a kind, direction or ramp outside
  /// its enum; and a jump in cant between two segments that meet without a clothoid (the
  /// track frame would be discontinuous). Curvature may jump (no transition curve).
  static Alignment from_segments(const std::vector<AlignmentSegmentSpec>& segments);
  static Alignment straight(double length);
  /// One arc over the whole length: the short form `radius = 150, superelevation = 0.12`.
  /// radius = +inf gives a straight, canted by atan(e) lifting the side `direction` would
  /// make the outside (the +y side for right).
  static Alignment circular_arc(double length, double radius, CurveDirection direction,
                                double superelevation);

  [[nodiscard]] double length() const { return segments_.back().end; }
  [[nodiscard]] int segment_count() const { return static_cast<int>(segments_.size()); }
  /// Station of the start of segment i (0-based); segment_start(segment_count()) = length().
  [[nodiscard]] double segment_start(int i) const;

  /// The segment (0-based) holding s. At a boundary it is the segment that starts there
  /// (the last one at s = length()), so at() is right-continuous. Same domain as at().
  [[nodiscard]] int segment_at(double s) const;
  /// Centreline point and frame at station s. Throws std::out_of_range for s outside
  /// [0, length()] by more than 1e-9 m (or NaN); within that, s is moved onto the end.
  /// No allocation. Measured (Release, a shared Xeon core): 8–18 ns on a straight, 20–30 ns
  /// on an arc, 60–130 ns on a clothoid (six sincos).
  [[nodiscard]] AlignmentPoint at(double s) const;
  /// The same, from segment i's formulas: the one-sided limit at its ends. s must lie in
  /// the segment within 1e-9 m.
  [[nodiscard]] AlignmentPoint at(double s, int segment) const;

  /// Interior segment boundaries (ascending) where κ, dκ/ds, θ₀, dθ₀/ds or d²θ₀/ds² jump;
  /// boundaries across which nothing changes (two equal straights) are left out.
  [[nodiscard]] std::vector<double> breakpoints() const;

  /// Tolerance on stations outside the domain, m.
  static constexpr double station_tolerance = 1e-9;

 private:
  struct Segment {
    SegmentKind kind;
    CantRamp ramp;
    double start, end, length;
    double x0, y0, heading0, cos_heading0, sin_heading0;  // at start
    double curvature0, curvature_rate;                   // κ(start), dκ/ds
    double cant0, cant1;                                 // θ₀ at start and end
    double cos_cant, sin_cant;                           // of cant0: constant-cant segments
    int first_knot = 0, knot_count = 0;                  // clothoids: into knots_
    double knot_spacing = 0.0, inverse_knot_spacing = 0.0;
  };
  /// Start of a clothoid sub-interval: the quadrature integrates from here to s.
  struct Knot {
    double station, x, y, heading, cos_heading, sin_heading, curvature;
  };

  Alignment() = default;
  void add_segment(const Segment& segment);
  [[nodiscard]] AlignmentPoint evaluate(double s, const Segment& segment) const;

  std::vector<Segment> segments_;
  std::vector<Knot> knots_;
};

}  // namespace monovbi
