// The straight bridge model: element stiffness against beam theory, natural frequencies
// against the Euler–Bernoulli and St Venant closed forms, and Rayleigh damping.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "model/bridge/bridge.hpp"
#include "model/bridge/modal_analysis.hpp"
#include "tests/support/sections.hpp"

namespace monovbi {
namespace {

using std::numbers::pi;

BridgeSpec single_span(double length, int elements, const SectionProperties& section) {
  BridgeSpec spec;
  spec.spans = {length};
  spec.elements_per_span = elements;
  spec.section = section;
  return spec;
}

// A point load P at mid-span of a simply supported beam deflects it by P L³/(48 EI).
// Cubic Hermite elements are exact for point loads at nodes, so this holds to round-off,
// vertically and laterally.
TEST(Bridge, StaticMidSpanDeflectionIsExactForPointLoad) {
  const auto section = testing::pc_track_beam();
  const double L = 20.0, P = 1e5;
  const Bridge bridge(single_span(L, 8, section));
  for (auto [direction, I] : {std::pair{AxisDirection::vertical, section.I_vertical},
                              std::pair{AxisDirection::lateral, section.I_lateral}}) {
    const AxisInterpolation mid = bridge.interpolate(L / 2, direction);
    Vector f = Vector::Zero(bridge.unknowns());
    for (int k = 0; k < mid.count; ++k) f[mid.unknown[k]] += P * mid.value[k];
    Eigen::SparseLU<SparseMatrix> lu(bridge.stiffness());
    const Vector u = lu.solve(f);
    EXPECT_NEAR(mid.apply(u) / (P * L * L * L / (48 * section.E * I)), 1.0, 1e-10);
  }
}

// A load between nodes: Hermite interpolation of the element's nodal solution gives the
// closed-form deflection under a load at a quarter of the span, P a² b² /(3 E I L), only
// to the element's interpolation error; at 40 elements it is well inside 0.1 %.
TEST(Bridge, StaticDeflectionUnderOffNodeLoad) {
  const auto section = testing::pc_track_beam();
  const double L = 20.0, P = 1e5, a = 5.3, b = L - a;
  const Bridge bridge(single_span(L, 40, section));
  const AxisInterpolation at = bridge.interpolate(a, AxisDirection::vertical);
  Vector f = Vector::Zero(bridge.unknowns());
  for (int k = 0; k < at.count; ++k) f[at.unknown[k]] += P * at.value[k];
  Eigen::SparseLU<SparseMatrix> lu(bridge.stiffness());
  const double expected = P * a * a * b * b / (3 * section.E * section.I_vertical * L);
  EXPECT_NEAR(at.apply(lu.solve(f)) / expected, 1.0, 1e-3);
}

// A lateral force F on a side face, r_z above the centroid, loads the girder with the
// torque −r_z·F about its axis as well as the lateral force: at mid-span of a
// fork-supported span the twist is T L/(4 G J) and the lateral deflection of the axis
// F L³/(48 E I_lateral) (both exact for nodal loads).
TEST(Bridge, SideSurfaceForceTwistsTheGirder) {
  const auto section = testing::pc_track_beam();
  const double L = 20.0, F = 2e4;
  const Bridge bridge(single_span(L, 10, section));
  for (double below_top : {0.35, 1.2}) {  // guide and stabilising tyre heights
    const SectionPoint face = bridge.side_surface(Side::left, below_top);
    const double r_z = 0.75 - below_top;
    EXPECT_DOUBLE_EQ(face.offset_z, r_z);
    const AxisInterpolation at = bridge.interpolate(L / 2, face);
    Vector f = Vector::Zero(bridge.unknowns());
    for (int k = 0; k < at.count; ++k) f[at.unknown[k]] += F * at.value[k];  // F along +y at the face
    Eigen::SparseLU<SparseMatrix> lu(bridge.stiffness());
    const Vector u = lu.solve(f);
    double twist = 0.0;
    for (Index i = 0; i < bridge.unknowns(); ++i)
      if (bridge.unknown_name(i) == "bridge span1 node 5 rx") twist = u[i];
    EXPECT_NEAR(twist / (-r_z * F * L / (4 * section.G * section.J)), 1.0, 1e-10) << below_top;
    const double axis = bridge.interpolate(L / 2, AxisDirection::lateral).apply(u);
    EXPECT_NEAR(axis / (F * L * L * L / (48 * section.E * section.I_lateral)), 1.0, 1e-10) << below_top;
    // The face itself moves by the axis' motion less θx·r_z.
    EXPECT_NEAR(at.apply(u), axis - twist * r_z, 1e-12);
  }
  EXPECT_THROW((void)bridge.side_surface(Side::right, 1.6), std::invalid_argument);
  EXPECT_DOUBLE_EQ(bridge.running_surface().offset_z, 0.75);
}

struct ClosedForm {
  static double bending_hz(int n, double L, double EI, double m) {
    return n * n * pi / (2 * L * L) * std::sqrt(EI / m);
  }
  static double torsion_hz(int n, double L, const SectionProperties& s) {
    return n / (2 * L) * std::sqrt(s.G * s.J / s.polar_mass_moment_per_length());
  }
};

std::vector<double> frequencies_of(const std::vector<Mode>& modes, ModeKind kind, std::size_t count) {
  std::vector<double> f;
  for (const Mode& m : modes)
    if (m.kind == kind && f.size() < count) f.push_back(m.frequency_hz);
  return f;
}

// First three vertical, lateral and torsional frequencies of a bare simply supported
// (fork-supported) span: within 1 % of the closed forms at 20 elements per span
// (docs/validation.md).
TEST(Modes, BareSpanFrequenciesMatchClosedForms) {
  const auto s = testing::pc_track_beam();
  const double L = 20.0;
  const Bridge bridge(single_span(L, 20, s));
  const auto modes = modal_analysis(bridge, 40);
  const auto vertical = frequencies_of(modes, ModeKind::vertical, 3);
  const auto lateral = frequencies_of(modes, ModeKind::lateral, 3);
  const auto torsional = frequencies_of(modes, ModeKind::torsional, 3);
  ASSERT_EQ(vertical.size(), 3u);
  ASSERT_EQ(lateral.size(), 3u);
  ASSERT_EQ(torsional.size(), 3u);
  for (int n = 1; n <= 3; ++n) {
    const double fv = ClosedForm::bending_hz(n, L, s.E * s.I_vertical, s.mass_per_length);
    const double fl = ClosedForm::bending_hz(n, L, s.E * s.I_lateral, s.mass_per_length);
    const double ft = ClosedForm::torsion_hz(n, L, s);
    EXPECT_NEAR(vertical[n - 1] / fv, 1.0, 0.01) << "vertical mode " << n;
    EXPECT_NEAR(lateral[n - 1] / fl, 1.0, 0.01) << "lateral mode " << n;
    EXPECT_NEAR(torsional[n - 1] / ft, 1.0, 0.01) << "torsional mode " << n;
  }
  // The first vertical mode of the PC beam is the ≈ 6.3 Hz expected in scenarios/pc-span.toml.
  EXPECT_NEAR(vertical[0], 6.3, 0.1);
}

// Lumped mass makes the element's frequency error O(h²) (the consistent mass would give
// O(h⁴)): the observed order over 10, 20, 40 elements is 2 for bending and torsion.
TEST(Modes, FrequencyErrorConvergesAtSecondOrder) {
  const auto s = testing::pc_track_beam();
  const double L = 20.0;
  const double fv = ClosedForm::bending_hz(2, L, s.E * s.I_vertical, s.mass_per_length);
  const double ft = ClosedForm::torsion_hz(2, L, s);
  std::vector<double> error_v, error_t;
  for (int elements : {10, 20, 40}) {
    const auto modes = modal_analysis(Bridge(single_span(L, elements, s)), 30);
    error_v.push_back(std::abs(frequencies_of(modes, ModeKind::vertical, 2)[1] / fv - 1));
    error_t.push_back(std::abs(frequencies_of(modes, ModeKind::torsional, 2)[1] / ft - 1));
  }
  for (const auto& e : {error_v, error_t}) {
    EXPECT_NEAR(std::log2(e[0] / e[1]), 2.0, 0.15);
    EXPECT_NEAR(std::log2(e[1] / e[2]), 2.0, 0.15);
  }
}

// Rayleigh damping C = a₀M + a₁K gives the requested ratio at both fitting frequencies,
// which default to the first vertical and first lateral modes.
TEST(Bridge, RayleighDampingHitsRatioAtBothFrequencies) {
  auto spec = single_span(20.0, 20, testing::pc_track_beam());
  spec.damping_ratio = 0.02;
  const Bridge bridge(spec);
  const auto modes = modal_analysis(bridge, 20);
  EXPECT_DOUBLE_EQ(bridge.damping_frequencies()[0], frequencies_of(modes, ModeKind::vertical, 1)[0]);
  EXPECT_DOUBLE_EQ(bridge.damping_frequencies()[1], frequencies_of(modes, ModeKind::lateral, 1)[0]);
  for (double f : bridge.damping_frequencies()) {
    const double omega = 2 * pi * f;
    const double zeta = bridge.rayleigh_mass_coefficient() / (2 * omega) + bridge.rayleigh_stiffness_coefficient() * omega / 2;
    EXPECT_NEAR(zeta, 0.02, 1e-12);
  }
  // Each mode's damping ratio is φᵀCφ/(2ω) with φ mass-normalised.
  for (const Mode& m : modes) {
    const double omega = 2 * pi * m.frequency_hz;
    const double zeta = m.shape.dot(bridge.damping() * m.shape) / (2 * omega);
    const double expected = bridge.rayleigh_mass_coefficient() / (2 * omega) + bridge.rayleigh_stiffness_coefficient() * omega / 2;
    EXPECT_NEAR(zeta, expected, 1e-9 * std::max(1.0, expected));
  }
}

// Several spans are independent simply supported beams: the same frequencies repeat.
TEST(Bridge, IdenticalSpansRepeatTheirFrequencies) {
  auto spec = single_span(20.0, 10, testing::pc_track_beam());
  spec.spans = {20.0, 20.0, 20.0};
  const Bridge bridge(spec);
  EXPECT_EQ(bridge.span_count(), 3);
  EXPECT_DOUBLE_EQ(bridge.length(), 60.0);
  const auto modes = modal_analysis(bridge, 3);
  EXPECT_NEAR(modes[0].frequency_hz, modes[2].frequency_hz, 1e-9 * modes[0].frequency_hz);
  EXPECT_FALSE(bridge.interpolate(-0.1, AxisDirection::vertical).on_bridge());
  EXPECT_FALSE(bridge.interpolate(60.1, AxisDirection::vertical).on_bridge());
  EXPECT_EQ(bridge.interpolate(30.0, AxisDirection::vertical).element, 15);
}

}  // namespace
}  // namespace monovbi
