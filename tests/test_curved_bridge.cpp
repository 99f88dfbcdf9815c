// The bridge on a circular arc: chord elements with node frames against the closed forms
// of a fork-supported circular girder (validation/closed_forms/curved_beam.hpp: out-of-plane
// bending–torsion frequencies, static mid-span load), the straight limit R → ∞, and the
// in-plane modes' convergence.

#include <cmath>
#include <limits>

#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include "model/bridge/bridge.hpp"
#include "model/bridge/modal_analysis.hpp"
#include "validation/closed_forms/curved_beam.hpp"
#include "tests/support/mode_families.hpp"
#include "tests/support/sections.hpp"

namespace monovbi {
namespace {

namespace cb = closed_forms::curved_beam;
using testing::in_plane_hz;
using testing::out_of_plane_hz;

constexpr double span_length = 20.0;  // m

BridgeSpec arc_span(double radius, int elements, double superelevation = 0.0) {
  BridgeSpec spec;
  spec.spans = {span_length};
  spec.elements_per_span = elements;
  spec.section = testing::pc_track_beam();
  spec.alignment = std::make_shared<const Alignment>(
      Alignment::circular_arc(span_length, radius, CurveDirection::right, superelevation));
  return spec;
}



// R = ∞ through the alignment is the straight bridge of the foundation: same stiffness,
// mass and interpolation to round-off (here: bit for bit).
TEST(CurvedBridge, InfiniteRadiusIsTheStraightBridge) {
  BridgeSpec straight = arc_span(1.0, 20);
  straight.alignment.reset();
  const Bridge a(straight), b(arc_span(std::numeric_limits<double>::infinity(), 20));
  ASSERT_EQ(a.unknowns(), b.unknowns());
  EXPECT_EQ((a.mass() - b.mass()).norm(), 0.0);
  EXPECT_EQ(SparseMatrix(a.stiffness() - b.stiffness()).norm(), 0.0);
  const AxisInterpolation ra = a.interpolate(7.7, AxisDirection::vertical), rb = b.interpolate(7.7, AxisDirection::vertical);
  ASSERT_EQ(ra.count, rb.count);
  for (int k = 0; k < ra.count; ++k) EXPECT_EQ(ra.value[k], rb.value[k]);
}

// First three out-of-plane frequencies (coupled vertical bending and torsion) within 1 %
// of the closed form at 20 elements per span, for R = 50, 150 and 600 m.
TEST(CurvedBridge, OutOfPlaneFrequenciesMatchTheClosedForm) {
  const auto s = testing::pc_track_beam();
  for (double R : {50.0, 150.0, 600.0}) {
    const auto exact = cb::lowest_out_of_plane_frequencies(3, span_length, R, s.E * s.I_vertical, s.G * s.J,
                                                           s.mass_per_length, s.polar_mass_moment_per_length());
    const auto fe = out_of_plane_hz(Bridge(arc_span(R, 20)), 3);
    ASSERT_EQ(fe.size(), 3u);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(fe[j] / exact[j], 1.0, 0.01) << "R = " << R << " mode " << j + 1;
  }
}

// The frequency error falls as h² under refinement on the curve too (R = 50 m, mode 1).
TEST(CurvedBridge, OutOfPlaneFrequencyConvergesAtSecondOrder) {
  const auto s = testing::pc_track_beam();
  const double exact = cb::lowest_out_of_plane_frequencies(1, span_length, 50.0, s.E * s.I_vertical, s.G * s.J,
                                                           s.mass_per_length, s.polar_mass_moment_per_length())[0];
  std::vector<double> error;
  for (int n : {10, 20, 40}) error.push_back(std::abs(out_of_plane_hz(Bridge(arc_span(50.0, n)), 1)[0] / exact - 1));
  EXPECT_NEAR(std::log2(error[0] / error[1]), 2.0, 0.25);
  EXPECT_NEAR(std::log2(error[1] / error[2]), 2.0, 0.25);
}

// In-plane (lateral) modes: no simple closed form exists for hinge–roller supports on an
// arc, so the check is that they converge under refinement (successive differences fall
// by about 4) and approach the straight beam's as R grows.
TEST(CurvedBridge, InPlaneModesConvergeAndApproachTheStraightBeam) {
  const auto s = testing::pc_track_beam();
  std::vector<double> f;
  for (int n : {10, 20, 40, 80}) f.push_back(in_plane_hz(Bridge(arc_span(50.0, n)), 1)[0]);
  const double d1 = f[1] - f[0], d2 = f[2] - f[1], d3 = f[3] - f[2];
  EXPECT_NEAR(d1 / d2, 4.0, 0.6);
  EXPECT_NEAR(d2 / d3, 4.0, 0.6);
  const double straight =
      3.141592653589793 / (2 * span_length * span_length) * std::sqrt(s.E * s.I_lateral / s.mass_per_length);
  double previous_gap = std::numeric_limits<double>::infinity();
  for (double R : {50.0, 150.0, 600.0, 1e5}) {
    const double gap = std::abs(in_plane_hz(Bridge(arc_span(R, 20)), 1)[0] / straight - 1);
    EXPECT_LT(gap, previous_gap) << "R = " << R;
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 0.001);  // R = 100 km: the straight beam's mesh error only
}

// A vertical point load P at mid-span of the arc: deflection and twist within 1 % of the
// closed form (fork supports, St Venant torsion). The twist φ of the closed form is
// positive when the outer edge goes down, i.e. φ = −θx about the tangent here.
TEST(CurvedBridge, StaticMidSpanLoadMatchesTheClosedForm) {
  const auto s = testing::pc_track_beam();
  const double P = 1e5;
  for (double R : {50.0, 150.0, 600.0}) {
    const Bridge bridge(arc_span(R, 20));
    const AxisInterpolation at = bridge.interpolate(span_length / 2, AxisDirection::vertical);
    Vector f = Vector::Zero(bridge.unknowns());
    for (int k = 0; k < at.count; ++k) f[at.unknown[k]] -= P * at.value[k];
    Eigen::SparseLU<SparseMatrix> lu(bridge.stiffness());
    const Vector u = lu.solve(f);
    const double deflection = -at.apply(u);
    // θx at the mid-span node: the unknown named "... node 10 rx".
    double theta_x = 0.0;
    for (Index i = 0; i < bridge.unknowns(); ++i)
      if (bridge.unknown_name(i) == "bridge span1 node 10 rx") theta_x = u[i];
    EXPECT_NEAR(deflection / cb::deflection_under_midspan_load(P, span_length, R, s.E * s.I_vertical, s.G * s.J), 1.0, 0.01)
        << "R = " << R;
    EXPECT_NEAR(-theta_x / cb::twist_under_midspan_load(P, span_length, R, s.E * s.I_vertical, s.G * s.J), 1.0, 0.01)
        << "R = " << R;
  }
}

// Cant rotates the section about the tangent; frequencies of a canted arc differ from the
// level arc's only through the rotated principal axes of the section.
TEST(CurvedBridge, CantedArcKeepsTheFrequencyFamilies) {
  const Bridge level(arc_span(150.0, 20)), canted(arc_span(150.0, 20, 0.12));
  const auto a = modal_analysis(level, 6), b = modal_analysis(canted, 6);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(b[j].frequency_hz / a[j].frequency_hz, 1.0, 0.005) << j;
}

}  // namespace
}  // namespace monovbi
