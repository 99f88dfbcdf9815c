// Sensors on the girder ([[output.points]] with an offset and a direction): the section's
// rotation times the lever arm is in every reading, against closed forms, and the
// directions follow docs/output.md on a canted curve.

#include <cmath>

#include <gtest/gtest.h>

#include "app/output/output.hpp"
#include "model/vehicle/monorail.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

/// Yang & Yau's straight 25 m span (the default 0.85 m × 1.5 m outline) with sensors at
/// mid-span, which is a node of its 20 elements.
Simulation straight_span_with_sensors() {
  std::vector<Override> overrides{parse_override(
      "output.points=[{name = \"top\", span = 1, at = 0.5, z = 0.75, direction = \"section_lateral\"}, "
      "{name = \"side\", span = 1, at = 0.5, y = 0.425, direction = \"section_normal\"}, "
      "{name = \"corner\", span = 1, at = 0.5, y = -0.425, z = 0.75, direction = \"tangent\"}]")};
  return Simulation(load_scenario(testing::scenario_path("yang-yau.toml"), overrides));
}

/// u with `value` on every free girder DOF of one kind (0..5 = ux … θz), 0 elsewhere.
Vector girder_field(const Simulation& simulation, int dof, double value) {
  const Bridge& bridge = simulation.system().bridge();
  Vector x = Vector::Zero(simulation.system().size());
  for (Index i = 0; i < bridge.unknowns(); ++i)
    if (bridge.nodal_dof(i) == dof && !bridge.is_substructure(i)) x[i] = value;
  return x;
}

double reading(const Simulation& simulation, const std::vector<double>& values, const std::string& column) {
  const std::vector<std::string> columns = simulation.probe_columns();
  const auto it = std::find(columns.begin(), columns.end(), column);
  if (it == columns.end()) throw std::out_of_range("no column " + column);
  return values[static_cast<std::size_t>(it - columns.begin())];
}

// Pure twist θx of a straight span: the top face (z = 0.75 m) moves laterally by −z·θx
// (θ × r, r = (0, 0, z)), its velocity and acceleration by −z·θ̇x and −z·θ̈x; the side face
// (y = 0.425 m) moves vertically by y·θx. The level lateral and the section's lateral are one
// direction on a level, straight span.
TEST(Sensors, PureTwistOfAStraightSpanReadsTheLeverArm) {
  const Simulation simulation = straight_span_with_sensors();
  const double theta = 2e-4, rate = 3e-3, acceleration = 0.05;  // rad, rad/s, rad/s²
  const std::vector<double> values = simulation.read_probes(
      girder_field(simulation, 3, theta), girder_field(simulation, 3, rate), girder_field(simulation, 3, acceleration));
  const double z = 0.75, y = 0.425, tol = 1e-15;
  EXPECT_NEAR(reading(simulation, values, "top.u"), -z * theta, tol);
  EXPECT_NEAR(reading(simulation, values, "top.v"), -z * rate, tol);
  EXPECT_NEAR(reading(simulation, values, "top.a"), -z * acceleration, 1e-14);
  EXPECT_NEAR(reading(simulation, values, "top.uy"), -z * theta, tol);
  EXPECT_NEAR(reading(simulation, values, "top.ay"), -z * acceleration, 1e-14);
  EXPECT_NEAR(reading(simulation, values, "top.uz"), 0.0, tol);
  EXPECT_NEAR(reading(simulation, values, "side.u"), y * theta, tol);
  EXPECT_NEAR(reading(simulation, values, "side.uz"), y * theta, tol);
  EXPECT_NEAR(reading(simulation, values, "side.uy"), 0.0, tol);
  EXPECT_NEAR(reading(simulation, values, "corner.u"), 0.0, tol);  // twist moves no point along the axis
  // The centroid reading of a mid-span output is unchanged by the twist.
  EXPECT_NEAR(reading(simulation, values, "span1.mid.uy"), 0.0, tol);
}

