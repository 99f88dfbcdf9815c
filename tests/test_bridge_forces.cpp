// The forces bridge engineers design for: the bearings' reactions and the pier bases' forces
// and moments, and the dynamic amplification against the train crawling.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "app/output/output.hpp"
#include "model/vehicle/monorail.hpp"
#include "model/vehicle/vehicle.hpp"
#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

Simulation jiaoxin(const std::vector<std::string>& extra) {
  std::vector<Override> overrides;
  for (const char* set : {"output.bridge_forces=true", "bridge.damping.frequencies=[6.081, 2.802]"})
    overrides.push_back(parse_override(set));
  for (const auto& set : extra) overrides.push_back(parse_override(set));
  return Simulation(load_scenario(testing::scenario_path("jiaoxin.toml"), overrides));
}

/// The forces' columns in a static state at time t.
std::vector<double> forces_at(const Simulation& simulation, double t, const Vector& u) {
  const Vector zero = Vector::Zero(u.size());
  std::vector<double> values;
  simulation.bridge_forces()->read(simulation.system(), t, u, zero, zero, values);
  return values;
}

/// Σ of the columns ending in `component` whose name starts with `prefix` ("" for all).
double sum_of(const BridgeForces& forces, const std::vector<double>& values, const std::string& prefix,
              const std::string& component) {
  double sum = 0.0;
  for (std::size_t k = 0; k < values.size(); ++k)
    if (forces.columns()[k].starts_with(prefix) && forces.columns()[k].ends_with(component)) sum += values[k];
  return sum;
}

/// The value of the column `name` among the forces' columns.
double column_value(const BridgeForces& forces, const std::vector<double>& values, const std::string& name) {
  const auto& columns = forces.columns();
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) {
    ADD_FAILURE() << name << " is not among the bridge forces' columns";
    return std::nan("");
  }
  return values[static_cast<std::size_t>(it - columns.begin())];
}

// A train standing on the curved, canted viaduct (the finite-element bridge): the bearings
// carry the girders' weight and the tyres' loads, and the foundations (the abutments'
// bearings and the pier bases) the piers' weight too, to round-off. The tyres' loads add up
// to the train's weight, to within the chords' geometry: the girder's elements are chords
// of the curve, whose frames turn by up to hκ/2 from the track's, so the loads' vertical sum
// may differ from the weight by a few (hκ)² of it.
TEST(BridgeForces, StaticReactionsCarryTheTrainAndTheStructure) {
  const Simulation simulation = jiaoxin({"bridge.reduction=\"none\""});
  const Scenario& scenario = simulation.scenario();
  const Bridge& bridge = simulation.system().bridge();
  const BridgeForces& forces = *simulation.bridge_forces();
  const double length = bridge.length(), train = simulation.system().vehicle().length();
  ASSERT_LT(train, length);
  const double t = 0.5 * (length + train) / simulation.system().vehicle().motion.speed(0.0);  // the train mid-bridge
  const Vector u = simulation.static_state(t);
  const std::vector<double> values = forces_at(simulation, t, u);

  std::vector<CoupledSystem::GirderLoad> loads;
  simulation.system().girder_loads(t, u, Vector::Zero(u.size()), loads);
  Vector f = Vector::Zero(bridge.full_dofs());
  for (const auto& load : loads) bridge.add_nodal_load(load.station, load.point, load.along, load.turning, f);
  const double tyres = -bridge.resultant(f).z();  // the loads push down

  const double girders = kGravity * scenario.bridge.section.mass_per_length * length;
  const PierSpec& pier = scenario.bridge.supports.pier;
  const double piers = kGravity * static_cast<double>(scenario.bridge.spans.size() - 1) *
                       (pier.section.mass_per_length * pier.height + pier.cap_section.mass_per_length * pier.cap_length);
  EXPECT_NEAR(sum_of(forces, values, "span", ".fz"), tyres + girders, 1e-10 * (tyres + girders));
  // The abutments: span 1's start and span 3's end.
  const double foundations = sum_of(forces, values, "pier", ".fz") + column_value(forces, values, "span1.bearing_start.fz") +
                             column_value(forces, values, "span3.bearing_end.fz");
  EXPECT_NEAR(foundations, tyres + girders + piers, 1e-10 * (tyres + girders + piers));
  EXPECT_NEAR(sum_of(forces, forces.self_weight(), "span", ".fz"), girders, 1e-10 * girders);

  double train_weight = 0.0;
  for (const MonorailCarParameters& car : monorail_cars(scenario.vehicle)) train_weight += kGravity * car.total_mass();
  const double h = scenario.bridge.spans.front() / scenario.bridge.elements_per_span;
  double curvature = 0.0;
  for (double s = 0.0; s <= length; s += h) curvature = std::max(curvature, std::abs(bridge.alignment().at(s).curvature));
  ASSERT_GT(curvature, 0.0);
  EXPECT_NEAR(tyres, train_weight, 4 * std::pow(h * curvature, 2) * train_weight);
  EXPECT_NE(tyres, train_weight);  // the bound above is not vacuous: the chords do show
  // An expansion bearing slides: no longitudinal force.
  EXPECT_NEAR(column_value(forces, values, "span1.bearing_end.fx"), 0.0, 1e-9 * train_weight);
}

