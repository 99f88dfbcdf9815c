// The bridge's forces hold static equilibrium on every bridge model: the reduced bridge (the
// shipped default, forces by the mode-acceleration method) and the finite-element bridge, for
// a train and a single mass standing anywhere on the curved Jiao-Xin viaduct and on a
// straight one — near the joints and over the bearings as well as at mid-span — and the
// mid-span section of a simply supported span carries the closed-form moment.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "model/vehicle/monorail.hpp"
#include "model/vehicle/vehicle.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/temp_files.hpp"

namespace monovbi {
namespace {

/// scenarios/jiaoxin.toml with its [vehicle] table replaced by `vehicle` (TOML; kept when
/// empty) and `extra` appended, in a file of its own; the shipped file itself when both are empty.
std::string jiaoxin_with(const std::string& vehicle, const std::string& extra = "") {
  const std::string shipped = testing::scenario_path("jiaoxin.toml");
  if (vehicle.empty() && extra.empty()) return shipped;
  std::ifstream in(shipped);
  std::ostringstream out;
  bool in_vehicle = false;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("["))
      in_vehicle = !vehicle.empty() && (line.starts_with("[vehicle]") || line.starts_with("[vehicle."));
    if (in_vehicle && line.starts_with("[vehicle]")) out << vehicle << "\n";
    if (!in_vehicle) out << line << "\n";
  }
  out << extra << "\n";
  // A name of its own per content as well: two of this process's runs may want different texts.
  const std::string name = fmt::format("jiaoxin-{:016x}.toml", std::hash<std::string>{}(out.str()));
  return testing::write_temp_file("force_recovery", name, out.str()).string();
}

/// A single sprung mass (Yang & Yau's car) on the shipped viaduct, instead of the train.
const std::string kMass = R"([vehicle]
type = "sprung_mass"
speed_kmh = 50.0
mass = 5750.0
stiffness = 1.595e6
damping = 0.0)";

Simulation jiaoxin_viaduct(const std::vector<std::string>& sets, const std::string& vehicle = "", const std::string& extra = "") {
  std::vector<Override> overrides{parse_override("output.bridge_forces=true")};
  for (const auto& set : sets) overrides.push_back(parse_override(set));
  return Simulation(load_scenario(jiaoxin_with(vehicle, extra), overrides));
}

/// A section of span 2 at a quarter, reporting its moments only.
const std::string kQuarterSection = R"([[output.sections]]
name = "quarter"
span = 2
at = 0.25
components = ["T", "My", "Mz"])";

const std::vector<std::string> kStraight{"alignment.radius=1e12", "alignment.superelevation=0.0"};

struct Case {
  std::string name;
  std::vector<std::string> sets;
  std::string vehicle;  // TOML; empty: the shipped train
};

void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

std::vector<Case> cases() {
  std::vector<Case> all;
  for (const char* model : {"modal", "none"})
    for (bool train : {true, false})
      for (bool straight : {false, true}) {
        Case c{fmt::format("{}_{}_{}", train ? "train" : "mass", straight ? "straight" : "curved",
                           std::string(model) == "modal" ? "reduced" : "fe"),
               {fmt::format("bridge.reduction=\"{}\"", model)}};
        if (!train) c.vehicle = kMass, c.sets.insert(c.sets.end(), {"irregularity.vertical=\"none\"", "irregularity.lateral=\"none\""});
        if (straight) c.sets.insert(c.sets.end(), kStraight.begin(), kStraight.end());
        all.push_back(c);
      }
  return all;
}

/// Σ of the columns ending in `component` whose name starts with `prefix`.
double sum_of_columns(const std::vector<std::string>& columns, const std::vector<double>& values, const std::string& prefix,
              const std::string& component) {
  double sum = 0.0;
  for (std::size_t k = 0; k < values.size(); ++k)
    if (columns[k].starts_with(prefix) && columns[k].ends_with(component)) sum += values[k];
  return sum;
}

double value_of(const std::vector<std::string>& columns, const std::vector<double>& values, const std::string& name) {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return values[k];
  throw std::out_of_range(name);
}

/// The vehicle's weight (N).
double vehicle_weight(const Scenario& scenario) {
  if (scenario.vehicle.type != VehicleType::monorail) return kGravity * scenario.vehicle.mass;
  double weight = 0.0;
  for (const MonorailCarParameters& car : monorail_cars(scenario.vehicle)) weight += kGravity * car.total_mass();
  return weight;
}

/// The equilibrium errors over a sweep of stations: the largest of |Σ bearing fz − girders −
/// tyres| and |foundations − girders − piers − tyres| (N), with the state it was found in.
struct Balance {
  double worst_bearings = 0.0, worst_foundations = 0.0;
  double at_station = 0.0;
  int states = 0;
};

