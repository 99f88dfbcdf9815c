// The curved girder is modelled by straight elements along its chords, but the tyres stand on
// the curve: a tyre's force acts along the curve's normal at its station and on the curved
// section there, wherever it stands on an element. These tests hold the model to that on the
// shipped viaduct (R = 150 m, 12 % cant, 1 m elements): the load's resultant, a self-balanced
// pair of guide tyres, the bearings' plan statics under a lateral load (the longitudinal
// reaction that the chord's normal used to get wrong by up to h/(2R) of the load), and the
// section forces, in the track's frame at the section.

#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include "app/scenario/scenario.hpp"
#include "model/bridge/bridge.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

const Scenario& jiaoxin_on_the_curve() {
  static const Scenario scenario = load_scenario(testing::scenario_path("jiaoxin.toml"), {});
  return scenario;
}

/// Stations inside span 2's elements (1 m long from station 20 m): near each end of an
/// element, where the chord's normal is furthest from the curve's, and in its middle.
double radius(const Bridge& bridge) { return 1.0 / std::abs(bridge.alignment().at(30.0).curvature); }

const std::vector<double> kStations{20.02, 23.31, 27.5, 31.97, 35.77};

Eigen::Vector3d global(const Bridge& bridge, double s, const SectionPoint& point) {
  return bridge.alignment().at(s).frame.transpose() *
         Eigen::Vector3d{point.direction_x, point.direction_y, point.direction_z};
}

// A unit load along a section point's direction has that direction, turned by the curve at its
// station, as its resultant: to round-off. Along the chord's normal it was off by up to
// h/(2R) = 3.3e-3.
TEST(LoadsOnACurve, ATyresLoadActsAlongTheCurvesNormalAtItsStation) {
  const Bridge bridge(jiaoxin_on_the_curve().bridge);
  const std::vector<SectionPoint> points{bridge.running_surface(), bridge.side_surface(Side::left, 0.3),
                                         bridge.side_surface(Side::right, 1.1),
                                         bridge.axis_point(27.5, AxisDirection::lateral),
                                         SectionPoint{0.0, 0.0, 0.0, 0.0, 1.0}};
  for (double s : kStations)
    for (const SectionPoint& point : points) {
      Vector f = Vector::Zero(bridge.full_dofs());
      bridge.add_nodal_load(s, point, 1.0, 0.0, f);
      EXPECT_LT((bridge.resultant(f) - global(bridge, s, point)).norm(), 1e-12)
          << "station " << s << ", direction (" << point.direction_x << ", " << point.direction_y << ", "
          << point.direction_z << ")";
    }
}

// The two guide tyres of a pair push the girder's sides inward with the same force along one
// line: a self-balanced load, which must put no force and no moment on the nodes. Turning the
// direction into the chord's frame without the offsets would leave a moment 2·b·(h/2R) per
// newton about the vertical (b the half-width).
TEST(LoadsOnACurve, APairOfOpposedGuideTyresPutsNothingOnTheNodes) {
  const Bridge bridge(jiaoxin_on_the_curve().bridge);
  for (double s : kStations) {
    Vector f = Vector::Zero(bridge.full_dofs());
    bridge.add_nodal_load(s, bridge.side_surface(Side::left, 0.6), -1.0, 0.0, f);
    bridge.add_nodal_load(s, bridge.side_surface(Side::right, 0.6), -1.0, 0.0, f);
    EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-13) << "station " << s;
  }
}

/// Reactions and section forces under a unit level-lateral load at the axis of span 2.
struct LateralLoadStatics {
  SupportReaction start, end;  // span 2's fixed and expansion bearings, in their level frames
  SectionForces mid;           // span 2's section at `at`
};

LateralLoadStatics statics_under_lateral_load(const Bridge& bridge, double s, double at) {
  const SectionPoint lateral = bridge.axis_point(s, AxisDirection::lateral);
  Vector f_full = Vector::Zero(bridge.full_dofs());
  bridge.add_nodal_load(s, lateral, 1.0, 0.0, f_full);
  const Eigen::SimplicialLDLT<SparseMatrix> stiffness(bridge.stiffness());
  const Vector u = stiffness.solve(bridge.restrict(f_full));
  const Vector u_full = bridge.expand(u), zero = Vector::Zero(u_full.size());
  LateralLoadStatics result;
  for (const SupportSite& site : bridge.support_sites())
    if (site.kind == SupportSite::Kind::bearing && site.span == 1)
      (site.span_end ? result.end : result.start) = bridge.reaction(site, u_full, zero, zero, f_full);
  result.mid = bridge.section_forces(1, at, u_full, zero, {GirderLoad{s, lateral, 1.0, 0.0}});
  return result;
}