// On a straight, level viaduct the tyres' loads are the train's weight to round-off, and so
// the bearings carry exactly the train and the girders.
TEST(BridgeForces, StraightViaductBearingsCarryTheTrainExactly) {
  const Simulation simulation =
      jiaoxin({"bridge.reduction=\"none\"", "alignment.radius=1e12", "alignment.superelevation=0.0"});
  const Scenario& scenario = simulation.scenario();
  const double length = simulation.system().bridge().length(), train = simulation.system().vehicle().length();
  const double t = 0.5 * (length + train) / simulation.system().vehicle().motion.speed(0.0);
  const std::vector<double> values = forces_at(simulation, t, simulation.static_state(t));
  double train_weight = 0.0;
  for (const MonorailCarParameters& car : monorail_cars(scenario.vehicle)) train_weight += kGravity * car.total_mass();
  const double girders = kGravity * scenario.bridge.section.mass_per_length * length;
  EXPECT_NEAR(sum_of(*simulation.bridge_forces(), values, "span", ".fz"), train_weight + girders,
              1e-10 * (train_weight + girders));
}

// With the train still on the approach track, the bridge carries its weight alone.
TEST(BridgeForces, BeforeTheTrainArrivesOnlyTheWeight) {
  const Simulation simulation = jiaoxin({"vehicle.cars=1"});
  // t = 0 puts the leading tyre on span 1's first bearing: a little earlier.
  const double t = -0.5;
  const std::vector<double> values = forces_at(simulation, t, simulation.static_state(t));
  const BridgeForces& forces = *simulation.bridge_forces();
  const std::vector<double>& weight = forces.self_weight();
  ASSERT_EQ(values.size(), weight.size());
  const double scale = std::abs(column_value(forces, weight, "span1.bearing_start.fz"));  // a bearing's share
  for (std::size_t k = 0; k < values.size(); ++k) EXPECT_NEAR(values[k], weight[k], 1e-9 * scale) << forces.columns()[k];
}

// At 2 m/s the train's passage is quasi-static: a load crossing a span of first frequency f
// in L/v ≫ 1/f excites free vibration of relative size α = v/(2fL) = 0.0055 (f = 6.08 Hz,
// L = 30 m), so the run and the crawl agree on the mid-span deflection within 2α, peak and
// history alike, while at the scenario's 50 km/h the amplification is well above that.
TEST(BridgeForces, AmplificationIsOneAtCrawlSpeed) {
  const Simulation simulation = jiaoxin({"vehicle.cars=1", "vehicle.speed_kmh=7.2", "output.duration=25.0",
                                         "output.rate=50.0", "irregularity.vertical=\"none\"",
                                         "irregularity.lateral=\"none\""});
  const RunResult run = simulation.run(), crawl = simulation.crawl();
  const double alpha = 2.0 / (2 * 6.081 * 30.0);
  const nlohmann::ordered_json daf = amplification_summary(simulation, run, crawl);
  EXPECT_NEAR(daf["span1.mid.uz"]["factor"].get<double>(), 1.0, 2 * alpha);
  EXPECT_GT(daf["span1.mid.uz"]["crawl"].get<double>(), 1e-3);  // a car's deflection, not noise
  const auto a = testing::column_until(run.history, "span1.mid.uz", 1e9);
  const auto b = testing::column_until(crawl.history, "span1.mid.uz", 1e9);
  EXPECT_LT(testing::normalised_rms(a, b), 2 * alpha);
  // The crawl is at rest: no acceleration anywhere.
  EXPECT_EQ(testing::max_abs(testing::column_until(crawl.history, "span1.mid.az", 1e9)), 0.0);
}

}  // namespace
}  // namespace monovbi