// Bending rotations at a node move an offset point along the axis: (θ × r)ₓ = θy·z − θz·y.
TEST(Sensors, BendingRotationsMoveAnOffsetPointAlongTheAxis) {
  const Simulation simulation = straight_span_with_sensors();
  const double theta_y = 1e-4, theta_z = -3e-4, y = -0.425, z = 0.75;
  const Vector u = girder_field(simulation, 4, theta_y) + girder_field(simulation, 5, theta_z);
  const Vector zero = Vector::Zero(simulation.system().size());
  const std::vector<double> values = simulation.read_probes(u, zero, zero);
  EXPECT_NEAR(reading(simulation, values, "corner.u"), theta_y * z - theta_z * y, 1e-15);
  // A pure axial displacement is read by the tangent sensor alone.
  const std::vector<double> axial = simulation.read_probes(girder_field(simulation, 0, 1e-3), zero, zero);
  EXPECT_NEAR(reading(simulation, axial, "corner.u"), 1e-3, 1e-15);
  EXPECT_NEAR(reading(simulation, axial, "top.u"), 0.0, 1e-15);
}

// On the default canted curve (R = 150 m, 12 % superelevation, right-hand: +y outside, the
// outside raised by the cant angle φ = atan 0.12): the global vertical has section
// components (sin φ, cos φ), the level lateral (cos φ, −sin φ) (docs/output.md).
TEST(Sensors, DirectionsOnACantedCurveFollowTheConventions) {
  const Scenario scenario = load_scenario(testing::scenario_path("jiaoxin.toml"));
  const Bridge bridge(scenario.bridge);
  const double phi = std::atan(0.12);
  // In the track's frame at the station (canted by the 12 % superelevation), not the chord's.
  const double tol = 1e-14;
  for (double s : {3.3, 10.0, 31.7}) {
    const SectionPoint up = sensor_reading(bridge, s, SensorDirection::vertical);
    const SectionPoint level = sensor_reading(bridge, s, SensorDirection::lateral);
    EXPECT_NEAR(up.direction_y, std::sin(phi), tol) << s;
    EXPECT_NEAR(up.direction_z, std::cos(phi), tol) << s;
    EXPECT_NEAR(level.direction_y, std::cos(phi), tol) << s;
    EXPECT_NEAR(level.direction_z, -std::sin(phi), tol) << s;
    for (SensorDirection own : {SensorDirection::section_lateral, SensorDirection::section_normal,
                                SensorDirection::tangent}) {
      const SectionPoint d = sensor_reading(bridge, s, own);
      EXPECT_DOUBLE_EQ(d.direction_x * d.direction_x + d.direction_y * d.direction_y + d.direction_z * d.direction_z, 1.0);
    }
  }
}

// Through a run: a sensor's velocity column is the derivative of its displacement column
// (central differences at the 1 kHz output, good to (ωΔt)²/6 for the span's 5 Hz mode).
TEST(Sensors, VelocityColumnIsTheDerivativeOfTheDisplacement) {
  const RunResult run = testing::run_scenario(
      "yang-yau.toml", {"output.points=[{name = \"soffit\", span = 1, at = 0.4, z = -0.75, direction = \"vertical\"}]"});
  const std::vector<double> t = testing::column_until(run.history, "t", 1e9);
  const std::vector<double> u = testing::column_until(run.history, "soffit.u", 1e9);
  const std::vector<double> v = testing::column_until(run.history, "soffit.v", 1e9);
  const double peak = testing::max_abs(v);
  ASSERT_GT(peak, 0.0);
  for (std::size_t i = 1; i + 1 < t.size(); ++i)
    EXPECT_NEAR((u[i + 1] - u[i - 1]) / (t[i + 1] - t[i - 1]), v[i], 0.02 * peak) << "t = " << t[i];
  // The sensor along the global vertical is the point's own .uz column.
  EXPECT_EQ(u, testing::column_until(run.history, "soffit.uz", 1e9));
}