Balance sweep_statics(const Simulation& simulation) {
  const Scenario& scenario = simulation.scenario();
  const CoupledSystem& system = simulation.system();
  const Bridge& bridge = system.bridge();
  const BridgeForces& forces = *simulation.bridge_forces();
  const double speed = system.vehicle().motion.speed(0.0), train = system.vehicle().length();
  const double girders = kGravity * scenario.bridge.section.mass_per_length * bridge.length();
  const PierSpec& pier = scenario.bridge.supports.pier;
  const double piers = kGravity * static_cast<double>(scenario.bridge.spans.size() - 1) *
                       (pier.section.mass_per_length * pier.height + pier.cap_section.mass_per_length * pier.cap_length);
  // The head every 0.4 m (a step incommensurate with the 1 m elements, so that the tyres take
  // many positions within the elements at the joints), and the head over every bearing.
  std::vector<double> stations;
  for (double x = 0.0; x <= bridge.length() + train; x += 0.4) stations.push_back(x);
  for (int span = 0; span <= bridge.span_count(); ++span) stations.push_back(bridge.span_start(span));
  Balance balance;
  std::vector<GirderLoad> loads;
  const std::string last_bearing = fmt::format("span{}.bearing_end.fz", bridge.span_count());
  for (double x : stations) {
    const double t = x / speed;
    const Vector u = simulation.static_state(t), zero = Vector::Zero(u.size());
    std::vector<double> values;
    forces.read(system, t, u, zero, zero, values);
    system.girder_loads(t, u, zero, loads);
    Vector f = Vector::Zero(bridge.full_dofs());
    for (const GirderLoad& load : loads) bridge.add_nodal_load(load.station, load.point, load.along, load.turning, f);
    const double tyres = -bridge.resultant(f).z();
    const double bearings = sum_of_columns(forces.columns(), values, "span", ".fz") - girders - tyres;
    const double foundations = sum_of_columns(forces.columns(), values, "pier", ".fz") +
                               value_of(forces.columns(), values, "span1.bearing_start.fz") +
                               value_of(forces.columns(), values, last_bearing) - girders - piers - tyres;
    if (std::abs(bearings) > std::abs(balance.worst_bearings)) balance.worst_bearings = bearings, balance.at_station = x;
    balance.worst_foundations = std::max(balance.worst_foundations, std::abs(foundations));
    ++balance.states;
  }
  return balance;
}

class StaticEquilibrium : public ::testing::TestWithParam<Case> {};

// At rest, every state is a static equilibrium: the bearings carry the girders and what the
// tyres put on them, and the foundations (the abutments' bearings and the pier bases) the
// piers too, wherever the vehicle stands — to 1e-6 of its weight (the mode-acceleration
// state solves the full stiffness; round-off is ~1e-10 of the bridge's load).
TEST_P(StaticEquilibrium, BearingsAndFoundationsCarryTheLoadsEverywhere) {
  const Simulation simulation = jiaoxin_viaduct(GetParam().sets, GetParam().vehicle);
  const double weight = vehicle_weight(simulation.scenario());
  const Balance balance = sweep_statics(simulation);
  EXPECT_GT(balance.states, 150);
  EXPECT_LT(std::abs(balance.worst_bearings), 1e-6 * weight)
      << "head at " << balance.at_station << " m, of a weight of " << weight << " N";
  EXPECT_LT(balance.worst_foundations, 1e-6 * weight);
}