/// The level tangent and level lateral (to the left) at station s, in plan (X, Y).
struct PlanFrame {
  Eigen::Vector2d position, tangent, lateral;
};
PlanFrame plan(const Bridge& bridge, double s) {
  const AlignmentPoint p = bridge.alignment().at(s);
  const Eigen::Vector2d t = p.tangent().head<2>().normalized();
  return {p.position.head<2>(), t, {-t.y(), t.x()}};
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// A simply supported curved span on a fixed and an expansion bearing is determinate in plan:
// the expansion bearing's lateral reaction c balances the moment about the fixed bearing, and
// the fixed bearing takes the rest. On a circular arc a lateral load is radial, so both
// reactions pass through the centre and the fixed bearing's longitudinal share is zero; along
// the chord's normal it was up to 3.2e-3 per newton. The chords put the load at most the
// sagitta h²/(8R) = 0.83 mm off the arc, a moment arm of 0.83e-3/L per newton.
TEST(LoadsOnACurve, BearingsTakeTheSpansPlanStaticsOfALateralLoad) {
  const Bridge bridge(jiaoxin_on_the_curve().bridge);
  const double start = bridge.span_start(1), end = bridge.span_start(2), L = end - start;
  const double h = L / bridge.elements_per_span();
  const double sagitta = h * h / (8 * radius(bridge)), tolerance = 2 * sagitta / L;
  for (double s : kStations) {
    const PlanFrame at0 = plan(bridge, start), atL = plan(bridge, end), load = plan(bridge, s);
    const double c = -cross(load.position - at0.position, load.lateral) / cross(atL.position - at0.position, atL.lateral);
    const Eigen::Vector2d fixed = -load.lateral - c * atL.lateral;  // what the fixed bearing holds
    const LateralLoadStatics statics = statics_under_lateral_load(bridge, s, 0.5);
    EXPECT_NEAR(statics.start.force.x(), fixed.dot(at0.tangent), tolerance) << "station " << s;
    EXPECT_NEAR(statics.start.force.y(), fixed.dot(at0.lateral), tolerance) << "station " << s;
    EXPECT_NEAR(statics.end.force.y(), c, tolerance) << "station " << s;
    EXPECT_NEAR(statics.end.force.x(), 0.0, 1e-12) << "station " << s;  // it slides
  }
}

// The section forces are given in the track's frame at the section: the part of span 2
// behind a section between nodes (at 0.437 of the span) is held by the fixed bearing and the
// section alone, so the section's force and moment balance the bearing's reaction, component
// by component in that frame. The force to round-off; the moment to the arm of the chord's
// sagitta (the section's centroid is on the chord).
TEST(LoadsOnACurve, SectionForcesBalanceThePartBehindInTheTracksFrame) {
  const Bridge bridge(jiaoxin_on_the_curve().bridge);
  const double start = bridge.span_start(1), L = bridge.span_start(2) - start, at = 0.437;
  const double h = L / bridge.elements_per_span();
  const double sagitta = h * h / (8 * radius(bridge));
  const SupportSite* fixed = nullptr;
  for (const SupportSite& site : bridge.support_sites())
    if (site.kind == SupportSite::Kind::bearing && site.span == 1 && !site.span_end) fixed = &site;
  ASSERT_NE(fixed, nullptr);
  const AlignmentPoint bearing = bridge.alignment().at(start), section = bridge.alignment().at(start + at * L);
  for (double s : {31.97, 35.77}) {  // loads ahead of the section
    const LateralLoadStatics statics = statics_under_lateral_load(bridge, s, at);
    // The bearing's force and moment on the part behind (global), and the girder ahead's on
    // it, which the section reports: their negatives about the section.
    const Eigen::Vector3d force = fixed->level.transpose() * statics.start.force;
    const Eigen::Vector3d moment = fixed->level.transpose() * statics.start.moment +
                                   (bearing.position - section.position).cross(force);
    const Eigen::Vector3d expected_force = -(section.frame * force), expected_moment = -(section.frame * moment);
    EXPECT_LT((statics.mid.force - expected_force).norm(), 1e-12) << "load at " << s;
    EXPECT_LT((statics.mid.moment - expected_moment).norm(), 2 * sagitta * force.norm()) << "load at " << s;
  }
}

}  // namespace
}  // namespace monovbi
