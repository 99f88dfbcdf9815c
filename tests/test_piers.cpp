// Piers, cap beams and bearings: girder ends tied to the pier tops as master–slave
// constraints eliminated by transformation. Static equilibrium through the supports,
// released DOFs that slide, and the rigid-support limit.

#include <cmath>
#include <stdexcept>

#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include "model/bridge/bridge.hpp"
#include "model/bridge/modal_analysis.hpp"
#include "tests/support/sections.hpp"

namespace monovbi {
namespace {

SectionProperties pier_section(double stiffening = 1.0) {
  SectionProperties s;  // 1.5 m square RC column (an estimate), E scaled by `stiffening`
  s.E = 3.25e10 * stiffening;
  s.G = s.E / 2.4;
  s.A = 2.25;
  s.I_vertical = s.I_lateral = 1.5 * 1.5 * 1.5 * 1.5 / 12;
  s.J = 0.1406 * 1.5 * 1.5 * 1.5 * 1.5;
  s.mass_per_length = 2500 * s.A;
  return s;
}

BridgeSpec viaduct_spec(int spans, double radius, bool piers, double stiffening = 1.0) {
  BridgeSpec spec;
  spec.spans.assign(spans, 20.0);
  spec.elements_per_span = 10;
  spec.section = testing::pc_track_beam();
  spec.alignment = std::make_shared<const Alignment>(
      Alignment::circular_arc(20.0 * spans, radius, CurveDirection::right, radius < 1e9 ? 0.12 : 0.0));
  spec.supports.piers = piers;
  spec.supports.pier.height = 9.0;
  spec.supports.pier.elements = 4;
  spec.supports.pier.section = pier_section(stiffening);
  spec.supports.pier.cap_length = 2.0;
  spec.supports.pier.cap_section = pier_section(stiffening);
  spec.supports.bearing_offset = 1.0;
  return spec;
}

Vector solve(const Bridge& bridge, const Vector& f) {
  Eigen::SparseLU<SparseMatrix> lu(bridge.stiffness());
  EXPECT_EQ(lu.info(), Eigen::Success);
  return lu.solve(f);
}

/// The reaction at a support site in the static state u (loads on free DOFs only: none on
/// the held ones), in the site's level frame.
SupportReaction static_reaction(const Bridge& bridge, const SupportSite& site, const Vector& u) {
  const Vector zero = Vector::Zero(bridge.full_dofs());
  return bridge.reaction(site, bridge.expand(u), zero, zero, zero);
}

/// The total force (global components, N) the foundations exert on the structure in the
/// static state u: the pier bases and the abutments' bearings (the bridge's two ends).
Eigen::Vector3d foundation_force(const Bridge& bridge, const Vector& u) {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const SupportSite& site : bridge.support_sites()) {
    const bool abutment = site.kind == SupportSite::Kind::bearing &&
                          ((site.span == 0 && !site.span_end) || (site.span == bridge.span_count() - 1 && site.span_end));
    if (site.kind == SupportSite::Kind::pier_base || abutment)
      total += site.level.transpose() * static_reaction(bridge, site, u).force;
  }
  return total;
}

/// The longitudinal force (N) the pier of support line `line` receives at its base.
double pier_base_longitudinal_force(const Bridge& bridge, const Vector& u, int line) {
  for (const SupportSite& site : bridge.support_sites())
    if (site.kind == SupportSite::Kind::pier_base && site.line == line) return static_reaction(bridge, site, u).force.x();
  throw std::out_of_range("no pier base on that line");
}

Vector point_load(const Bridge& bridge, double s, AxisDirection direction, double P) {
  const AxisInterpolation at = bridge.interpolate(s, direction);
  Vector f = Vector::Zero(bridge.unknowns());
  for (int k = 0; k < at.count; ++k) f[at.unknown[k]] += P * at.value[k];
  return f;
}

// Loads reach the ground: the forces of all supports (pier bases and rigid abutments)
// balance a vertical and a lateral point load anywhere on a curved, canted viaduct,
// including a load right above a bearing.
TEST(Piers, SupportForcesBalanceTheLoads) {
  const Bridge bridge(viaduct_spec(3, 150.0, true));
  for (double s : {7.0, 20.0, 33.3, 45.0}) {
    const Vector u = solve(bridge, point_load(bridge, s, AxisDirection::vertical, -1e5));
    const Eigen::Vector3d reaction = foundation_force(bridge, u);
    EXPECT_NEAR(reaction.z(), 1e5, 1e-6 * 1e5) << "s = " << s;
    EXPECT_NEAR(std::hypot(reaction.x(), reaction.y()), 0.0, 1e-6 * 1e5) << "s = " << s;
  }
  const Vector u = solve(bridge, point_load(bridge, 30.0, AxisDirection::lateral, 2e4));
  EXPECT_NEAR(foundation_force(bridge, u).norm(), 2e4, 1e-6 * 2e4);
}

// An expansion bearing lets the girder slide: a longitudinal pull on span 1, whose end on
// pier 1 is an expansion bearing, sends nothing into that pier's base, and the girder end
// moves relative to the pier top. With a fixed bearing there, the pier takes a share.
TEST(Piers, ExpansionBearingTransmitsNoLongitudinalForce) {
  auto spec = viaduct_spec(2, 1e12, true);
  const auto pull = [](const Bridge& bridge) {
    // A longitudinal force at the girder's mid-span node of span 1, through its ux unknown.
    Vector f = Vector::Zero(bridge.unknowns());
    for (Index i = 0; i < bridge.unknowns(); ++i)
      if (bridge.unknown_name(i) == "bridge span1 node 5 ux") f[i] = 1e5;
    return f;
  };
  const Bridge expansion(spec);
  const Vector u = solve(expansion, pull(expansion));
  EXPECT_NEAR(pier_base_longitudinal_force(expansion, u, 1), 0.0, 1e-6 * 1e5);
  const double girder_end = expansion.girder_dof(u, 0, 10, 0), next_start = expansion.girder_dof(u, 1, 0, 0);
  EXPECT_GT(std::abs(girder_end - next_start), 1e-7);  // span 1's end slid past span 2's start

  spec.supports.span_end = BearingType::fixed;
  spec.supports.span_start = BearingType::expansion;  // span 1 now held at pier 1 only
  const Bridge fixed(spec);
  const Vector v = solve(fixed, pull(fixed));
  EXPECT_NEAR(std::abs(pier_base_longitudinal_force(fixed, v, 1)), 1e5, 1e-6 * 1e5);
}

// Piers made 10⁶ times stiffer than concrete converge to the rigid supports: the girder's
// first vertical and lateral frequencies approach the rigid-support values.
TEST(Piers, StiffPiersApproachRigidSupports) {
  const auto rigid = modal_analysis(Bridge(viaduct_spec(3, 150.0, false)), 6);
  const auto stiff = modal_analysis(Bridge(viaduct_spec(3, 150.0, true, 1e6)), 12);
  auto first = [](const std::vector<Mode>& modes, ModeKind kind) {
    for (const Mode& m : modes)
      if (m.kind == kind) return m.frequency_hz;
    return 0.0;
  };
  for (ModeKind kind : {ModeKind::vertical, ModeKind::lateral})
    EXPECT_NEAR(first(stiff, kind) / first(rigid, kind), 1.0, 0.01) << to_string(kind);
}

// Real piers add their own modes, classified as such, and soften the lateral girder modes.
TEST(Piers, PierModesAreClassified) {
  const Bridge bridge(viaduct_spec(3, 150.0, true));
  const auto modes = modal_analysis(bridge, 30);
  bool found_pier = false;
  for (const Mode& m : modes) {
    found_pier |= m.kind == ModeKind::pier;
    EXPECT_NEAR(m.vertical_share + m.lateral_share + m.torsional_share + m.axial_share + m.pier_share, 1.0, 1e-9);
  }
  EXPECT_TRUE(found_pier);
  EXPECT_NE(bridge.unknown_name(bridge.unknowns() - 1).find("pier"), std::string::npos);
}

TEST(Piers, BothEndsOnExpansionBearingsIsRejected) {
  auto spec = viaduct_spec(2, 150.0, true);
  spec.supports.span_start = spec.supports.span_end = BearingType::expansion;
  EXPECT_THROW(Bridge{spec}, std::invalid_argument);
}

}  // namespace
}  // namespace monovbi