INSTANTIATE_TEST_SUITE_P(EveryModel, StaticEquilibrium, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// The check above is not vacuous: on the reduced bridge the kept modes' own displacements
// (the mode-displacement reading) miss a bogie's load near a joint by a large share of it.
TEST(StaticEquilibrium, ModeDisplacementReadingBreaksItNearTheJoints) {
  const Simulation simulation = jiaoxin_viaduct({"output.recovery=\"mode-displacement\""});
  ASSERT_NE(simulation.system().reduced(), nullptr);
  const Balance balance = sweep_statics(simulation);
  EXPECT_GT(std::abs(balance.worst_bearings), 0.01 * vehicle_weight(simulation.scenario()));
}

/// The mass standing at mid-span of span 2 of the straight viaduct: the forces' columns, the
/// load it puts on the girder (N, downward positive).
struct MidSpan {
  std::vector<std::string> columns;
  std::vector<double> values, self_weight;
  double load = 0.0;
};

MidSpan mass_at_mid_span(const std::string& model) {
  std::vector<std::string> sets{fmt::format("bridge.reduction=\"{}\"", model)};
  sets.insert(sets.end(), kStraight.begin(), kStraight.end());
  const Simulation simulation = jiaoxin_viaduct(sets, kMass, kQuarterSection);
  const CoupledSystem& system = simulation.system();
  const Bridge& bridge = system.bridge();
  const double t = 0.5 * (bridge.span_start(1) + bridge.span_start(2)) / system.vehicle().motion.speed(0.0);
  const Vector u = simulation.static_state(t), zero = Vector::Zero(u.size());
  MidSpan result;
  simulation.bridge_forces()->read(system, t, u, zero, zero, result.values);
  result.columns = simulation.bridge_forces()->columns();
  result.self_weight = simulation.bridge_forces()->self_weight();
  std::vector<GirderLoad> loads;
  system.girder_loads(t, u, zero, loads);
  Vector f = Vector::Zero(bridge.full_dofs());
  for (const GirderLoad& load : loads) bridge.add_nodal_load(load.station, load.point, load.along, load.turning, f);
  result.load = -bridge.resultant(f).z();
  return result;
}

class MidSpanLoad : public ::testing::TestWithParam<std::string> {};

// A simply supported span (a fixed and an expansion bearing) is statically determinate: a
// mass at its middle goes half to each bearing, whatever the model's stiffness.
TEST_P(MidSpanLoad, SplitsEquallyBetweenItsSpansBearings) {
  const MidSpan m = mass_at_mid_span(GetParam());
  ASSERT_NEAR(m.load, 5750.0 * kGravity, 1e-6 * m.load);
  for (const char* end : {"span2.bearing_start.fz", "span2.bearing_end.fz"}) {
    const double train_share = value_of(m.columns, m.values, end) - value_of(m.columns, m.self_weight, end);
    EXPECT_NEAR(train_share, 0.5 * m.load, 1e-6 * m.load) << end;
  }
  // The neighbouring spans carry nothing of it.
  for (const char* end : {"span1.bearing_end.fz", "span3.bearing_start.fz"})
    EXPECT_NEAR(value_of(m.columns, m.values, end), value_of(m.columns, m.self_weight, end), 1e-6 * m.load) << end;
}

// The mid-span bending moment: P·L/4 under the mass plus w·L²/8 under the girder's weight,
// sagging (M_y < 0). The frame element is exact under nodal and point loads, and the lumped
// weight gives the uniform load's moment exactly at the nodes, so the bound is round-off.
TEST_P(MidSpanLoad, MomentIsTheClosedForm) {
  const MidSpan m = mass_at_mid_span(GetParam());
  const Scenario scenario = load_scenario(testing::scenario_path("jiaoxin.toml"), {});
  const double L = scenario.bridge.spans[1], w = kGravity * scenario.bridge.section.mass_per_length;
  const double expected = m.load * L / 4 + w * L * L / 8;
  EXPECT_NEAR(-value_of(m.columns, m.values, "span2.mid.My"), expected, 1e-9 * expected);
  EXPECT_NEAR(-value_of(m.columns, m.self_weight, "span2.mid.My"), w * L * L / 8, 1e-9 * expected);
  // The section just ahead of the load (and of the mid-span node's lumped weight): the girder
  // ahead, held up by the end bearing, holds the part behind up by P/2, and by half a node's
  // weight w·h/2 of its own.
  const double h = L / scenario.bridge.elements_per_span;
  EXPECT_NEAR(value_of(m.columns, m.values, "span2.mid.Vz") - value_of(m.columns, m.self_weight, "span2.mid.Vz"),
              0.5 * m.load, 1e-6 * m.load);
  EXPECT_NEAR(value_of(m.columns, m.self_weight, "span2.mid.Vz"), 0.5 * w * h, 1e-6 * m.load);
  // At a quarter span ([[output.sections]], its moments only): the mass's P·L/8 and the
  // weight's w·(L/4)(3L/4)/2, exact at that node too.
  const double quarter = m.load * L / 8 + w * 3 * L * L / 32;
  EXPECT_NEAR(-value_of(m.columns, m.values, "quarter.My"), quarter, 1e-9 * quarter);
  EXPECT_THROW(value_of(m.columns, m.values, "quarter.Vz"), std::out_of_range);  // not asked for
  // No axial force, torque or lateral bending under a centred vertical load on a straight span.
  for (const char* c : {"span2.mid.N", "span2.mid.T", "span2.mid.Mz", "span2.mid.Vy"})
    EXPECT_NEAR(value_of(m.columns, m.values, c), 0.0, 1e-6 * expected) << c;
}

INSTANTIATE_TEST_SUITE_P(EveryModel, MidSpanLoad, ::testing::Values("modal", "none"),
                         [](const auto& info) { return info.param == "modal" ? "reduced" : "fe"; });

}  // namespace
}  // namespace monovbi
