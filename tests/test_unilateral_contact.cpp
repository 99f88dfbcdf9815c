// Unilateral tyres (docs/theory.md §4.2): a mass on an undamped unilateral spring, thrown
// up from its static equilibrium, bounces: in contact it swings at ω = √(k/m), it leaves
// the spring where the spring force reaches zero, flies under gravity, and lands with the
// speed it left with. Closed form against every integrator: the lift-off and landing times,
// the flight's apex, and the number of mode switches.

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "model/coupled_system.hpp"
#include "solvers/integrator.hpp"
#include "tests/support/sections.hpp"

namespace monovbi {
namespace {

constexpr double kBodyMass = 1000.0, kStiffness = 1e6, kThrow = 1.0;  // kg, N/m, m/s upward

struct Bounce {
  double omega = std::sqrt(kStiffness / kBodyMass);
  double lift_off = std::asin(kGravity / (kThrow * omega)) / omega;  // spring force mg − k x = 0
  double lift_speed = std::sqrt(kThrow * kThrow - (kGravity / omega) * (kGravity / omega));
  double flight = 2 * lift_speed / kGravity;
  // Between flights the spring is compressed below x = mg/k, above the equilibrium: more
  // than half a swing.
  double contact = (std::numbers::pi + 2 * std::asin(kGravity / (kThrow * omega))) / omega;
  double apex = kBodyMass * kGravity / kStiffness + lift_speed * lift_speed / (2 * kGravity);  // above equilibrium
};

std::shared_ptr<const Bridge> short_bridge() {
  BridgeSpec spec;
  spec.spans = {10.0};
  spec.elements_per_span = 2;
  spec.section = testing::yang_yau_beam();
  return std::make_shared<const Bridge>(spec);
}

struct Record {
  std::vector<double> t, height;
  std::vector<bool> lifted;
};

class UnilateralBounce : public ::testing::TestWithParam<std::string> {};

TEST_P(UnilateralBounce, LiftsOffFliesAndLandsAsTheClosedForm) {
  VehicleModel mass = make_sprung_mass(kBodyMass, kStiffness, 0.0, 1.0);
  mass.contacts[0].unilateral = true;
  CoupledSystem system(short_bridge(), mass, /*rigid_bridge=*/true);
  const Index z = system.vehicle_begin();
  Vector u0 = Vector::Zero(system.size()), v0 = Vector::Zero(system.size());
  v0[z] = kThrow;

  IntegratorOptions options;
  options.name = GetParam();
  options.dt = 1e-4;
  options.rtol = 1e-8;
  options.atol = 1e-12;
  options.atol_velocity = 1e-10;
  const double dt_out = 1e-4, duration = 0.6;
  std::vector<double> times;
  for (int i = 0; i <= static_cast<int>(std::round(duration / dt_out)); ++i) times.push_back(i * dt_out);
  const auto run = [&](Record& record) {
    return make_integrator(options)->integrate(system, u0, v0, times,
                                               [&](double t, const Vector& u, const Vector&, const Vector&) {
                                                 record.t.push_back(t);
                                                 record.height.push_back(u[z]);
                                                 record.lifted.push_back(system.lifted(0));
                                               });
  };
  Record record, again;
  const auto counters = run(record);
  // A second run on the same system starts afresh, whatever modes the first left.
  run(again);
  EXPECT_EQ(again.height, record.height) << options.name;
  const Bounce b;
  // Switch times from the recorded modes, to within one output interval.
  std::vector<double> switches;
  for (std::size_t i = 1; i < record.t.size(); ++i)
    if (record.lifted[i] != record.lifted[i - 1]) switches.push_back(record.t[i]);
  const std::vector<double> expected{b.lift_off, b.lift_off + b.flight, b.lift_off + b.flight + b.contact,
                                     b.lift_off + 2 * b.flight + b.contact};
  ASSERT_EQ(switches.size(), expected.size()) << options.name;
  EXPECT_EQ(counters.mode_switches, 4) << options.name;
  // The mode is read at output times (Δt_out = 0.1 ms); the fixed-step schemes switch at a
  // step end (Δt = 0.1 ms) and their trapezoidal phase error over ~30 steps of ωΔt = 3e-3
  // is far below that.
  for (std::size_t j = 0; j < switches.size(); ++j)
    EXPECT_NEAR(switches[j], expected[j], 2.01 * dt_out) << options.name << ", switch " << j;
  // The apex of the first flight: root finding puts the lift-off where the force vanishes,
  // to the tolerance (rtol 1e-8; sampling the apex at Δt_out costs g·Δt_out²/8 ≈ 1e-8 m,
  // 2e-7 of it); a fixed-step scheme applies the new mode over the whole step in which it
  // switches, an impulse error of up to k·v₁·Δt²/2 = 5e-3 N·s, 5e-6 of m·v₁, twice that in height.
  double apex = 0.0;
  for (std::size_t i = 0; i < record.t.size() && record.t[i] < expected[1]; ++i) apex = std::max(apex, record.height[i]);
  const bool adaptive = options.name == "ida" || options.name == "arkode";
  EXPECT_NEAR(apex / b.apex, 1.0, adaptive ? 1e-6 : 2e-5) << options.name;
  std::cout << options.name << ": apex error " << apex / b.apex - 1 << ", " << counters.steps << " steps\n";
}

INSTANTIATE_TEST_SUITE_P(EveryIntegrator, UnilateralBounce,
                         ::testing::Values("newmark-staggered", "newmark", "generalized-alpha", "ida", "arkode"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// A bilateral spring (the default) never lifts: the same throw swings it through tension.
TEST(UnilateralContact, BilateralByDefault) {
  const CoupledSystem system(short_bridge(), make_sprung_mass(kBodyMass, kStiffness, 0.0, 1.0), true);
  EXPECT_EQ(system.mode_count(), 0u);
}

}  // namespace
}  // namespace monovbi