/// The unknown named `name` (Bridge::unknown_name), e.g. "pier1 node 5 rx".
Index unknown_named(const Bridge& bridge, const std::string& name) {
  for (Index i = 0; i < bridge.unknowns(); ++i)
    if (bridge.unknown_name(i) == name) return i;
  throw std::out_of_range("no unknown " + name);
}

// A sensor on the substructure moves with its node, u + θ × r, in the pier's level frame
// (x along the track, y level, z up): a twist θx of the pier top about the track's direction
// moves a point 0.6 m above it laterally by −0.6·θx and one 1 m outward vertically by +1·θx.
TEST(Sensors, SupportPointsReadTheirNodesMotionWithTheLeverArm) {
  std::vector<Override> overrides{
      parse_override("bridge.reduction=\"none\""),
      parse_override("output.support_points=[{name = \"above\", pier = 1, z = 0.6, direction = \"lateral\"}, "
                     "{name = \"outward\", pier = 1, y = 1.0, direction = \"vertical\"}, "
                     "{name = \"cap\", pier = 2, location = \"cap_end_inside\", direction = \"tangent\"}]")};
  const Simulation simulation(load_scenario(testing::scenario_path("jiaoxin.toml"), overrides));
  const Bridge& bridge = simulation.system().bridge();
  const double theta = 1e-4;
  Vector u = Vector::Zero(simulation.system().size());
  u[unknown_named(bridge, "pier1 node 5 rx")] = theta;  // the top of a 5-element column
  const Vector zero = Vector::Zero(u.size());
  std::vector<double> values = simulation.read_probes(u, zero, u);
  EXPECT_NEAR(reading(simulation, values, "above.u"), -0.6 * theta, 1e-18);
  EXPECT_NEAR(reading(simulation, values, "above.a"), -0.6 * theta, 1e-18);
  EXPECT_NEAR(reading(simulation, values, "above.uz"), 0.0, 1e-18);
  EXPECT_NEAR(reading(simulation, values, "outward.u"), 1.0 * theta, 1e-18);
  EXPECT_NEAR(reading(simulation, values, "cap.u"), 0.0, 1e-18);
  // The inside cap end (−y) of pier 2 is its own node: its axial (x) translation.
  u.setZero();
  u[unknown_named(bridge, "pier2 node 7 ux")] = 2e-3;  // column nodes 0–5, the outside end 6, the inside 7
  values = simulation.read_probes(u, zero, zero);
  EXPECT_NEAR(reading(simulation, values, "cap.u"), 2e-3, 1e-18);
  EXPECT_NEAR(reading(simulation, values, "above.u"), 0.0, 1e-18);
}

// A point of a car body moves rigidly with it: on the body's five DOFs (lateral, vertical,
// roll, pitch, yaw at the centre of gravity, 2.1 m above the running surface) a seat at
// (x, y, z) reads vertical uz + φ·y − θ·x and lateral uy − φ·(z − 2.1) + ψ·x.
TEST(Sensors, CarBodyPointsMoveRigidlyWithTheBody) {
  std::vector<Override> overrides{
      parse_override("output.car_points=[{name = \"seat\", car = 2, x = -6.0, y = 1.2, z = 1.6}]")};
  const Simulation simulation(load_scenario(testing::scenario_path("jiaoxin.toml"), overrides));
  const Index body = simulation.system().vehicle_begin() + monorail_body_dof(1, 0);
  const double uy = 1e-3, uz = -2e-3, roll = 4e-4, pitch = -3e-4, yaw = 2e-4;
  Vector a = Vector::Zero(simulation.system().size());
  a.segment<5>(body) << uy, uz, roll, pitch, yaw;
  const Vector zero = Vector::Zero(a.size());
  const std::vector<double> values = simulation.read_probes(zero, zero, a);
  const double x = -6.0, y = 1.2, height = 1.6 - 2.1;
  EXPECT_NEAR(reading(simulation, values, "car2.seat.az"), uz + roll * y - pitch * x, 1e-15);
  EXPECT_NEAR(reading(simulation, values, "car2.seat.ay"), uy - roll * height + yaw * x, 1e-15);
  EXPECT_EQ(reading(simulation, values, "car1.az"), 0.0);  // another car
}

