// The straddle-monorail train: static tyre loads against the train's weight, and the
// vehicle's own modes on a rigid track against hand calculations from the preset.

#include <cmath>
#include <numbers>

#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include "model/coupled_system.hpp"
#include "model/vehicle/vehicle_modes.hpp"
#include "model/vehicle/monorail.hpp"
#include "tests/support/sections.hpp"

namespace monovbi {
namespace {

constexpr double two_pi = 2 * std::numbers::pi;

std::vector<MonorailCarParameters> four_cars() {
  return {chongqing_jiaoxin_car(true), chongqing_jiaoxin_car(false), chongqing_jiaoxin_car(false),
          chongqing_jiaoxin_car(true)};
}

// Static equilibrium (v → 0, straight, smooth): with the whole train standing on a
// flexible viaduct, the running tyres carry the train's weight (to 1e-9) and each carries
// exactly its geometric share, (M_body/2 + M_bogie)·g/4.
TEST(Monorail, StaticRunningTyreLoadsSumToTheTrainWeight) {
  BridgeSpec spec;
  spec.spans = {20.0, 20.0, 20.0, 20.0};
  spec.elements_per_span = 10;
  spec.section = testing::pc_track_beam();
  const auto cars = four_cars();
  const CoupledSystem system(std::make_shared<const Bridge>(spec), make_monorail_train(cars, 1e-3));
  const double t = 70.0 / 1e-3;  // the leading tyre at 70 m: the train (59 m) is on the bridge
  const Index n = system.size();
  SparseMatrix K;
  const Vector zero = Vector::Zero(n);
  system.tangent(t, zero, zero, {0, 0, 1}, K);
  Vector r0(n);
  system.residual(t, zero, zero, zero, r0);
  Eigen::SparseLU<SparseMatrix> lu(K);
  ASSERT_EQ(lu.info(), Eigen::Success);
  const Vector u = lu.solve(-r0);
  Vector F;
  system.interaction_forces(t, u, zero, F);
  double running = 0.0, weight = 0.0;
  for (const auto& car : cars) weight += car.total_mass() * kGravity;
  const auto& contacts = system.vehicle().contacts;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (contacts[k].name.find(".running.") == std::string::npos) continue;
    running += F[static_cast<Index>(k)];
    const int car = contacts[k].name[3] - '1';
    const double share = (cars[car].body_mass() / 2 + cars[car].bogie_mass) * kGravity / 4;
    EXPECT_NEAR(F[static_cast<Index>(k)] / share, 1.0, 1e-9) << contacts[k].name;
  }
  EXPECT_NEAR(running / weight, 1.0, 1e-9);
  EXPECT_EQ(contacts.size(), 4u * 2u * 10u);  // 10 tyres per bogie
}

/// The static state of the system at time t: K u = −r(t, 0, 0, 0).
Vector static_state(const CoupledSystem& system, double t) {
  const Index n = system.size();
  const Vector zero = Vector::Zero(n);
  SparseMatrix K;
  system.tangent(t, zero, zero, {0, 0, 1}, K);
  Vector r0(n);
  system.residual(t, zero, zero, zero, r0);
  Eigen::SparseLU<SparseMatrix> lu(K);
  EXPECT_EQ(lu.info(), Eigen::Success);
  return lu.solve(-r0);
}

// Steady curving on a rigid track (R = 150 m, 12 %): per car, the change of the lateral
// force that the tyres (guide, stabilising and the running tyres' cornering) put on the beam equals the
// unbalanced lateral load M v²/R·cosθ − M g·sinθ, and changes sign at the balance speed
// √(g R tanθ). The guide tyres alone carry more than all of it: the roll moment of the
// load, applied at the centres of gravity, is taken mostly by the guide–stabilising tyre
// couple, so the stabilising tyres push the other way. Their shares are reported.
TEST(Monorail, SteadyCurvingLateralForcesBalanceTheUnbalancedLoad) {
  const double R = 150.0, e = 0.12, theta = std::atan(e);
  BridgeSpec spec;
  spec.spans = {20.0, 20.0, 20.0};
  spec.elements_per_span = 10;
  spec.section = testing::pc_track_beam();
  spec.alignment = std::make_shared<const Alignment>(Alignment::circular_arc(60.0, R, CurveDirection::right, e));
  const auto bridge = std::make_shared<const Bridge>(spec);
  const double balance = std::sqrt(kGravity * R * std::tan(theta));
  for (double kmh : {30.0, 40.0, 50.0, 60.0, 65.0}) {
    const double v = kmh / 3.6;
    const auto cars = four_cars();
    const CoupledSystem system(bridge, make_monorail_train(cars, v), /*rigid_bridge=*/true);
    const double t = 30.0 / v;  // well inside the curve (which continues beyond the bridge)
    const Vector u = static_state(system, t);
    Vector F;
    system.interaction_forces(t, u, Vector::Zero(system.size()), F);
    const auto& contacts = system.vehicle().contacts;
    for (int car = 0; car < 4; ++car) {
      double lateral = 0.0, guide = 0.0;
      for (std::size_t k = 0; k < contacts.size(); ++k) {
        const std::string& name = contacts[k].name;
        if (name.rfind("car" + std::to_string(car + 1) + ".", 0) != 0) continue;
        const bool is_guide = name.find(".guide.") != std::string::npos;
        if (!is_guide && name.find(".stabilising.") == std::string::npos) continue;
        // A face's tyre pushes the bogie along the face's outward normal, the beam against it:
        // the force on the beam along +y (outward on this right-hand curve).
        const double outward = contacts[k].surface.side == Side::left ? 1.0 : -1.0;
        const double change = -(F[static_cast<Index>(k)] - contacts[k].preload) * outward;
        lateral += change;
        if (is_guide) guide += change;
      }
      // The running tyres' cornering forces, on the beam along +y (after the contacts in F).
      const auto& rolling = system.vehicle().rolling_tyres;
      for (std::size_t j = 0; j < rolling.size(); ++j)
        if (rolling[j].name.rfind("car" + std::to_string(car + 1) + ".", 0) == 0)
          lateral += F[static_cast<Index>(contacts.size() + j)];
      const double M = cars[car].total_mass();
      const double expected = M * (v * v / R * std::cos(theta) - kGravity * std::sin(theta));
      EXPECT_NEAR(lateral / expected, 1.0, 1e-6) << kmh << " km/h, car " << car + 1;
      EXPECT_EQ(lateral > 0, v > balance) << kmh << " km/h";
      if (car == 0) std::cout << kmh << " km/h: lateral tyre force change " << lateral << " N (guide tyres " << guide
                              << " N), M(v²/R cosθ − g sinθ) = " << expected << " N\n";
    }
  }
}

/// The frequency of the vehicle mode (model/vehicle/vehicle_modes.hpp, as `monovbi modes
/// --vehicle` prints them) whose modal mass is most in body DOF d.
double body_mode_hz(const std::vector<VehicleMode>& modes, const VehicleModel& v, Index d) {
  double best = 0.0, frequency = 0.0;
  for (const auto& m : modes) {
    const double share = v.mass[d] * m.shape[d] * m.shape[d] / m.shape.dot(v.mass.cwiseProduct(m.shape));
    if (share > best) best = share, frequency = m.frequency_hz;
  }
  return frequency;
}

std::vector<double> eigen_hz(const Eigen::MatrixXd& K, const Eigen::VectorXd& m) {
  const Eigen::VectorXd s = m.cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(s.asDiagonal() * K * s.asDiagonal());
  std::vector<double> f;
  for (Index j = 0; j < K.rows(); ++j) f.push_back(std::sqrt(solver.eigenvalues()[j]) / two_pi);
  return f;
}

// Body bounce, sway and roll on a rigid track against hand calculations: the bounce of
// the body on 4 air springs over both bogies on 8 running tyres (2 DOF), and the coupled
// sway–roll of body and bogies in phase on the air springs and the 4 guide, 2 stabilising
// and 4 running tyres of each bogie (4 DOF), written here from the preset's numbers.
TEST(Monorail, BodyBounceSwayAndRollMatchHandCalculations) {
  const MonorailCarParameters p = chongqing_jiaoxin_car(false);
  const VehicleModel v = make_monorail_train({p}, 10.0);
  const auto modes = vehicle_modes(v);
  const double Mc = p.body_mass(), Mt = p.bogie_mass;

  // Bounce: [z_c, z_t (both bogies)].
  Eigen::Matrix2d Kb;
  const double kz = 4 * p.air_vertical_stiffness, kr = 8 * p.running_stiffness;
  Kb << kz, -kz, -kz, kz + kr;
  const double bounce = eigen_hz(Kb, Eigen::Vector2d(Mc, 2 * Mt))[0];

  // Sway and roll: [y_c, φ_c, y_t, φ_t], the two bogies lumped (in phase).
  const double cb = p.air_spring_height - p.body_cg_height, ct = p.air_spring_height - p.bogie_cg_height;
  const double ky = 4 * p.air_lateral_stiffness, kphi = 4 * p.air_vertical_stiffness * std::pow(p.air_spring_half_spacing, 2);
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
  auto spring = [&K](const Eigen::Vector4d& d, double k) { K += k * d * d.transpose(); };
  spring({1, -cb, -1, ct}, ky);                    // air springs, lateral: (y_c − c_b φ_c) − (y_t − c_t φ_t)
  spring({0, 1, 0, -1}, kphi);                     // air springs, vertical couple
  const double cg = -(p.bogie_cg_height + p.guide_depth), cs = -(p.bogie_cg_height + p.stabilising_depth);
  spring({0, 0, 1, -cg}, 2 * 4 * p.guide_stiffness);       // 4 guide tyres per bogie, 2 bogies
  spring({0, 0, 1, -cs}, 2 * 2 * p.stabilising_stiffness); // 2 stabilising tyres per bogie
  spring({0, 0, 0, 1}, 2 * 4 * p.running_stiffness * std::pow(p.running_tyre_half_track, 2));
  const Eigen::Vector4d m(Mc, p.body_roll_inertia_per_kg * Mc, 2 * Mt, 2 * p.bogie_roll_inertia);
  const auto sway_roll = eigen_hz(K, m);

  EXPECT_NEAR(body_mode_hz(modes, v, kVertical) / bounce, 1.0, 0.02);
  EXPECT_NEAR(body_mode_hz(modes, v, kLateral) / sway_roll[0], 1.0, 0.02);
  EXPECT_NEAR(body_mode_hz(modes, v, kRoll) / sway_roll[1], 1.0, 0.02);
  // The preset's intended ranges (docs/vehicle.md): bounce ≈ 1.0–1.2 Hz.
  EXPECT_GT(bounce, 0.9);
  EXPECT_LT(bounce, 1.3);
  std::cout << "body bounce " << bounce << " Hz, sway " << sway_roll[0] << " Hz, roll " << sway_roll[1] << " Hz\n";
}

}  // namespace
}  // namespace monovbi
