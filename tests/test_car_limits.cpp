// The car within its limits (docs/vehicle.md, "Limits of the suspension"): the anti-roll bar,
// the lateral bump stops, a standing tyre's carcass and the couplers, each against a closed
// form of the same suspension, and the laws' own properties (C¹ stops, Σ F = M a, energy).

#include <cmath>
#include <numbers>

#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include "model/coupled_system.hpp"
#include "model/vehicle/monorail.hpp"
#include "solvers/integrator.hpp"
#include "tests/support/sections.hpp"
#include "tests/support/tangent_check.hpp"

namespace monovbi {
namespace {

constexpr double kCant = 0.12, kRadius = 150.0;

std::shared_ptr<const Bridge> limits_viaduct(std::shared_ptr<const Alignment> alignment) {
  BridgeSpec spec;
  spec.spans = {20.0, 20.0, 20.0};
  spec.elements_per_span = 6;
  spec.section = testing::pc_track_beam();
  spec.damping_ratio = 0.02;
  spec.alignment = std::move(alignment);
  return std::make_shared<const Bridge>(spec);
}

std::shared_ptr<const Alignment> limits_arc(double radius = kRadius) {
  return std::make_shared<const Alignment>(Alignment::circular_arc(60.0, radius, CurveDirection::right, kCant));
}

/// The preset's four cars (head, middle, middle, head) with the estimated anti-roll bar.
std::vector<MonorailCarParameters> real_cars() {
  std::vector<MonorailCarParameters> cars;
  for (int k = 0; k < 4; ++k) {
    MonorailCarParameters car = chongqing_jiaoxin_car(k == 0 || k == 3);
    car.anti_roll_stiffness = kEstimatedAntiRollStiffness;
    cars.push_back(car);
  }
  return cars;
}

/// The static equilibrium K u = f of a system at t (Newton's method, for the stops).
Vector static_equilibrium(const CoupledSystem& system, double t) {
  const Index n = system.size();
  const Vector zero = Vector::Zero(n);
  Vector u = zero, r(n);
  for (int iteration = 0; iteration < 30; ++iteration) {
    system.residual(t, u, zero, zero, r);
    SparseMatrix K;
    system.tangent(t, u, zero, {0, 0, 1}, K);
    Eigen::SparseLU<SparseMatrix> lu(K);
    const Vector step = lu.solve(-r);
    u += step;
    if (step.lpNorm<Eigen::Infinity>() < 1e-14) break;
  }
  return u;
}

double travel_of(const std::vector<std::pair<Index, double>>& weights, const CoupledSystem& system, const Vector& u) {
  double q = 0.0;
  for (auto [i, w] : weights) q += w * u[system.vehicle_begin() + i];
  return q;
}

// A train standing on the 12 % cant of R = 150 m (rigid track): each body leans on its air
// springs and bar, each bogie on its tyres. The model's static equations for one car reduce
// by symmetry to closed forms (the cant's gravity component −g sin θ₀ on every mass):
//   the air springs' lateral travel      δ = −M g sin θ₀ / (4 k_l),
//   the body's roll over its bogies      ρ = −(h_s − h_b) M g sin θ₀ / (4 k_v b₃² + 2 k_φ),
//   the bogie's (y, φ) on its tyres      from the 2 × 2 of its lateral springs (guide,
//   stabilising, carcass) at their depths, their chord offsets −κa²/2, and the running
//   tyres' roll stiffness 4 k_r t²,
// and the tyre loads from those. The equations are linear while the stops stay free, so the
// closed form is exact: the tolerance is round-off (1e-9 relative), not the 1 %.
TEST(CarLimits, StandingTrainOnTheCantIsTheClosedForm) {
  const std::vector<MonorailCarParameters> cars = real_cars();
  VehicleModel train = make_monorail_train(cars, 0.0);
  for (ContactPoint& contact : train.contacts) contact.offset -= 62.0;  // every car on the arc
  const CoupledSystem system(limits_viaduct(limits_arc()), std::move(train), /*rigid_bridge=*/true);
  const Vector u = static_equilibrium(system, 0.0);
  const Vector zero = Vector::Zero(system.size());
  Vector F;
  system.interaction_forces(0.0, u, zero, F);
  const double cant = system.bridge().alignment().at(30.0).cant;  // θ₀ = atan(0.12)
  const double s = std::sin(cant), c0 = std::cos(cant), g = kGravity, kappa = 1.0 / kRadius;

  for (int car = 0; car < 4; ++car) {
    const MonorailCarParameters& p = cars[car];
    const double M = p.body_mass(), m = p.bogie_mass;
    const double delta = -M * g * s / (4 * p.air_lateral_stiffness);
    const double arm = p.air_spring_height - p.body_cg_height;  // h_s − h_b
    const double K_rho = 4 * p.air_vertical_stiffness * p.air_spring_half_spacing * p.air_spring_half_spacing +
                         2 * p.anti_roll_stiffness;
    const double rho = -arm * M * g * s / K_rho;
    // The bogie's lateral springs: (stiffness, height from its CG, chord offset).
    struct Spring {
      double k, c, o;
    };
    const double h_g = p.bogie_cg_height;
    const std::vector<Spring> springs{
        {4 * p.guide_stiffness, -(h_g + p.guide_depth), -kappa * p.guide_half_spacing * p.guide_half_spacing / 2},
        {2 * p.stabilising_stiffness, -(h_g + p.stabilising_depth), 0.0},
        {4 * p.carcass_lateral_stiffness, -h_g, -kappa * p.axle_half_spacing * p.axle_half_spacing / 2}};
    double A = 0, B = 0, C = 0, O = 0, P = 0;
    for (const Spring& k : springs) A += k.k, B += k.k * k.c, C += k.k * k.c * k.c, O += k.k * k.o, P += k.k * k.c * k.o;
    const double t = p.running_tyre_half_track, K_r = 4 * p.running_stiffness * t * t;
    const double c_s = p.air_spring_height - h_g;  // the air springs above the bogie's CG
    const double F_y = -m * g * s - M * g * s / 2, M_x = c_s * M * g * s / 2 + K_rho / 2 * rho;
    // A y − B φ = F_y + O,  B y − (C + K_r) φ = P − M_x
    const double det = -A * (C + K_r) + B * B;
    const double y = ((F_y + O) * -(C + K_r) + B * (P - M_x)) / det;
    const double phi = (A * (P - M_x) - B * (F_y + O)) / det;

    for (int bogie = 0; bogie < 2; ++bogie) {
      const SecondaryTravel secondary = monorail_secondary_travel(p, car, bogie);
      const Index v0 = system.vehicle_begin();
      const double bogie_roll = u[v0 + monorail_bogie_dof(car, bogie, kRoll)];
      EXPECT_NEAR(travel_of(secondary.lateral, system, u), delta, 1e-9 * std::abs(delta)) << car << bogie;
      EXPECT_NEAR(travel_of(secondary.roll, system, u), rho, 1e-9 * std::abs(rho)) << car << bogie;
      EXPECT_NEAR(bogie_roll, phi, 1e-9 * std::abs(phi)) << car << bogie;
      EXPECT_NEAR(u[v0 + monorail_bogie_dof(car, bogie, kLateral)], y, 1e-9 * std::abs(y)) << car << bogie;
      EXPECT_LT(std::abs(delta), p.lateral_stop_clearance) << "the body stands clear of its stops";
      // Tyre loads, 10 per bogie: 4 running (left +t, right −t), 4 guide, 2 stabilising.
      const std::size_t first = static_cast<std::size_t>(car * 20 + bogie * 10);
      const double running = (M / 2 + m) * g / 4 - (M / 2 + m) * g * (1 - c0) / 4;
      for (int k = 0; k < 4; ++k) {
        const double side = k % 2 == 0 ? 1.0 : -1.0;
        const double expected = running - p.running_stiffness * side * t * phi;
        EXPECT_NEAR(F[static_cast<Index>(first + k)], expected, 1e-9 * expected) << car << bogie << k;
      }
      const double guide_c = -(h_g + p.guide_depth), guide_o = springs[0].o;
      for (int k = 0; k < 4; ++k) {
        const double side = k % 2 == 0 ? 1.0 : -1.0;  // left faces the +y side
        const double expected = p.guide_preload + side * p.guide_stiffness * (guide_o - (y - phi * guide_c));
        EXPECT_NEAR(F[static_cast<Index>(first + 4 + k)], expected, 1e-9 * p.guide_preload) << car << bogie << k;
      }
      const double stab_c = -(h_g + p.stabilising_depth);
      for (int k = 0; k < 2; ++k) {
        const double side = k == 0 ? 1.0 : -1.0;
        const double expected = p.stabilising_preload - side * p.stabilising_stiffness * (y - phi * stab_c);
        EXPECT_NEAR(F[static_cast<Index>(first + 8 + k)], expected, 1e-9 * p.stabilising_preload) << car << bogie << k;
      }
    }
  }
}

// The body's balance over its bogies holds on any track: on the finite-element bridge and on
// the reduced one (the shipped default), where the girder sags and twists under the standing
// train, the air springs' travel and the body's roll over its bogies are the same closed forms
// as on the rigid track. Tolerance: the static solve's round-off relative to the bridge's
// stiffness (1e-7 relative).
TEST(CarLimits, StandingBodiesBalanceOverTheirBogiesOnEveryBridgeModel) {
  const std::vector<MonorailCarParameters> cars = real_cars();
  const auto bridge = limits_viaduct(limits_arc());
  for (bool reduced : {false, true}) {
    VehicleModel train = make_monorail_train(cars, 0.0);
    for (ContactPoint& contact : train.contacts) contact.offset -= 62.0;  // on the bridge
    const CoupledSystem system(bridge, std::move(train), false, nullptr,
                               reduced ? std::make_shared<const ReducedBridge>(bridge, ReductionSpec{}) : nullptr);
    const Vector u = static_equilibrium(system, 0.0);
    const double s = std::sin(system.bridge().alignment().at(30.0).cant);
    for (int car = 0; car < 4; ++car) {
      const MonorailCarParameters& p = cars[static_cast<std::size_t>(car)];
      const double M = p.body_mass();
      const double delta = -M * kGravity * s / (4 * p.air_lateral_stiffness);
      const double rho = -(p.air_spring_height - p.body_cg_height) * M * kGravity * s /
                         (4 * p.air_vertical_stiffness * p.air_spring_half_spacing * p.air_spring_half_spacing +
                          2 * p.anti_roll_stiffness);
      // Per bogie the shares may differ on a flexible girder; their sums are the body's balance.
      double travel_sum = 0.0, roll_sum = 0.0;
      for (int bogie = 0; bogie < 2; ++bogie) {
        const SecondaryTravel secondary = monorail_secondary_travel(p, car, bogie);
        travel_sum += travel_of(secondary.lateral, system, u);
        roll_sum += travel_of(secondary.roll, system, u);
      }
      EXPECT_NEAR(travel_sum / 2, delta, 1e-7 * std::abs(delta)) << (reduced ? "reduced" : "finite-element") << car;
      EXPECT_NEAR(roll_sum / 2, rho, 1e-7 * std::abs(rho)) << (reduced ? "reduced" : "finite-element") << car;
    }
  }
}

// The stop's law: free within the clearance, C¹ at first touch and at full stiffness, its
// energy the integral of its force.
TEST(CarLimits, StopForceIsContinuouslyDifferentiable) {
  const TravelStop stop{"stop", {}, 0.04, 2.0e6, 0.01};
  EXPECT_EQ(stop.force(0.039).first, 0.0);
  EXPECT_EQ(stop.force(-0.04).first, 0.0);
  for (double edge : {0.04, 0.05, -0.04, -0.05}) {
    const double h = 1e-9;
    const auto below = stop.force(edge - h), above = stop.force(edge + h);
    EXPECT_NEAR(below.first, above.first, 2.0e6 * 3 * h) << edge;   // continuous force
    EXPECT_NEAR(below.second, above.second, 2.0e6 * 3 * h / 0.01) << edge;  // and tangent
  }
  for (double q : {0.041, 0.045, 0.052, -0.047, -0.08}) {
    const double h = 1e-7;
    EXPECT_NEAR((stop.force(q + h).first - stop.force(q - h).first) / (2 * h), stop.force(q).second, 1e-3)
        << "the tangent is the force's derivative at " << q;
    EXPECT_NEAR((stop.energy(q + h) - stop.energy(q - h)) / (2 * h), stop.force(q).first, 1e-3)
        << "the force is the energy's derivative at " << q;
  }
  EXPECT_DOUBLE_EQ(stop.force(0.08).first, 2.0e6 * (0.04 - 0.005));  // beyond the ramp: linear
}

/// One car at v on a rigid straight track... or on R with the cant, rigid.
CoupledSystem rigid_train(const std::vector<MonorailCarParameters>& cars, double speed, double radius,
                          const TrainCoupling& coupling = {}) {
  VehicleModel train = make_monorail_train(cars, speed, 0.75, coupling);
  return CoupledSystem(limits_viaduct(limits_arc(radius)), std::move(train), /*rigid_bridge=*/true);
}

// Steady curving at cant excess and deficiency, quasi-static: with the unbalanced lateral
// acceleration a_u = v²κ cos θ₀ − g sin θ₀ on every mass, the air springs' travel is
// M a_u/(4 k_l) while the stops are free, and once it passes the clearance the stop takes
// the rest: 2 k_l δ + F_stop(δ) = M a_u/2 per bogie, solved here by bisection on the law.
TEST(CarLimits, SteadyCurvingTravelIsTheClosedFormWithAndWithoutTheStops) {
  // R = 50 m at 30 km/h is the highest speed at which no tyre pulls there (the stabilising
  // tyres start to at about 31 km/h); at 50 km/h the bodies ride on their stops.
  for (const auto& [radius, speed_kmh] :
       {std::pair{150.0, 0.0}, std::pair{150.0, 65.0}, std::pair{50.0, 30.0}, std::pair{50.0, 50.0}}) {
    const std::vector<MonorailCarParameters> cars = {real_cars()[0]};
    const double speed = speed_kmh / 3.6;
    const CoupledSystem system = rigid_train(cars, speed, radius);
    // The train's frame on the arc from t = 0 (the track continues as it ends: steady curving).
    const Vector u = static_equilibrium(system, 0.0);
    const MonorailCarParameters& p = cars[0];
    const double cant = system.bridge().alignment().at(30.0).cant;
    const double a_u = speed * speed / radius * std::cos(cant) - kGravity * std::sin(cant);
    const double load = p.body_mass() * a_u / 2;  // per bogie, N
    const TravelStop& stop = system.vehicle().stops.front();
    double lo = -1.0, hi = 1.0;  // the travel δ with 2 k_l δ + F(δ) = load
    for (int k = 0; k < 200; ++k) {
      const double mid = (lo + hi) / 2;
      (2 * p.air_lateral_stiffness * mid + stop.force(mid).first < load ? lo : hi) = mid;
    }
    const double expected = (lo + hi) / 2;
    // The body's roll over its bogies: the springs' and the stop's lateral force, M a_u in all,
    // acts at the air springs' height, h_s − h_b from its centre of gravity.
    const double K_rho = 4 * p.air_vertical_stiffness * p.air_spring_half_spacing * p.air_spring_half_spacing +
                         2 * p.anti_roll_stiffness;
    const double rho = (p.air_spring_height - p.body_cg_height) * p.body_mass() * a_u / K_rho;
    for (int bogie = 0; bogie < 2; ++bogie) {
      const SecondaryTravel secondary = monorail_secondary_travel(p, 0, bogie);
      EXPECT_NEAR(travel_of(secondary.lateral, system, u), expected, 1e-9 * std::abs(expected))
          << "R = " << radius << " m, " << speed_kmh << " km/h";
      EXPECT_NEAR(travel_of(secondary.roll, system, u), rho, 1e-9 * std::abs(rho)) << "R = " << radius << " m, " << speed_kmh << " km/h";
    }
    std::cout << "R = " << radius << " m at " << speed_kmh << " km/h: a_u = " << a_u << " m/s², travel "
              << 1e3 * expected << " mm (clearance " << 1e3 * p.lateral_stop_clearance << " mm)\n";
  }
}

// A train braking to a stop: below 1 m/s the slip forces fade out and the carcass springs in,
// both with weights continuous in v, so no force jumps as it passes 1 m/s. At a fixed state
// (u, v) off equilibrium, every entry of the residual (every force on every unknown) and every
// tyre force changes by O(ε) across the fade speed: from ε = 1e-3 s to 1e-6 s the change falls
// with ε (a jump would stay).
TEST(CarLimits, NoForceJumpsWhereTheTyresStopRolling) {
  std::vector<MonorailCarParameters> cars = {real_cars()[0]};
  VehicleModel train = make_monorail_train(cars, 10.0);
  train.motion = MotionLaw::uniform(10.0, -1.0, 0.0, 0.0, INFINITY);  // 1 m/s at t = 9 s
  const CoupledSystem system(limits_viaduct(limits_arc()), std::move(train), /*rigid_bridge=*/true);
  const Index n = system.size(), v0 = system.vehicle_begin();
  Vector u = Vector::Zero(n), v = Vector::Zero(n);
  for (Index i = v0; i < n; ++i) u[i] = 1e-3 * std::sin(1.7 * static_cast<double>(i)), v[i] = 1e-2 * std::cos(0.9 * static_cast<double>(i));
  const auto change = [&](double eps) {
    Vector r_before(n), r_after(n), F_before, F_after;
    const Vector a = Vector::Zero(n);
    system.residual(9.0 - eps, u, v, a, r_before);
    system.interaction_forces(9.0 - eps, u, v, F_before);
    system.residual(9.0 + eps, u, v, a, r_after);
    system.interaction_forces(9.0 + eps, u, v, F_after);
    return std::pair{(r_after - r_before).lpNorm<Eigen::Infinity>(), (F_after - F_before).lpNorm<Eigen::Infinity>()};
  };
  const auto coarse = change(1e-3), fine = change(1e-6);
  EXPECT_GT(coarse.first, 0.0) << "the fade changes the forces";
  EXPECT_LT(fine.first, 1e-2 * coarse.first) << "residual: a jump at 1 m/s";
  EXPECT_LT(fine.second, 1e-2 * coarse.second) << "tyre forces: a jump at 1 m/s";
}

// The new forces' tangents are the residual's derivatives: the stops where they touch (their
// tangent depends on u), the carcass springs half faded in (0.5 m/s), the couplers on a curve
// and the frame's Coriolis terms, on the finite-element and on the reduced bridge. The
// stops' law is C¹ with a jump in its second derivative at the ramp's ends, which the state
// keeps away from; the central differences' error is then O(h² F''') + round-off.
TEST(CarLimits, TangentIsTheResidualsDerivativeWithStopsCarcassCouplersAndCoriolis) {
  std::vector<MonorailCarParameters> cars = real_cars();
  cars.resize(2);
  const auto bridge = limits_viaduct(limits_arc());
  for (bool reduced : {false, true}) {
    VehicleModel train = make_monorail_train(cars, 0.5, 0.75, TrainCoupling{CouplerParameters{}, {}});
    for (ContactPoint& contact : train.contacts) contact.offset -= 35.0;  // on the bridge
    train.coriolis = true;
    const CoupledSystem system(bridge, std::move(train), false, nullptr,
                               reduced ? std::make_shared<const ReducedBridge>(bridge, ReductionSpec{}) : nullptr);
    const Index n = system.size(), v0 = system.vehicle_begin();
    Vector u = Vector::Zero(n), v = Vector::Zero(n);
    for (Index i = 0; i < n; ++i) {
      u[i] = 1e-4 * std::sin(1.3 * static_cast<double>(i));
      v[i] = 1e-3 * std::cos(0.7 * static_cast<double>(i));
    }
    u[v0 + monorail_body_dof(0, kLateral)] += 0.047;   // car 1 on its stops, within their ramp
    u[v0 + monorail_body_dof(1, kLateral)] -= 0.065;   // car 2 beyond it
    ASSERT_TRUE(system.stops_engaged(u));
    const double error = testing::tangent_error(system, 0.3, u, v, Vector::Zero(n), 1e-7);
    EXPECT_LT(error, 1e-5) << (reduced ? "reduced" : "finite-element") << " bridge";
  }
}

// The Coriolis and gyroscopic forces are skew in the velocities: they do no work.
TEST(CarLimits, CoriolisForcesDoNoWork) {
  std::vector<MonorailCarParameters> cars = {real_cars()[0]};
  const auto spiral = std::make_shared<const Alignment>(Alignment::circular_arc(60.0, 50.0, CurveDirection::right, kCant));
  const auto build = [&](bool coriolis) {
    VehicleModel train = make_monorail_train(cars, 15.0);
    train.coriolis = coriolis;
    return CoupledSystem(limits_viaduct(spiral), std::move(train), /*rigid_bridge=*/true);
  };
  const CoupledSystem with = build(true), without = build(false);
  const Index n = with.size(), v0 = with.vehicle_begin();
  Vector u = Vector::Zero(n), v = Vector::Zero(n), r_with(n), r_without(n);
  for (Index i = v0; i < n; ++i) v[i] = std::cos(0.37 * static_cast<double>(i));
  with.residual(1.0, u, v, Vector::Zero(n), r_with);
  without.residual(1.0, u, v, Vector::Zero(n), r_without);
  const Vector coriolis = r_with - r_without;
  EXPECT_GT(coriolis.norm(), 1.0) << "the terms are there (N)";
  EXPECT_LT(std::abs(v.dot(coriolis)), 1e-12 * coriolis.norm() * v.norm()) << "their power";
}

// Couplers carry a failed brake's share: car 2's running tyres push nothing along the track,
// the others M/M_braked times their own m·a, and each car's forces balance its m·a:
// tyres + coupler ahead − coupler behind = m_k a. The whole train's tyres sum to M a.
TEST(CarLimits, CouplersShareAFailedBrakeSoThatTheTrainBalances) {
  std::vector<MonorailCarParameters> cars = real_cars();
  const TrainCoupling coupling{CouplerParameters{}, {1}};
  VehicleModel train = make_monorail_train(cars, 10.0, 0.75, coupling);
  const double a = -1.0;
  train.motion = MotionLaw::uniform(10.0, a, 0.0, 0.0, INFINITY);
  const CoupledSystem system(limits_viaduct(limits_arc()), std::move(train), /*rigid_bridge=*/true);
  const Vector zero = Vector::Zero(system.size());
  Vector F;
  system.interaction_forces(0.5, zero, zero, F);
  std::vector<double> forces;
  system.suspension_forces(0.5, zero, zero, forces);
  const auto& contacts = system.vehicle().contacts;
  const std::size_t longitudinal_first = contacts.size() + system.vehicle().rolling_tyres.size();
  std::vector<double> tyres(4, 0.0);
  std::size_t m = longitudinal_first;
  for (const ContactPoint& contact : contacts)
    if (contact.longitudinal_mass != 0.0) tyres[static_cast<std::size_t>(contact.bogie.car - 1)] += F[static_cast<Index>(m++)];
  EXPECT_NEAR(tyres[1], 0.0, 1e-6) << "car 2's brake has failed";
  double total_mass = 0.0, total_force = 0.0;
  const std::size_t stops = system.vehicle().stops.size();
  for (int k = 0; k < 4; ++k) {
    const double ahead = k == 0 ? 0.0 : forces[stops + 2 * static_cast<std::size_t>(k - 1)];
    const double behind = k == 3 ? 0.0 : forces[stops + 2 * static_cast<std::size_t>(k)];
    const double mass = cars[static_cast<std::size_t>(k)].total_mass();
    EXPECT_NEAR(tyres[static_cast<std::size_t>(k)] + ahead - behind, mass * a, 1e-9 * mass) << "car " << k + 1;
    total_mass += mass, total_force += tyres[static_cast<std::size_t>(k)];
  }
  EXPECT_NEAR(total_force, total_mass * a, 1e-9 * total_mass);
  EXPECT_LT(forces[stops + 0], 0.0) << "car 2 runs into car 1, which brakes for both: coupler 1 in compression";
  EXPECT_GT(forces[stops + 2], 0.0) << "car 3 holds car 2 back: coupler 2 in tension";
}

// A coasting train (constant speed, straight rigid smooth track) with couplers, its bodies
// pushed onto their stops: the mechanical energy ½vᵀMv + ½uᵀK_c u + Σ U_stop plus the work of
// every non-conservative force (dampers, the tyres' slip) stays constant. K_c is the
// conservative stiffness: the same train at rest without carcass springs. Average-
// acceleration Newmark at a small step integrates it; the balance is kept to the step's
// accuracy (trapezoidal work over 0.1 ms samples).
TEST(CarLimits, CoastingTrainWithCouplersAndStopsBalancesItsEnergy) {
  std::vector<MonorailCarParameters> cars = real_cars();
  cars.resize(2);
  for (MonorailCarParameters& car : cars) car.carcass_lateral_stiffness = 0.0;
  const TrainCoupling coupling{CouplerParameters{}, {}};
  const auto straight = std::make_shared<const Alignment>(Alignment::straight(60.0));
  const auto build = [&](double speed) {
    return CoupledSystem(limits_viaduct(straight), make_monorail_train(cars, speed, 0.75, coupling), /*rigid_bridge=*/true);
  };
  CoupledSystem moving = build(12.0);
  const CoupledSystem resting = build(0.0);
  const Index n = moving.size(), v0 = moving.vehicle_begin();
  const Vector zero = Vector::Zero(n);
  SparseMatrix K;
  resting.tangent(0.0, zero, zero, {0, 0, 1}, K);  // stops free at u = 0
  const auto& stops = moving.vehicle().stops;
  const auto stop_energy = [&](const Vector& u) {
    double U = 0.0;
    for (const TravelStop& stop : stops) U += stop.energy(travel_of(stop.travel, moving, u));
    return U;
  };
  const auto energy = [&](const Vector& u, const Vector& v) {
    return 0.5 * v.dot(moving.mass_diagonal().cwiseProduct(v)) + 0.5 * u.dot(K * u) + stop_energy(u);
  };
  // Conservative forces g(u) = K u + stop forces; the rest of r(t, u, v, 0) does work.
  const auto conservative = [&](const Vector& u) {
    Vector r(n);
    resting.residual(0.0, u, zero, zero, r);
    return r;
  };
  Vector u0 = zero, vel0 = zero;
  for (int car = 0; car < 2; ++car) {
    // Released from the bodies displaced over their bogies, beyond the stops' clearance.
    u0[v0 + monorail_body_dof(car, kLateral)] = car == 0 ? 0.07 : -0.06;  // m
    vel0[v0 + monorail_body_dof(car, kRoll)] = 0.02;                      // rad/s
  }
  std::vector<double> times;
  for (int k = 0; k <= 4000; ++k) times.push_back(k * 1e-4);
  IntegratorOptions options;
  options.name = "newmark";
  options.dt = 1e-4;
  double work = 0.0, previous_power = 0.0, worst = 0.0, deepest = 0.0;
  const double E0 = energy(u0, vel0);
  bool first = true;
  make_integrator(options)->integrate(moving, u0, vel0, times,
                                      [&](double t, const Vector& u, const Vector& v, const Vector&) {
                                        Vector r(n);
                                        moving.residual(t, u, v, zero, r);
                                        const double power = v.dot(r - conservative(u));  // dissipated
                                        if (!first) work += 0.5 * (power + previous_power) * 1e-4;
                                        first = false, previous_power = power;
                                        worst = std::max(worst, std::abs(energy(u, v) + work - E0) / E0);
                                        for (const TravelStop& stop : stops)
                                          deepest = std::max(deepest, std::abs(travel_of(stop.travel, moving, u)) - stop.clearance);
                                      });
  EXPECT_GT(deepest, 0.002) << "the bodies reach their stops";
  EXPECT_GT(work, 0.05 * E0) << "the dampers take a good part of the energy";
  EXPECT_LT(worst, 1e-3);
  std::cout << "energy balance over 0.4 s: worst " << worst << " of E0 = " << E0 << " J; dissipated " << work
            << " J; deepest stop travel " << 1e3 * deepest << " mm\n";
}

}  // namespace
}  // namespace monovbi