// The summary gives each body point's acceleration maxima beside its body's.
TEST(Sensors, CarPointMaximaAreInTheSummary) {
  std::vector<Override> overrides{parse_override("vehicle.cars=1"), parse_override("output.duration=0.3"),
                                  parse_override("output.car_points=[{name = \"seat\", car = 1, x = 5.0, z = 1.6}]")};
  const Simulation simulation(load_scenario(testing::scenario_path("jiaoxin.toml"), overrides));
  const RunResult run = simulation.run();
  const nlohmann::ordered_json summary = make_summary(simulation, run);
  ASSERT_TRUE(summary["vehicles"].contains("car1.seat"));
  EXPECT_EQ(summary["vehicles"]["car1.seat"]["az_max"].get<double>(), run.history.max_abs("car1.seat.az"));
  EXPECT_EQ(summary["vehicles"]["car1.floor2"]["ay_max"].get<double>(), run.history.max_abs("car1.floor2.ay"));
  // The seat reads the body's rigid motion, which the history's other columns of the same
  // body give independently: the CG (x = 0) and the floors above the bogies (floor1 at
  // x = +4.8 m, floor2 at −4.8 m, both y = 0, z = 1.13 m; the CG 2.1 m up). Vertically
  // az(x) = z̈ − θ̈·x is linear in x, so at the seat (x = 5, y = 0)
  //   az = car1.az + (floor1.az − floor2.az)·5/9.6;
  // laterally ay = ÿ − φ̈·(z − 2.1) + ψ̈·x, with ψ̈ = (floor1.ay − floor2.ay)/9.6 and
  // φ̈ = −((floor1.ay + floor2.ay)/2 − car1.ay)/(1.13 − 2.1), so at z = 1.6
  //   ay = car1.ay − φ̈·(1.6 − 2.1) + 5·ψ̈.
  // Both are identities of one state's linear readings: round-off, 1e-9 of the column's peak.
  const double half = 4.8, x = 5.0, floor_z = 1.13 - 2.1, seat_z = 1.6 - 2.1;
  const History& h = run.history;
  const std::size_t cg_z = h.column("car1.az"), f1_z = h.column("car1.floor1.az"), f2_z = h.column("car1.floor2.az"),
                    seat_az = h.column("car1.seat.az"), cg_y = h.column("car1.ay"), f1_y = h.column("car1.floor1.ay"),
                    f2_y = h.column("car1.floor2.ay"), seat_ay = h.column("car1.seat.ay");
  const double peak_z = h.max_abs("car1.seat.az"), peak_y = h.max_abs("car1.seat.ay");
  ASSERT_GT(peak_z, 1e-3) << "the irregular track shakes the body";
  ASSERT_GT(peak_y, 1e-4);
  for (const auto& row : h.rows) {
    const double az = row[cg_z] + (row[f1_z] - row[f2_z]) * x / (2 * half);
    const double yaw = (row[f1_y] - row[f2_y]) / (2 * half);
    const double roll = -(0.5 * (row[f1_y] + row[f2_y]) - row[cg_y]) / floor_z;
    const double ay = row[cg_y] - roll * seat_z + yaw * x;
    EXPECT_NEAR(row[seat_az], az, 1e-9 * peak_z) << "t = " << row[0];
    EXPECT_NEAR(row[seat_ay], ay, 1e-9 * peak_y) << "t = " << row[0];
  }
}

}  // namespace
}  // namespace monovbi
