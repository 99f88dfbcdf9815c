// The running tyres' lateral slip (docs/theory.md §4.1): the slip angle from the patch's
// velocity, the bogie's heading and the frame's turn on a curve; the cornering force and
// the self-aligning torque it gives, the bridge taking both back; the tangent.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "model/coupled_system.hpp"
#include "model/vehicle/monorail.hpp"
#include "tests/support/sections.hpp"
#include "tests/support/tangent_check.hpp"

namespace monovbi {
namespace {

constexpr double kSpeed = 50.0 / 3.6;  // m/s

std::shared_ptr<const Bridge> bridge_on(std::shared_ptr<const Alignment> alignment) {
  BridgeSpec spec;
  spec.spans = {20.0, 20.0};
  spec.elements_per_span = 6;
  spec.section = testing::pc_track_beam();
  spec.damping_ratio = 0.02;
  spec.alignment = std::move(alignment);
  return std::make_shared<const Bridge>(spec);
}

/// R = 150 m to the right with 12 % superelevation, over the bridge's 40 m.
std::shared_ptr<const Alignment> canted_arc() {
  return std::make_shared<const Alignment>(Alignment::circular_arc(40.0, 150.0, CurveDirection::right, 0.12));
}

std::shared_ptr<const Alignment> straight_track() { return std::make_shared<const Alignment>(Alignment::straight(40.0)); }

/// One car (a head car) on a rigid or flexible track.
CoupledSystem one_car(std::shared_ptr<const Bridge> bridge, bool rigid, double aligning = -1.0) {
  MonorailCarParameters car = chongqing_jiaoxin_car(true);
  if (aligning >= 0.0) car.aligning_stiffness = aligning;
  return CoupledSystem(std::move(bridge), make_monorail_train({car}, kSpeed), rigid);
}

/// The rolling tyres' lateral forces on the beam: interaction_forces after the contacts.
std::vector<double> lateral_forces(const CoupledSystem& system, double t, const Vector& u, const Vector& v) {
  Vector F;
  system.interaction_forces(t, u, v, F);
  const std::size_t first = system.vehicle().contacts.size();
  return {F.data() + first, F.data() + F.size()};
}

Index bogie_dof(int bogie, int dof, const CoupledSystem& system) {
  return system.vehicle_begin() + monorail_bogie_dof(0, bogie, dof);
}

// Eight running tyres per car, each with its own slip; a bogie moving sideways at ẏ slips
// every tyre by ẏ/v, and a yawed bogie by −ψ: F on the beam = K_α α.
TEST(RollingTyres, SlipAngleFromLateralVelocityAndHeading) {
  const CoupledSystem system = one_car(bridge_on(straight_track()), /*rigid=*/true);
  const auto& tyres = system.vehicle().rolling_tyres;
  ASSERT_EQ(tyres.size(), 8u);
  const double K = tyres.front().cornering_stiffness, t = 1.0;
  const Index n = system.size();
  Vector u = Vector::Zero(n), v = Vector::Zero(n);
  v[bogie_dof(0, kLateral, system)] = 0.05;                     // front bogie slides to +y
  u[bogie_dof(1, kYaw, system)] = 0.002;                        // rear bogie yawed left
  const std::vector<double> F = lateral_forces(system, t, u, v);
  for (std::size_t j = 0; j < tyres.size(); ++j) {
    const bool front_bogie = tyres[j].name.find(".bogie1.") != std::string::npos;
    const double alpha = front_bogie ? 0.05 / kSpeed : -0.002;
    EXPECT_NEAR(F[j], K * alpha, 1e-12 * K) << tyres[j].name;
  }
}

// Rolling a rigid bogie round a curve at rest in the frame: the front axle slips by −κa,
// the rear by +κa, so the lateral forces cancel and leave the yaw moment 4·K_α κ a² per
// bogie; the self-aligning torques add −4·K'_α·(±κa) = 0 per bogie too.
TEST(RollingTyres, CurveSlipsTheAxlesOppositely) {
  const double R = 150.0;
  const auto arc = std::make_shared<const Alignment>(Alignment::circular_arc(40.0, R, CurveDirection::right, 0.12));
  const CoupledSystem system = one_car(bridge_on(arc), /*rigid=*/true);
  const auto& tyres = system.vehicle().rolling_tyres;
  const auto& contacts = system.vehicle().contacts;
  const double K = tyres.front().cornering_stiffness, t = 1.5;
  const Vector zero = Vector::Zero(system.size());
  const std::vector<double> F = lateral_forces(system, t, zero, zero);
  double sum = 0.0, moment = 0.0;
  for (std::size_t j = 0; j < tyres.size(); ++j) {
    const double a = contacts[tyres[j].contact].lever;
    EXPECT_NEAR(F[j], -K * a / R, 1e-12 * K) << tyres[j].name;
    sum += F[j], moment += a * F[j];
  }
  const double a = chongqing_jiaoxin_car(true).axle_half_spacing;
  EXPECT_NEAR(sum, 0.0, 1e-9 * K);
  EXPECT_NEAR(moment, -2 * 4 * K * a * a / R, 1e-12 * K);  // on the beam: 2 bogies
}

// The aligning torque M = K'_α α acts on the bogie's yaw (and −M on the beam): the
// residual's difference between K'_α and 0 on the yawed bogie's heading is −4 K'_α α.
TEST(RollingTyres, AligningTorqueTurnsTheTyreTowardItsVelocity) {
  const auto bridge = bridge_on(straight_track());
  const double K_aligning = 3.5e3, psi = 0.002, t = 1.0;
  const CoupledSystem with = one_car(bridge, false, K_aligning), without = one_car(bridge, false, 0.0);
  const Index n = with.size();
  Vector u = Vector::Zero(n), r_with(n), r_without(n);
  u[bogie_dof(0, kYaw, with)] = psi;
  const Vector zero = Vector::Zero(n);
  with.residual(t, u, zero, zero, r_with);
  without.residual(t, u, zero, zero, r_without);
  const Vector difference = r_with - r_without;
  const double alpha = -psi;  // yawed left, moving straight: α = −ψ
  EXPECT_NEAR(difference[bogie_dof(0, kYaw, with)], -4 * K_aligning * alpha, 1e-9 * K_aligning);
  // Nothing else in the vehicle changes; the beam takes −M (a nonzero reaction on its DOF).
  Vector others = difference.tail(n - with.vehicle_begin());
  others[monorail_bogie_dof(0, 0, kYaw)] = 0.0;
  EXPECT_LT(others.norm(), 1e-9 * K_aligning);
  EXPECT_GT(difference.head(with.vehicle_begin()).norm(), 1e-3 * K_aligning * psi);
}

// The analytic tangent, rolling-tyre terms included, is the derivative of the residual on
// a flexible curved bridge (central differences, exact for a linear system to round-off).
TEST(RollingTyres, TangentIsTheDerivativeOfTheResidual) {
  const CoupledSystem system = one_car(bridge_on(canted_arc()), false);
  const Index n = system.size();
  std::srand(7);
  const Vector u = Vector::Random(n) * 1e-3, v = Vector::Random(n) * 1e-3, a = Vector::Zero(n);
  const double t = 1.7;  // the car's front bogie on span 2, the rear on span 1
  EXPECT_LT(testing::tangent_error(system, t, u, v, a), 1e-6);
}

// tangent_blocks gives ∂r/∂u and ∂r/∂v in one pass over the contacts, on tangent()'s pattern:
// the same pattern and values as tangent() with (0, 0, 1) and (0, 1, 0), and together with M
// any tangent, on a curved, canted track with the rolling tyres' slip terms.
TEST(RollingTyres, TangentBlocksAreTheTangentsDerivatives) {
  const CoupledSystem system = one_car(bridge_on(canted_arc()), false);
  const Index n = system.size();
  const Vector u = Vector::Zero(n), v = Vector::Zero(n);
  for (double t : {1.7, 0.4}) {
    SparseMatrix by_u, by_v, K, C, G;
    system.tangent_blocks(t, u, v, by_u, by_v);
    system.tangent(t, u, v, {.stiffness = 1.0}, K);
    system.tangent(t, u, v, {.damping = 1.0}, C);
    system.tangent(t, u, v, {.mass = 4e6, .damping = 2e3, .stiffness = 1.0}, G);
    ASSERT_EQ(by_u.nonZeros(), K.nonZeros());
    ASSERT_EQ(by_v.nonZeros(), K.nonZeros());
    EXPECT_TRUE(std::equal(by_u.innerIndexPtr(), by_u.innerIndexPtr() + by_u.nonZeros(), by_v.innerIndexPtr()));
    EXPECT_EQ((by_u - K).norm(), 0.0) << "t = " << t;
    EXPECT_EQ((by_v - C).norm(), 0.0) << "t = " << t;
    SparseMatrix mass(n, n);
    mass.setIdentity();
    mass = mass * system.mass_diagonal().asDiagonal();
    const SparseMatrix combined = 4e6 * mass + 2e3 * by_v + by_u;
    EXPECT_LT((combined - G).norm(), 1e-13 * G.norm()) << "t = " << t;
  }
}

// subsystem_residual computes the structural products over one subsystem's block only: on
// that subsystem's rows it equals residual() bit for bit (the same sums in the same order).
TEST(RollingTyres, SubsystemResidualIsTheResidualsRows) {
  const CoupledSystem system = one_car(bridge_on(canted_arc()), false);
  const Index n = system.size();
  std::srand(5);
  const Vector u = Vector::Random(n) * 1e-3, v = Vector::Random(n) * 1e-3, a = Vector::Random(n);
  ASSERT_EQ(system.subsystems().size(), 2u);  // bridge, vehicles
  for (double t : {0.4, 1.7}) {
    Vector full(n), part(n);
    system.residual(t, u, v, a, full);
    for (std::size_t s = 0; s < 2; ++s) {
      const Subsystem& sub = system.subsystems()[s];
      system.subsystem_residual(s, t, u, v, a, part);
      EXPECT_EQ(Vector(part.segment(sub.begin, sub.size())), Vector(full.segment(sub.begin, sub.size())))
          << sub.name << " at t = " << t;
    }
  }
}

// The state-free part of the equations is computed once per time and reused (a cache keyed
// on t), and the tangent's pattern once per set of elements under the tyres: evaluations
// interleaved over several times give bit for bit what a fresh system gives at each time, on
// a curved, canted, irregular, flexible track.
TEST(RollingTyres, EvaluationsAtInterleavedTimesMatchAFreshSystem) {
  const auto arc = std::make_shared<const Alignment>(Alignment::circular_arc(40.0, 150.0, CurveDirection::right, 0.12));
  SamplingSpec sampling;
  sampling.components = 200;
  sampling.x_start = -30.0, sampling.x_end = 70.0;
  const auto rough = std::make_shared<const TrackIrregularity>(TrackIrregularity::sample(
      spectrum_by_name("fra-6", ProfileKind::vertical), spectrum_by_name("fra-6", ProfileKind::lateral), 3, sampling));
  const auto make = [&] {
    VehicleModel train = make_monorail_train({chongqing_jiaoxin_car(true)}, kSpeed);
    for (ContactPoint& contact : train.contacts) contact.unilateral = true;  // modes to switch below
    return CoupledSystem(bridge_on(arc), std::move(train), false, rough);
  };
  CoupledSystem reused = make();
  const Index n = reused.size();
  std::srand(11);
  const Vector u = Vector::Random(n) * 1e-3, v = Vector::Random(n) * 1e-3, a = Vector::Random(n);
  auto residual = [&](const CoupledSystem& system, double t) {
    Vector r(n);
    system.residual(t, u, v, a, r);
    return r;
  };
  auto forces = [&](const CoupledSystem& system, double t) {
    Vector F;
    system.interaction_forces(t, u, v, F);
    return F;
  };
  auto tangent = [&](const CoupledSystem& system, double t) {
    SparseMatrix G;
    system.tangent(t, u, v, {.mass = 1.0, .damping = 2.0, .stiffness = 3.0}, G);
    return G;
  };
  auto switching = [&](const CoupledSystem& system, double t) {
    std::vector<double> g(system.mode_count());
    system.switching_functions(t, u, v, g);
    return g;
  };
  // Tangents at another time in between, the same elements under the tyres (t + 1e-4 s: the
  // pattern kept, new values) or other ones (t + 0.5 s: the pattern rebuilt).
  for (double t : {1.7, 1.7, 0.4, 1.7, 2.9, 0.4}) {
    EXPECT_EQ(residual(reused, t), residual(make(), t)) << "t = " << t;
    for (double dt : {1e-4, 0.5, 1e-4}) {
      const SparseMatrix G = tangent(reused, t + dt), fresh = tangent(make(), t + dt);
      EXPECT_EQ(G.nonZeros(), fresh.nonZeros()) << "t = " << t + dt;
      EXPECT_EQ((G - fresh).norm(), 0.0) << "t = " << t + dt;
    }
    EXPECT_EQ(forces(reused, t), forces(make(), t)) << "t = " << t;
    EXPECT_EQ(switching(reused, t), switching(make(), t)) << "t = " << t;
    EXPECT_EQ(reused.pattern_epoch(t), make().pattern_epoch(t)) << "t = " << t;
  }
  // Tyres lifting off change the equations and the pattern at the same time: the reused
  // system, its kinematics and pattern current for t, agrees with a fresh one in those modes.
  const double t = 1.7;
  const std::vector<int> lift(reused.mode_count(), -1);  // every tyre off: its couplings leave the pattern
  const SparseMatrix before = tangent(reused, t);
  ASSERT_TRUE(reused.set_modes(lift));
  CoupledSystem lifted = make();
  ASSERT_TRUE(lifted.set_modes(lift));
  EXPECT_EQ(residual(reused, t), residual(lifted, t));
  const SparseMatrix G = tangent(reused, t), fresh = tangent(lifted, t);
  EXPECT_LT(G.nonZeros(), before.nonZeros());
  EXPECT_EQ(G.nonZeros(), fresh.nonZeros());
  EXPECT_EQ((G - fresh).norm(), 0.0);
  EXPECT_EQ(reused.pattern_epoch(t), lifted.pattern_epoch(t));
  EXPECT_LT(testing::tangent_error(reused, 1.7, u, v, a), 1e-6);  // after all that, still the derivative
}

// A train at rest has no slip model: no lateral tyre forces at v = 0.
TEST(RollingTyres, AbsentAtRest) {
  const CoupledSystem system(bridge_on(straight_track()), make_monorail_train({chongqing_jiaoxin_car(true)}, 0.0));
  Vector v = Vector::Zero(system.size());
  v[bogie_dof(0, kLateral, system)] = 0.05;
  for (double F : lateral_forces(system, 0.0, Vector::Zero(system.size()), v)) EXPECT_EQ(F, 0.0);
}

}  // namespace
}  // namespace monovbi
