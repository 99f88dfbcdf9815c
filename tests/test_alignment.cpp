// The horizontal alignment: closed forms on straights and arcs, clothoid positions against
// the Fresnel series and an independent fine integration, cant ramps and frame derivatives
// against finite differences, and the validation of the segment list.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "model/track/alignment.hpp"

namespace monovbi {
namespace {

using std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

AlignmentSegmentSpec straight(double length, double superelevation = 0.0) {
  AlignmentSegmentSpec spec;
  spec.kind = SegmentKind::straight;
  spec.length = length;
  spec.superelevation = superelevation;
  return spec;
}
AlignmentSegmentSpec arc(double length, double radius, CurveDirection direction,
                         double superelevation = 0.0) {
  AlignmentSegmentSpec spec;
  spec.kind = SegmentKind::arc;
  spec.length = length;
  spec.radius = radius;
  spec.direction = direction;
  spec.superelevation = superelevation;
  return spec;
}
AlignmentSegmentSpec clothoid(double length, CantRamp ramp = CantRamp::linear) {
  AlignmentSegmentSpec spec;
  spec.kind = SegmentKind::clothoid;
  spec.length = length;
  spec.ramp = ramp;
  return spec;
}

void expect_orthonormal_right_handed(const Eigen::Matrix3d& frame, double s) {
  EXPECT_LT((frame * frame.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15)
      << "s = " << s;
  EXPECT_NEAR(frame.determinant(), 1.0, 1e-15) << "s = " << s;
}

// ∫₀^u (cos ψ, sin ψ) with ψ = −w²/(2A²): the clothoid from κ = 0 at heading 0, by the
// Fresnel power series (long double): X = u Σ (−1)ⁿ q²ⁿ/((2n)!(4n+1)),
// Y = −u Σ (−1)ⁿ q²ⁿ⁺¹/((2n+1)!(4n+3)), q = u²/(2A²).
Eigen::Vector2d fresnel_clothoid(double u, double A2) {
  const long double q = static_cast<long double>(u) * u / (2.0L * A2);
  long double x = 0, y = 0, term = 1;  // term = qᵐ/m!, m = 2n (cosine) or 2n + 1 (sine)
  for (int m = 0; m < 60; ++m) {
    const long double signed_term = (m / 2) % 2 == 0 ? term : -term;  // (−1)ⁿ
    if (m % 2 == 0) x += signed_term / (2 * m + 1);
    else y -= signed_term / (2 * m + 1);
    term *= q / (m + 1);
  }
  return {static_cast<double>(u * x), static_cast<double>(u * y)};
}

// ∫₀^u (cos ψ, sin ψ) with ψ(w) = ψ₀ − w(κ₀ + κ' w/2), by composite Simpson over [0, L]
// with n intervals in long double, at u = L·k/points for k = 0..points (n a multiple of
// 2·points): an integration independent of the module's quadrature.
std::vector<Eigen::Vector2d> simpson_clothoid(double L, double psi0, double kappa0, double rate,
                                              int n, int points) {
  auto f = [&](long double w) {
    const long double psi = psi0 - w * (kappa0 + 0.5L * rate * w);
    return std::pair{std::cos(psi), std::sin(psi)};
  };
  const long double h = static_cast<long double>(L) / n;
  std::vector<Eigen::Vector2d> result{Eigen::Vector2d::Zero()};
  long double x = 0, y = 0;
  for (int i = 0; i < n; i += 2) {
    const auto [c0, s0] = f(i * h);
    const auto [c1, s1] = f((i + 1) * h);
    const auto [c2, s2] = f((i + 2) * h);
    x += h / 3 * (c0 + 4 * c1 + c2);
    y += h / 3 * (s0 + 4 * s1 + s2);
    if ((i + 2) % (n / points) == 0) result.emplace_back(static_cast<double>(x), static_cast<double>(y));
  }
  return result;
}

// A straight alignment has identity frames, zero curvature and cant, and p(s) = (s, 0, 0)
// exactly.
TEST(Alignment, StraightGivesIdentityFramesAndStationPositions) {
  const Alignment a = Alignment::straight(40.0);
  EXPECT_EQ(a.length(), 40.0);
  EXPECT_TRUE(a.breakpoints().empty());
  for (double s : {0.0, 0.1, 13.7, 39.999, 40.0}) {
    const AlignmentPoint p = a.at(s);
    EXPECT_EQ(p.position, Eigen::Vector3d(s, 0, 0));
    EXPECT_EQ(p.frame, Eigen::Matrix3d::Identity());
    EXPECT_EQ(p.heading, 0.0);
    EXPECT_EQ(p.curvature, 0.0);
    EXPECT_EQ(p.curvature_rate, 0.0);
    EXPECT_EQ(p.cant, 0.0);
    EXPECT_EQ(p.cant_rate, 0.0);
    EXPECT_EQ(p.cant_curvature, 0.0);
  }
}

// A right-hand arc of radius R from the origin heading +X lies on the circle centred at
// (0, −R) (to 1e-12 relative), with κ = 1/R, ψ = −s/R, +y pointing away from the centre,
// an orthonormal right-handed frame, θ₀ = atan(e) > 0 lifting +y (the y row's Z component
// is sin θ₀ > 0) and z leaning toward the centre by θ₀.
TEST(Alignment, RightArcLiesOnItsCircleWithOuterSideLifted) {
  const double R = 150.0, e = 0.12, L = 200.0;
  const Alignment a = Alignment::circular_arc(L, R, CurveDirection::right, e);
  const Eigen::Vector3d centre(0, -R, 0);
  const double theta = std::atan(e);
  for (double s = 0; s <= L; s += 7.3) {
    const AlignmentPoint p = a.at(s);
    EXPECT_NEAR((p.position - centre).norm(), R, 1e-12 * R);
    EXPECT_NEAR(p.position.x(), R * std::sin(s / R), 1e-12 * R);
    EXPECT_NEAR(p.position.y(), -R * (1 - std::cos(s / R)), 1e-12 * R);
    EXPECT_EQ(p.curvature, 1 / R);
    EXPECT_EQ(p.curvature_rate, 0.0);
    EXPECT_NEAR(p.heading, -s / R, 1e-15);
    expect_orthonormal_right_handed(p.frame, s);
    const Eigen::Vector3d outward = (p.position - centre) / R;
    EXPECT_NEAR(p.tangent().dot(outward), 0.0, 1e-13);
    const Eigen::Vector3d y_level(-std::sin(p.heading), std::cos(p.heading), 0);
    EXPECT_NEAR(y_level.dot(outward), 1.0, 1e-13);  // +y toward the outside
    EXPECT_DOUBLE_EQ(p.cant, theta);
    EXPECT_GT(p.lateral().z(), 0.0);  // the outer (+y) side is lifted
    EXPECT_NEAR(p.lateral().z(), e / std::sqrt(1 + e * e), 1e-15);
    EXPECT_NEAR(p.normal().dot(outward), -std::sin(theta), 1e-13);  // z leans inward
    EXPECT_NEAR(p.normal().z(), std::cos(theta), 1e-15);
  }
}

// A left-hand arc is the mirror image in the X axis: Y → −Y, κ = −1/R, ψ = +s/R, the
// centre at (0, +R), θ₀ = −atan(e) (still the outer side lifted, now −y).
TEST(Alignment, LeftArcMirrorsRightArc) {
  const double R = 150.0, e = 0.12, L = 200.0;
  const Alignment right = Alignment::circular_arc(L, R, CurveDirection::right, e);
  const Alignment left = Alignment::circular_arc(L, R, CurveDirection::left, e);
  for (double s = 0; s <= L; s += 9.1) {
    const AlignmentPoint pr = right.at(s), pl = left.at(s);
    EXPECT_NEAR(pl.position.x(), pr.position.x(), 1e-13);
    EXPECT_NEAR(pl.position.y(), -pr.position.y(), 1e-13);
    EXPECT_NEAR((pl.position - Eigen::Vector3d(0, R, 0)).norm(), R, 1e-12 * R);
    EXPECT_EQ(pl.curvature, -1 / R);
    EXPECT_NEAR(pl.heading, s / R, 1e-15);
    EXPECT_DOUBLE_EQ(pl.cant, -std::atan(e));
    EXPECT_LT(pl.lateral().z(), 0.0);  // +y is the inner side here: it is lowered
    expect_orthonormal_right_handed(pl.frame, s);
    // Mirror in the X–Z plane: t and z mirror like positions, y flips in X and Z only.
    const Eigen::Vector3d m(1, -1, 1);
    EXPECT_LT((pl.tangent() - pr.tangent().cwiseProduct(m)).norm(), 1e-15);
    EXPECT_LT((pl.normal() - pr.normal().cwiseProduct(m)).norm(), 1e-15);
    EXPECT_LT((pl.lateral() + pr.lateral().cwiseProduct(m)).norm(), 1e-15);
  }
}

// An infinite radius in the short form is a straight; a huge finite radius is an arc whose
// closed form has no 1/κ cancellation: it lies on its circle to 1e-12 relative to a 200 m
// chord, and deviates from the straight by s²/(2R).
TEST(Alignment, InfiniteRadiusIsStraightAndFlatArcsAreAccurate) {
  const Alignment flat = Alignment::circular_arc(50.0, inf, CurveDirection::right, 0.0);
  EXPECT_EQ(flat.at(30.0).position, Eigen::Vector3d(30, 0, 0));
  EXPECT_EQ(flat.at(30.0).frame, Eigen::Matrix3d::Identity());
  const double R = 1e9;
  const Alignment a = Alignment::circular_arc(200.0, R, CurveDirection::left, 0.0);
  const AlignmentPoint p = a.at(200.0);
  EXPECT_NEAR(p.position.x(), 200.0 - std::pow(200.0, 3) / (6 * R * R), 1e-12);
  EXPECT_NEAR(p.position.y(), 200.0 * 200.0 / (2 * R), 1e-18);
}

// Straight 30 – clothoid 60 – arc R = 150 right 80 – clothoid 60 – straight 30: κ rises
// linearly from 0 to 1/R and back (dκ/ds = ±1/(R·Lc)), ψ = −u²/(2R·Lc) in the first
// clothoid, ψ is continuous and ends at −(Lc + La)/R, and the position and frame computed
// from the segments on either side of every boundary agree to 1e-12 m.
TEST(Alignment, TransitionCurvesAreContinuous) {
  const double R = 150.0, Lc = 60.0, La = 80.0, e = 0.1;
  const Alignment a = Alignment::from_segments(
      {straight(30), clothoid(Lc), arc(La, R, CurveDirection::right, e), clothoid(Lc), straight(30)});
  ASSERT_EQ(a.segment_count(), 5);
  EXPECT_DOUBLE_EQ(a.length(), 260.0);
  const double rate = 1 / (R * Lc);
  for (int i = 0; i + 1 < a.segment_count(); ++i) {
    const double b = a.segment_start(i + 1);
    const AlignmentPoint before = a.at(b, i), after = a.at(b, i + 1);
    EXPECT_LT((before.position - after.position).norm(), 1e-12) << "boundary " << b;
    EXPECT_EQ(before.heading, after.heading) << "boundary " << b;
    EXPECT_LT((before.frame - after.frame).cwiseAbs().maxCoeff(), 1e-15) << "boundary " << b;
    EXPECT_NEAR(before.curvature, after.curvature, 1e-17) << "boundary " << b;
    EXPECT_NEAR(before.cant, after.cant, 1e-16) << "boundary " << b;
    EXPECT_EQ(a.segment_at(b), i + 1);
  }
  const std::vector<double> expected{30.0, 90.0, 170.0, 230.0};
  EXPECT_EQ(a.breakpoints(), expected);
  for (double u = 0; u <= Lc; u += 3.7) {
    const AlignmentPoint in = a.at(30 + u), out = a.at(170 + u);
    EXPECT_NEAR(in.curvature, u * rate, 1e-17);
    EXPECT_NEAR(out.curvature, 1 / R - u * rate, 1e-17);
    EXPECT_DOUBLE_EQ(in.curvature_rate, rate);
    EXPECT_DOUBLE_EQ(out.curvature_rate, -rate);
    EXPECT_NEAR(in.heading, -u * u * rate / 2, 1e-15);
  }
  EXPECT_NEAR(a.at(a.length()).heading, -(Lc + La) / R, 1e-14);
  EXPECT_NEAR(a.at(a.length()).frame(0, 1), std::sin(-(Lc + La) / R), 1e-14);
  EXPECT_EQ(a.segment_at(0.0), 0);
  EXPECT_EQ(a.segment_at(a.length()), 4);
  EXPECT_EQ(a.segment_at(29.999), 0);
}

// A 200 m clothoid from a straight into R = 150 m, and a tight one (60 m into R = 30 m):
// positions at the end and at 500 stations inside against the Fresnel series, within
// 1e-9 m (the quadrature is exact to round-off: the measured error is ~1e-13 m).
TEST(Alignment, ClothoidPositionsMatchFresnelIntegrals) {
  for (auto [Lc, R] : {std::pair{200.0, 150.0}, std::pair{60.0, 30.0}}) {
    const double L0 = 12.5;
    const Alignment a = Alignment::from_segments(
        {straight(L0), clothoid(Lc), arc(20, R, CurveDirection::right)});
    double worst = 0;
    for (int i = 0; i <= 500; ++i) {
      const double u = Lc * i / 500.0;
      const Eigen::Vector2d ref = Eigen::Vector2d(L0, 0) + fresnel_clothoid(u, R * Lc);
      worst = std::max(worst, (a.at(L0 + u).position.head<2>() - ref).norm());
    }
    EXPECT_LT(worst, 1e-9) << "Lc = " << Lc << ", R = " << R;
    const Eigen::Vector2d end = Eigen::Vector2d(L0, 0) + fresnel_clothoid(Lc, R * Lc);
    EXPECT_LT((a.at(L0 + Lc).position.head<2>() - end).norm(), 1e-9);
    // The arc continues on the circle of radius R tangent to the clothoid's end.
    const AlignmentPoint start = a.at(L0 + Lc), later = a.at(L0 + Lc + 20);
    const Eigen::Vector3d centre = start.position - R * start.lateral();
    EXPECT_NEAR((later.position - centre).norm(), R, 1e-11);
    std::printf("[ measured ] clothoid %g m into R = %g m: max position error vs Fresnel %.2e m\n",
                Lc, R, worst);
  }
}

// A reverse curve, arc R = 200 right – clothoid 200 m – arc R = 120 left, where the
// clothoid's curvature passes through zero: its positions at the end and at 200 stations
// inside agree with composite Simpson (2·10⁵ intervals) within 1e-9 m.
TEST(Alignment, ReverseClothoidMatchesFineIntegration) {
  const double R1 = 200.0, R2 = 120.0, L1 = 50.0, Lc = 200.0;
  const Alignment a = Alignment::from_segments(
      {arc(L1, R1, CurveDirection::right), clothoid(Lc), arc(30, R2, CurveDirection::left)});
  const Eigen::Vector2d p1(R1 * std::sin(L1 / R1), -R1 * (1 - std::cos(L1 / R1)));
  const double psi1 = -L1 / R1, k1 = 1 / R1, rate = (-1 / R2 - 1 / R1) / Lc;
  const std::vector<Eigen::Vector2d> ref = simpson_clothoid(Lc, psi1, k1, rate, 200000, 200);
  ASSERT_EQ(ref.size(), 201u);
  double worst = 0;
  for (int i = 1; i <= 200; ++i) {
    const double u = Lc * i / 200.0;
    worst = std::max(worst, (a.at(L1 + u).position.head<2>() - (p1 + ref[i])).norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(a.at(L1 + Lc).heading, psi1 - Lc * (k1 + rate * Lc / 2), 1e-14);
  EXPECT_NEAR(a.at(L1 + Lc).curvature, -1 / R2, 1e-16);
  std::printf("[ measured ] reverse clothoid: max position error vs Simpson %.2e m\n", worst);
}

// Cant ramps over a 60 m clothoid from 0 to atan(0.12): the closed forms
// θ₀ = θb ξ (linear) and θb (1 − cos πξ)/2 (cosine), with θ₀' and θ₀'' agreeing with
// central differences of θ₀ and θ₀' (step 1e-3 m, relative 1e-6); the linear ramp has
// θ₀'' = 0 inside and its θ₀' jumps at the ends, which are breakpoints; the cosine ramp's
// θ₀' vanishes at both ends.
TEST(Alignment, CantRampsMatchClosedFormsAndFiniteDifferences) {
  const double R = 150.0, Lc = 60.0, e = 0.12, theta_b = std::atan(e), h = 1e-3;
  for (CantRamp ramp : {CantRamp::linear, CantRamp::cosine}) {
    const Alignment a = Alignment::from_segments(
        {straight(20), clothoid(Lc, ramp), arc(40, R, CurveDirection::right, e)});
    for (double u = 1.0; u < Lc; u += 2.9) {
      const double s = 20 + u, xi = u / Lc;
      const AlignmentPoint p = a.at(s);
      const double closed = ramp == CantRamp::linear ? theta_b * xi : theta_b * (1 - std::cos(pi * xi)) / 2;
      EXPECT_NEAR(p.cant, closed, 1e-16);
      const double d1 = (a.at(s + h).cant - a.at(s - h).cant) / (2 * h);
      const double d2 = (a.at(s + h).cant_rate - a.at(s - h).cant_rate) / (2 * h);
      EXPECT_NEAR(p.cant_rate, d1, 1e-6 * theta_b / Lc);
      EXPECT_NEAR(p.cant_curvature, d2, 1e-6 * theta_b / (Lc * Lc));
      if (ramp == CantRamp::linear) {
        EXPECT_EQ(p.cant_curvature, 0.0);
        EXPECT_DOUBLE_EQ(p.cant_rate, theta_b / Lc);
      }
    }
    EXPECT_EQ(a.breakpoints(), (std::vector<double>{20.0, 80.0}));
    const AlignmentPoint start = a.at(20.0), end = a.at(80.0, 1);
    EXPECT_EQ(start.cant, 0.0);
    EXPECT_NEAR(end.cant, theta_b, 1e-16);
    if (ramp == CantRamp::cosine) {
      EXPECT_EQ(start.cant_rate, 0.0);
      EXPECT_NEAR(end.cant_rate, 0.0, 1e-18);
      EXPECT_NEAR(start.cant_curvature, theta_b * pi * pi / (2 * Lc * Lc), 1e-18);
    } else {
      EXPECT_EQ(a.at(20.0, 0).cant_rate, 0.0);
      EXPECT_DOUBLE_EQ(start.cant_rate, theta_b / Lc);
    }
  }
}

// Frame derivatives by central differences (step 1e-4 m) on a canted
// straight–clothoid–arc alignment: dp/ds = t; with zero cant dt/ds = −κ·y_level; and with
// cant every row r of the frame obeys dr/ds = ω × r, ω = θ₀'·t − κ·Z (both within 1e-9 1/m).
TEST(Alignment, FrameDerivativesAgreeWithFiniteDifferences) {
  const double h = 1e-4;
  auto check = [&](const Alignment& a, bool level) {
    for (double s = 0.5; s < a.length() - 0.5; s += 1.7) {
      const AlignmentPoint p = a.at(s), ahead = a.at(s + h), behind = a.at(s - h);
      if (a.segment_at(s - h) != a.segment_at(s + h)) continue;  // straddles a breakpoint
      EXPECT_LT(((ahead.position - behind.position) / (2 * h) - p.tangent()).norm(), 1e-9) << s;
      const Eigen::Matrix3d d = (ahead.frame - behind.frame) / (2 * h);
      if (level) {
        const Eigen::Vector3d y_level(-std::sin(p.heading), std::cos(p.heading), 0);
        EXPECT_LT((d.row(0).transpose() + p.curvature * y_level).norm(), 1e-9) << s;
        EXPECT_LT((p.lateral() - y_level).norm(), 1e-15) << s;
      }
      const Eigen::Vector3d omega = p.frame_rotation_rate();
      for (int r = 0; r < 3; ++r)
        EXPECT_LT((d.row(r).transpose() - omega.cross(p.frame.row(r).transpose())).norm(), 1e-9)
            << "s = " << s << ", row " << r;
    }
  };
  check(Alignment::from_segments({straight(20), clothoid(40), arc(30, 60, CurveDirection::left),
                                  clothoid(30), straight(10)}),
        true);
  check(Alignment::from_segments({straight(20), clothoid(40, CantRamp::cosine),
                                  arc(30, 60, CurveDirection::left, 0.15), clothoid(30),
                                  straight(10)}),
        false);
}

// Stations: at() accepts [0, L] widened by 1e-9 m and throws std::out_of_range beyond it
// and for NaN; at(s, i) accepts only segment i's stations.
TEST(Alignment, StationsOutsideTheAlignmentAreRejected) {
  const Alignment a = Alignment::from_segments({straight(10), arc(10, 50, CurveDirection::right)});
  EXPECT_NO_THROW((void)a.at(-0.5e-9));
  EXPECT_NO_THROW((void)a.at(20.0 + 0.5e-9));
  EXPECT_EQ(a.at(-0.5e-9).position, Eigen::Vector3d::Zero());
  EXPECT_THROW((void)a.at(-1e-6), std::out_of_range);
  EXPECT_THROW((void)a.at(20.0 + 1e-6), std::out_of_range);
  EXPECT_THROW((void)a.at(std::nan("")), std::out_of_range);
  EXPECT_THROW((void)a.segment_at(-1.0), std::out_of_range);
  EXPECT_THROW((void)a.at(15.0, 0), std::out_of_range);
  EXPECT_THROW((void)a.at(5.0, 2), std::out_of_range);
  EXPECT_NO_THROW((void)a.at(10.0, 0));
}

// Each invalid segment list throws std::invalid_argument whose message names the segment
// (1-based), the field and its value.
TEST(Alignment, InvalidSegmentsAreRejectedWithIndexFieldAndValue) {
  auto expect_error = [](const std::vector<AlignmentSegmentSpec>& specs,
                         const std::vector<std::string>& parts) {
    try {
      (void)Alignment::from_segments(specs);
      ADD_FAILURE() << "no error for a message with '" << parts.front() << "'";
    } catch (const std::invalid_argument& error) {
      const std::string message = error.what();
      for (const std::string& part : parts)
        EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  };
  const auto right = CurveDirection::right;
  expect_error({straight(10), straight(0)}, {"segment 2", "length = 0"});
  expect_error({straight(-3)}, {"segment 1", "length = -3"});
  expect_error({straight(10), arc(std::nan(""), 50, right)}, {"segment 2", "length = nan"});
  expect_error({arc(10, 0, right)}, {"segment 1", "radius = 0"});
  expect_error({straight(5), arc(10, -5, right)}, {"segment 2", "radius = -5"});
  expect_error({straight(5), arc(10, inf, right)}, {"segment 2", "radius = inf"});
  expect_error({arc(10, 50, right, 0.25)}, {"segment 1", "superelevation = 0.25"});
  expect_error({straight(10, -0.21)}, {"segment 1", "superelevation = -0.21"});
  expect_error({arc(10, 50, right, -0.05)}, {"segment 1", "superelevation = -0.05", "magnitude"});
  expect_error({clothoid(10), arc(10, 50, right)}, {"segment 1", "kind = clothoid", "before"});
  expect_error({arc(10, 50, right), clothoid(10)}, {"segment 2", "kind = clothoid", "after"});
  expect_error({straight(5), clothoid(10), clothoid(10), arc(10, 50, right)},
               {"segment 2", "kind = clothoid", "segment 3"});
  AlignmentSegmentSpec unknown = straight(10);
  unknown.kind = static_cast<SegmentKind>(7);
  expect_error({straight(5), unknown}, {"segment 2", "kind = 7"});
  AlignmentSegmentSpec bad_direction = arc(10, 50, right);
  bad_direction.direction = static_cast<CurveDirection>(5);
  expect_error({bad_direction}, {"segment 1", "direction = 5"});
  AlignmentSegmentSpec straight_radius = straight(10);
  straight_radius.radius = 300;
  expect_error({straight_radius}, {"segment 1", "radius = 300", "only an arc"});
  AlignmentSegmentSpec canted_clothoid = clothoid(10);
  canted_clothoid.superelevation = 0.05;
  expect_error({straight(5), canted_clothoid, arc(10, 50, right)},
               {"segment 2", "superelevation = 0.05"});
  expect_error({straight(5), arc(10, 50, right, 0.1)}, {"segment 2", "superelevation = 0.1", "jumps"});
  EXPECT_THROW((void)Alignment::from_segments({}), std::invalid_argument);
  EXPECT_THROW((void)Alignment::circular_arc(10, inf, right, -0.1), std::invalid_argument);
  // Curvature may jump without a transition when the cant does not.
  EXPECT_NO_THROW((void)Alignment::from_segments({straight(5), arc(10, 50, right)}));
}

// Breakpoints are the interior boundaries where something jumps: none between two equal
// straights or between a clothoid joining two straights with no change at all.
TEST(Alignment, BreakpointsSkipBoundariesWhereNothingChanges) {
  EXPECT_TRUE(Alignment::from_segments({straight(5), straight(7)}).breakpoints().empty());
  EXPECT_TRUE(Alignment::from_segments({straight(5), clothoid(4), straight(7)}).breakpoints().empty());
  EXPECT_EQ(Alignment::from_segments({straight(5), arc(10, 50, CurveDirection::left)}).breakpoints(),
            std::vector<double>{5.0});
  EXPECT_EQ(Alignment::from_segments({straight(5, 0.05), clothoid(4), straight(7, -0.05)}).breakpoints(),
            (std::vector<double>{5.0, 9.0}));
}

// Scenario names map to the enums and nothing else does.
TEST(Alignment, NamesMapToEnums) {
  EXPECT_EQ(segment_kind_from_name("clothoid"), SegmentKind::clothoid);
  EXPECT_EQ(curve_direction_from_name("left"), CurveDirection::left);
  EXPECT_EQ(cant_ramp_from_name("cosine"), CantRamp::cosine);
  EXPECT_FALSE(segment_kind_from_name("spiral"));
  EXPECT_FALSE(curve_direction_from_name("Right"));
  EXPECT_FALSE(cant_ramp_from_name(""));
}

}  // namespace
}  // namespace monovbi
