// The coupled bridge–vehicle system: the analytic tangent is the derivative of the
// residual, its pattern changes exactly with the pattern epoch, and the contact forces
// balance between the bridge and the vehicle.

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/SparseLU>

#include <gtest/gtest.h>

#include "model/coupled_system.hpp"
#include "tests/support/sections.hpp"
#include "tests/support/tangent_check.hpp"

namespace monovbi {
namespace {

using std::numbers::pi;

std::shared_ptr<const Bridge> two_span_bridge() {
  BridgeSpec spec;
  spec.spans = {25.0, 20.0};
  spec.elements_per_span = 6;
  spec.section = testing::yang_yau_beam();
  spec.damping_ratio = 0.02;
  spec.damping_frequencies = std::array<double, 2>{4.0, 12.0};
  return std::make_shared<const Bridge>(spec);
}

Vector random_vector(Index n, unsigned seed) {
  std::srand(seed);
  return Vector::Random(n) * 1e-3;
}

// ∂r/∂u and ∂r/∂v by central differences (exact for a system linear in u and v, up to
// round-off) against tangent() with coefficients (0,0,1) and (0,1,0).
TEST(CoupledSystem, TangentIsTheDerivativeOfTheResidual) {
  const CoupledSystem system(two_span_bridge(), make_sprung_mass(5750, 1.595e6, 2e4, 27.8));
  const Index n = system.size();
  const Vector u = random_vector(n, 1), v = random_vector(n, 2), a = random_vector(n, 3);
  for (double t : {0.3, 1.1})  // contact on span 1, then on span 2
    EXPECT_LT(testing::tangent_error(system, t, u, v, a), 1e-6) << "t = " << t;
}

// The epoch changes when, and only when, the contact moves to another element, and the
// pattern is identical for two times within one element.
TEST(CoupledSystem, PatternEpochFollowsTheElementUnderTheContact) {
  const CoupledSystem system(two_span_bridge(), make_sprung_mass(5750, 1.595e6, 0.0, 10.0));
  const double h = 25.0 / 6;  // element length on span 1, m; speed 10 m/s
  const Vector zero = Vector::Zero(system.size());
  const double t1 = 0.2 * h / 10, t2 = 0.8 * h / 10, t3 = 1.5 * h / 10;
  EXPECT_EQ(system.pattern_epoch(t1), system.pattern_epoch(t2));
  EXPECT_NE(system.pattern_epoch(t2), system.pattern_epoch(t3));
  SparseMatrix G1, G2;
  system.tangent(t1, zero, zero, {1, 0.1, 0.01}, G1);
  system.tangent(t2, zero, zero, {1, 0.1, 0.01}, G2);
  ASSERT_EQ(G1.nonZeros(), G2.nonZeros());
  for (Index k = 0; k < G1.nonZeros(); ++k) EXPECT_EQ(G1.innerIndexPtr()[k], G2.innerIndexPtr()[k]);
  for (Index i = 0; i < G1.rows(); ++i) EXPECT_NE(G1.coeff(i, i), 0.0);  // full diagonal
}

// A moving force has no stiffness: the pattern never changes.
TEST(CoupledSystem, MovingForceKeepsOnePattern) {
  const CoupledSystem system(two_span_bridge(), make_moving_force(1e5, 10.0));
  EXPECT_EQ(system.pattern_epoch(0.1), system.pattern_epoch(3.0));
  EXPECT_EQ(system.subsystems().size(), 1u);
}

// Contacts enter and leave spans at (span start + offset)/v: those are the breakpoints.
TEST(CoupledSystem, BreakpointsAreSpanCrossings) {
  const CoupledSystem system(two_span_bridge(), make_moving_force(1e5, 10.0));
  const auto times = system.breakpoints(0.0, 10.0);
  ASSERT_EQ(times.size(), 2u);  // t = 2.5 (span 1 → 2) and 4.5 (leaves); t = 0 is excluded
  EXPECT_DOUBLE_EQ(times[0], 2.5);
  EXPECT_DOUBLE_EQ(times[1], 4.5);
}

// Why the adaptive integrators restart at span crossings rather than step through them with
// their history: the contact's damper sees the convective rate v·w'(s), and the slope w' of
// two simply supported spans differs at their joint, so the force itself jumps there (by
// c·v·Δw', independent of how close to the joint it is read). Without the damper the force
// is continuous (a kink only). Read at the joint t = 2.5 s ± δ with the bridge deflected.
TEST(CoupledSystem, ForceJumpsAtASpanJointWhenTheTyreIsDamped) {
  const double speed = 10.0;
  const auto jump = [&](double damping, double delta) {
    const CoupledSystem system(two_span_bridge(), make_sprung_mass(5750, 1.595e6, damping, speed));
    const Index n = system.size();
    const Vector u = random_vector(n, 5), v = Vector::Zero(n);
    Vector before, after;
    system.interaction_forces(2.5 - delta, u, v, before);
    system.interaction_forces(2.5 + delta, u, v, after);
    return std::abs(after[0] - before[0]);
  };
  const double damped_far = jump(2e4, 1e-5), damped_near = jump(2e4, 1e-8);
  const double undamped_far = jump(0.0, 1e-5), undamped_near = jump(0.0, 1e-8);
  std::printf("force change across the joint: damped %.4e N (δ = 1e-5 s), %.4e N (1e-8 s); "
              "undamped %.3e N, %.3e N\n", damped_far, damped_near, undamped_far, undamped_near);
  EXPECT_GT(damped_near, 1.0);                                  // N: a jump
  EXPECT_NEAR(damped_near, damped_far, 1e-2 * damped_far);      // that does not shrink with δ
  EXPECT_LT(undamped_near, 1e-2 * undamped_far);                // continuous: shrinks with δ
}

// Newton's third law through the residual: with the bridge displaced under the contact,
// the spring pushes the bridge down and the vehicle up by the same force, and the bridge
// also carries the preload (the vehicle's weight).
TEST(CoupledSystem, ContactForcesBalance) {
  const double m = 5750, k = 1.595e6, g = kGravity;
  const CoupledSystem system(two_span_bridge(), make_sprung_mass(m, k, 0.0, 10.0));
  const Index n = system.size();
  const double t = 1.25;  // station 12.5 m: mid-span of span 1, on a node
  Vector u = Vector::Zero(n), r(n);
  const AxisInterpolation mid = system.bridge().interpolate(12.5, AxisDirection::vertical);
  for (int j = 0; j < mid.count; ++j) u[mid.unknown[j]] = mid.value[j] * 1e-3;  // w = 1 mm·Σvalue² at the node
  const double w = mid.apply(u);
  system.residual(t, u, Vector::Zero(n), Vector::Zero(n), r);
  const Vector r_structure = system.bridge().stiffness() * u.head(system.bridge().unknowns());
  double bridge_load = 0.0;  // Σ over the contact's unknowns of N_j·(r − K u)_j / Σ N_j²
  double norm = 0.0;
  for (int j = 0; j < mid.count; ++j) {
    bridge_load += mid.value[j] * (r[mid.unknown[j]] - r_structure[mid.unknown[j]]);
    norm += mid.value[j] * mid.value[j];
  }
  EXPECT_NEAR(bridge_load / norm, m * g + k * w, 1e-6 * m * g);
  EXPECT_NEAR(r[system.vehicle_begin()], -k * w, 1e-9 * k * std::abs(w));
  Vector F;
  system.interaction_forces(t, u, Vector::Zero(n), F);
  EXPECT_NEAR(F[0], m * g + k * w, 1e-9 * m * g);
}

// The convective term: a vehicle at rest relative to a deflected, motionless beam still
// compresses its damper at the rate v·w'(s) as it slides along the slope, so the damper
// pushes it with c·v·w'(s). The beam is deflected by a static point load at 8 m; the
// interpolated slope w' is checked against a central difference of w along the station.
TEST(CoupledSystem, DamperSeesTheConvectiveRate) {
  const double c = 3e4, speed = 20.0, k = 1.595e6;
  const CoupledSystem system(two_span_bridge(), make_sprung_mass(5750, k, c, speed));
  const Bridge& bridge = system.bridge();
  const AxisInterpolation load = bridge.interpolate(8.0, AxisDirection::vertical);
  Vector f = Vector::Zero(bridge.unknowns());
  for (int j = 0; j < load.count; ++j) f[load.unknown[j]] = -1e5 * load.value[j];
  Eigen::SparseLU<SparseMatrix> lu(bridge.stiffness());
  Vector u = Vector::Zero(system.size()), r(system.size());
  u.head(bridge.unknowns()) = lu.solve(f);

  const double s = 7.3, delta = 1e-4;
  const AxisInterpolation at = bridge.interpolate(s, AxisDirection::vertical);
  const double w = at.apply(u), w_slope = at.apply_slope(u);
  const double difference = (bridge.interpolate(s + delta, AxisDirection::vertical).apply(u) -
                             bridge.interpolate(s - delta, AxisDirection::vertical).apply(u)) / (2 * delta);
  EXPECT_NEAR(w_slope, difference, 1e-6 * std::abs(difference));
  system.residual(s / speed, u, Vector::Zero(system.size()), Vector::Zero(system.size()), r);
  EXPECT_NEAR(-r[system.vehicle_begin()], k * w + c * speed * w_slope, 1e-9 * k * std::abs(w));
  EXPECT_GT(std::abs(c * speed * w_slope), 1e-3 * k * std::abs(w));  // the term is not negligible here
}

}  // namespace
}  // namespace monovbi
