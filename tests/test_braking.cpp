// A train changing speed (docs/theory.md §4.3): the braking force reaches the bearings, the
// car body pitches as its suspension allows, the longitudinal forces do the kinetic energy's
// work, and a train that keeps its speed gives the constant-speed results bit for bit.

#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/run/simulation.hpp"
#include "model/vehicle/monorail.hpp"
#include "tests/support/scenario_text.hpp"

namespace monovbi {
namespace {

/// One head car of the Jiao-Xin train on a single 40 m span of the Jiao-Xin beam (the
/// finite-element bridge on rigid fork supports, fixed bearing at the start), `motion` the
/// vehicle's speed keys, `extra` further TOML.
std::filesystem::path write_scenario(const std::string& name, const std::string& motion, double duration,
                                     const std::string& extra = "") {
  const auto dir = testing::process_dir("braking");
  // The speed table of the quasi-static cases: 2 m/s for 1 s, then braking at −0.2 m/s² to a
  // stop at t = 11 s.
  testing::write_text(dir / "brake.csv", "t_s,speed_m_per_s\n0,2\n1,2\n11,0\n");
  namespace toml = testing::toml_text;
  return testing::write_text(
      dir / (name + ".toml"),
      toml::name(name) + toml::bridge("[40.0]", 20) + toml::kJiaoxinSection + "[bridge.damping]\nratio = 0.02\n" +
          toml::kOneMonorailCar + motion + "\n" + toml::solver("newmark") +
          fmt::format("[output]\nrate = 200.0\nduration = {}\nbridge_forces = true\n{}\n", duration, extra));
}

constexpr const char* kBrakingTable = R"([vehicle.motion]
kind = "table"
table = "brake.csv"
start_station = 20.0)";

/// The run's state at time t_probe, through the run's observer.
struct Probed {
  RunResult result;
  Vector u;
};

Probed run_probing(const Simulation& simulation, double t_probe) {
  Probed probed;
  probed.result = simulation.run([&](double t, const Vector& u, const Vector&, const Vector&) {
    if (std::abs(t - t_probe) < 1e-9) probed.u = u;
  });
  return probed;
}

double at(const History& h, const std::string& column, double t) {
  const std::size_t j = h.column(column);
  for (const auto& row : h.rows)
    if (std::abs(row[0] - t) < 1e-9) return row[j];
  throw std::out_of_range(fmt::format("no row at t = {}", t));
}

// Braking slowly (−0.2 m/s², from 2 m/s) with the car on the span: 7 s after the onset the
// transients have decayed (the suspension's modes are damped by 20–35 % of critical), and
// the bearings carry the car's inertia: their longitudinal reactions sum to M·a. Their only
// other load is the girder's own axial inertia, nil at these rates; the tolerance is 0.5 %.
// On every bridge model: the reduced bridge's forces by mode acceleration.
class BrakingOnEveryModel : public ::testing::TestWithParam<std::string> {};

TEST_P(BrakingOnEveryModel, BearingsCarryTheTrainsInertia) {
  const Simulation simulation(load_scenario(write_scenario("bearings", kBrakingTable, 12.0),
                                            {parse_override(fmt::format("bridge.reduction=\"{}\"", GetParam()))}));
  ASSERT_EQ(simulation.system().reduced() != nullptr, GetParam() == "modal");
  const RunResult r = simulation.run();
  const MonorailCarParameters car = monorail_cars(simulation.scenario().vehicle).front();
  const double t = 8.0, a = -0.2;
  ASSERT_DOUBLE_EQ(at(r.history, "train.a", t), a);
  const double reactions = at(r.history, "span1.bearing_start.fx", t) + at(r.history, "span1.bearing_end.fx", t);
  EXPECT_NEAR(reactions / (car.total_mass() * a), 1.0, 0.005) << reactions;
  EXPECT_EQ(at(r.history, "span1.bearing_end.fx", t), 0.0);  // the expansion bearing
  // The running tyres' sum is the car's m·a exactly: the model's share, reported.
  EXPECT_NEAR(at(r.history, "car1.running_fx", t), car.total_mass() * a, 1e-9 * car.total_mass());
  // Coasting before the onset, standing after the stop: no longitudinal force.
  EXPECT_EQ(at(r.history, "car1.running_fx", 0.5), 0.0);
  EXPECT_EQ(at(r.history, "car1.running_fx", 11.5), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Braking, BrakingOnEveryModel, ::testing::Values("none", "modal"),
                         [](const auto& info) { return info.param == "modal" ? "reduced" : "fe"; });

// On a rigid track, the car body's pitch under braking is static once the onset's transient
// has decayed: its d'Alembert force M_c·a at the centre of gravity, held at the traction
// height, pitches it by M_p = M_c·a·(h_t − h_cg) against the air springs (4 k_v l² over the
// bogie half-distance l) and the running tyres under the bogies (the bogies bounce ±M_p/(2l)
// over 4 k_r each: a further M_p/(8 k_r l²)).
TEST(Braking, CarBodyPitchesAsItsSuspensionAllows) {
  const Simulation simulation(load_scenario(write_scenario("pitch", kBrakingTable, 12.0), {parse_override("bridge.rigid=true")}));
  const MonorailCarParameters p = monorail_cars(simulation.scenario().vehicle).front();
  const double a = -0.2, l = p.bogie_half_distance;
  const double moment = p.body_mass() * a * (p.traction_height - p.body_cg_height);
  const double expected =
      moment * (1 / (4 * p.air_vertical_stiffness * l * l) + 1 / (8 * p.running_stiffness * l * l));
  const Index pitch = simulation.system().vehicle_begin() + monorail_body_dof(0, kPitch);
  const Probed before = run_probing(simulation, 0.5);
  EXPECT_EQ(before.u[pitch], 0.0);  // coasting on a straight, smooth, rigid track: no pitch at all
  const Probed braking = run_probing(simulation, 8.0);
  EXPECT_GT(expected, 0.0);  // braking (a < 0) dives the nose: +pitch about +y (left)
  EXPECT_NEAR(braking.u[pitch] / expected, 1.0, 0.005) << braking.u[pitch] << " rad against " << expected;
  EXPECT_EQ(at(braking.result.history, "car1.pitch", 8.0), braking.u[pitch]);  // the history's column
}

// The work the longitudinal forces do on the train, ∫ Σ F_x·v dt over the history's rows
// (trapezoids), equals its kinetic energy's change ½M(v₁² − v₀²). The force jumps at the
// onset and at the stop, which the trapezoids smear over one output interval Δt each: the
// tolerance is Δt·M|a|·v₀ over |ΔE|.
TEST(Braking, LongitudinalWorkBalancesKineticEnergy) {
  const Simulation simulation(load_scenario(write_scenario("energy", kBrakingTable, 12.0), {}));
  const RunResult r = simulation.run();
  const History& h = r.history;
  const double mass = monorail_cars(simulation.scenario().vehicle).front().total_mass();
  const std::size_t v = h.column("train.v"), s = h.column("train.s"), fx = h.column("car1.running_fx");
  double work = 0.0, travelled = 0.0;
  for (std::size_t i = 1; i < h.rows.size(); ++i) {
    const double dt = h.rows[i][0] - h.rows[i - 1][0];
    work += dt / 2 * (h.rows[i][fx] * h.rows[i][v] + h.rows[i - 1][fx] * h.rows[i - 1][v]);
    travelled += dt / 2 * (h.rows[i][v] + h.rows[i - 1][v]);
  }
  const double v0 = h.rows.front()[v], v1 = h.rows.back()[v];
  const double change = 0.5 * mass * (v1 * v1 - v0 * v0);
  ASSERT_LT(change, 0.0);
  const double dt = 1.0 / simulation.scenario().output.rate;
  EXPECT_NEAR(work / change, 1.0, dt * mass * 0.2 * v0 / std::abs(change)) << work << " J against " << change;
  // The stations are the speed's integral (piecewise linear: trapezoids are exact).
  EXPECT_NEAR(travelled, h.rows.back()[s] - h.rows.front()[s], 1e-9);
}

// A [vehicle.motion] of kind "constant" is vehicle.speed: on a curved, canted span with
// irregularity, every common column is the same to the bit.
TEST(Braking, CoastingIsTheConstantSpeedRun) {
  const std::string curve = R"([alignment]
radius = 150.0
superelevation = 0.12
[irregularity]
vertical = "irregularity-2"
lateral = "irregularity-2"
seed = 3)";
  const RunResult constant =
      Simulation(load_scenario(write_scenario("speed", "speed_kmh = 40.0", 3.0, curve), {})).run();
  const RunResult coasting = Simulation(load_scenario(
      write_scenario("coasting", "[vehicle.motion]\nkind = \"constant\"\nspeed_kmh = 40.0", 3.0, curve), {})).run();
  ASSERT_EQ(constant.history.rows.size(), coasting.history.rows.size());
  int compared = 0;
  for (std::size_t j = 0; j < constant.history.columns.size(); ++j) {
    const std::size_t k = coasting.history.column(constant.history.columns[j]);
    for (std::size_t i = 0; i < constant.history.rows.size(); ++i)
      ASSERT_EQ(constant.history.rows[i][j], coasting.history.rows[i][k]) << constant.history.columns[j] << " row " << i;
    ++compared;
  }
  EXPECT_GT(compared, 25);  // t, the probes, the tyre sums and the bridge forces
  EXPECT_EQ(constant.tyres.rows, coasting.tyres.rows);
}

}  // namespace
}  // namespace monovbi
