// Scenario files: every defect is reported in one line naming the file, the key and the
// value; overrides (--set) reach every key and are checked like the file.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <regex>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/scenario/scenario.hpp"
#include "tests/support/error_message.hpp"
#include "tests/support/scenario_text.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

// Yang & Yau's car on one span of their girder, named "t"; a leading newline, so that each key
// starts a line after a newline.
const std::string kValid =
    "\n" + testing::toml_text::name("t") + testing::toml_text::sprung_mass_on_a_span(10, "1.2e9");

class ScenarioFile : public ::testing::Test {
 protected:
  fs::path write(const std::string& text) {
    return testing::write_temp_file("scenario", std::to_string(counter_++) + ".toml", text);
  }
  void TearDown() override { fs::remove_all(testing::process_dir("scenario")); }
  /// kValid with `line` replaced: the first line starting with the same key.
  static std::string with(const std::string& key, const std::string& line) {
    const std::regex pattern("\n" + key + " = [^\n]*");
    return std::regex_replace(kValid, pattern, "\n" + line, std::regex_constants::format_first_only);
  }
  /// Expects a ScenarioError that names the file and contains every fragment.
  void expect_error(const std::string& text, const std::vector<std::string>& fragments,
                    const std::vector<Override>& overrides = {}) {
    const fs::path path = write(text);
    const std::string message = testing::error_message<ScenarioError>([&] { load_scenario(path, overrides); });
    ASSERT_FALSE(message.empty()) << "no error for " << fragments.front();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    testing::expect_one_line_with(message, fragments);
  }

 private:
  int counter_ = 0;
};

TEST_F(ScenarioFile, ValidFileReadsWithUnitsConverted) {
  const Scenario s = load_scenario(write(kValid));
  EXPECT_EQ(s.name, "t");
  EXPECT_DOUBLE_EQ(s.vehicle.speed, 100.0 / 3.6);
  EXPECT_EQ(s.bridge.elements_per_span, 10);
  EXPECT_DOUBLE_EQ(s.bridge.section.mass_per_length, 2303.0);
  EXPECT_EQ(s.solver.name, "newmark");
  EXPECT_DOUBLE_EQ(s.output.rate, 1000.0);
  EXPECT_FALSE(s.output.duration);
}

TEST_F(ScenarioFile, DensityGivesMassPerLengthUnlessOverridden) {
  const Scenario s = load_scenario(write(with("mass_per_length", "density = 2500.0")));
  EXPECT_DOUBLE_EQ(s.bridge.section.mass_per_length, 5000.0);
}

TEST_F(ScenarioFile, UnknownKeyIsNamed) { expect_error(kValid + "[output]\nrat = 5\n", {"output.rat", "5", "unknown key"}); }
// A typo of a required key is the user's error, not the key it stands in for: it is named,
// with its line and the key meant, before "missing" is said of anything.
TEST_F(ScenarioFile, TypoOfARequiredKeyIsNamedWithTheKeyMeant) {
  std::string text = kValid;
  text.replace(text.find("spans ="), 7, "spanz =");
  expect_error(text, {"bridge.spanz", "unknown key (did you mean bridge.spans?)"});
  std::string section = kValid;
  section.replace(section.find("I_vertical"), 10, "I_verticle");
  expect_error(section, {"bridge.section.I_verticle", "did you mean bridge.section.I_vertical?"});
}
// A typo of an optional key is found when the file has been read, with the nearest key read.
TEST_F(ScenarioFile, TypoOfAnOptionalKeyIsNamedWithTheNearestKey) {
  expect_error(kValid + "[output]\nrat = 5\n", {"output.rat = 5", "did you mean output.rate?"});
  const std::string text = kValid + "[output]\nrat = 5\n";
  const auto line = std::count(text.begin(), text.begin() + static_cast<long>(text.find("rat = 5")), '\n') + 1;
  expect_error(text, {fmt::format(":{}: output.rat", line)});
}
TEST_F(ScenarioFile, UnknownTableIsNamed) { expect_error(kValid + "[outptu]\nrate = 5\n", {"outptu.rate", "unknown key"}); }
TEST_F(ScenarioFile, WrongTypeIsNamed) { expect_error(with("mass", "mass = \"heavy\""), {"vehicle.mass", "\"heavy\"", "number"}); }
TEST_F(ScenarioFile, MissingKeyIsNamed) { expect_error(with("E", ""), {"bridge.section.E", "missing"}); }
TEST_F(ScenarioFile, NonPositiveSpanIsNamed) { expect_error(with("spans", "spans = [25.0, -3.0]"), {"bridge.spans", "-3", "positive"}); }
TEST_F(ScenarioFile, NonPositiveStiffnessIsNamed) { expect_error(with("stiffness", "stiffness = 0.0"), {"vehicle.stiffness", "0", "positive"}); }
TEST_F(ScenarioFile, NonPositiveMassIsNamed) { expect_error(with("mass", "mass = -5750.0"), {"vehicle.mass", "-5750", "positive"}); }
TEST_F(ScenarioFile, NaNIsNamed) { expect_error(with("E", "E = nan"), {"bridge.section.E", "nan", "finite"}); }
TEST_F(ScenarioFile, UnknownSolverIsNamed) {
  std::string text = kValid;
  text.replace(text.find("name = \"newmark\""), 16, "name = \"rk4\"");
  expect_error(text, {"solver.name", "\"rk4\"", "unknown solver"});
}
// The adaptive integrators' absolute tolerances follow rtol unless given (docs/integrators.md).
TEST_F(ScenarioFile, AbsoluteTolerancesFollowRtolUnlessGiven) {
  const Scenario defaults = load_scenario(write(kValid));
  EXPECT_DOUBLE_EQ(defaults.solver.rtol, 1e-4);
  EXPECT_DOUBLE_EQ(defaults.solver.atol, 1e-10);
  EXPECT_DOUBLE_EQ(defaults.solver.atol_velocity, 1e-8);
  const Scenario coarse = load_scenario(write(kValid), {parse_override("solver.rtol=1e-3")});
  EXPECT_DOUBLE_EQ(coarse.solver.atol, 1e-9);
  EXPECT_DOUBLE_EQ(coarse.solver.atol_velocity, 1e-7);
  const Scenario tight = load_scenario(write(kValid), {parse_override("solver.rtol=1e-9")});
  EXPECT_DOUBLE_EQ(tight.solver.atol, 1e-12);  // the floors
  EXPECT_DOUBLE_EQ(tight.solver.atol_velocity, 1e-10);
  const Scenario given = load_scenario(write(kValid), {parse_override("solver.rtol=1e-3"), parse_override("solver.atol=1e-7")});
  EXPECT_DOUBLE_EQ(given.solver.atol, 1e-7);
  EXPECT_DOUBLE_EQ(given.solver.atol_velocity, 1e-7);
}
TEST_F(ScenarioFile, UnknownLinearSolverIsNamed) {
  expect_error(kValid + "", {"solver.linear_solver", "\"lu\"", "unknown linear solver"}, {{"solver.linear_solver", "\"lu\""}});
}
TEST_F(ScenarioFile, TooFewElementsIsNamed) { expect_error(with("elements_per_span", "elements_per_span = 1"), {"bridge.elements_per_span", "1"}); }
TEST_F(ScenarioFile, BothSpeedsAreRejected) {
  expect_error(with("speed_kmh", "speed_kmh = 100.0\nspeed = 3.0"), {"vehicle.speed", "not both"});
  expect_error(kValid, {"(--set)", "vehicle.speed", "not both"},
               {parse_override("vehicle.speed=3.0"), parse_override("vehicle.speed_kmh=10.0")});
}

// A speed set in one unit replaces the file's in the other, so that a scenario in km/h can be
// run at a speed in m/s (and back) without editing it.
TEST_F(ScenarioFile, SpeedOverrideReplacesTheFilesSpeedInTheOtherUnit) {
  const fs::path in_kmh = write(kValid);
  EXPECT_DOUBLE_EQ(load_scenario(in_kmh, {parse_override("vehicle.speed=13.9")}).vehicle.speed, 13.9);
  const fs::path in_ms = write(with("speed_kmh", "speed = 13.9"));
  EXPECT_DOUBLE_EQ(load_scenario(in_ms, {parse_override("vehicle.speed_kmh=36.0")}).vehicle.speed, 10.0);
  const std::string braking = with("speed_kmh", "") + "[vehicle.motion]\nkind = \"uniform\"\nspeed_kmh = 36.0\n"
                                                     "acceleration = -1.0\ntarget_speed = 2.0\n";
  const Scenario s = load_scenario(write(braking), {parse_override("vehicle.motion.speed=5.0"),
                                                    parse_override("vehicle.motion.target_speed_kmh=3.6")});
  EXPECT_DOUBLE_EQ(s.vehicle.speed, 5.0);
  EXPECT_DOUBLE_EQ(s.vehicle.motion.speed(100.0), 1.0);  // stopped braking at the target, 3.6 km/h
}
TEST_F(ScenarioFile, SyntaxErrorGivesLine) { expect_error("[bridge\nspans = 1", {":1:"}); }

TEST_F(ScenarioFile, AlignmentShortFormAndSegments) {
  const Scenario arc = load_scenario(write(kValid + "[alignment]\nradius = 150.0\nsuperelevation = 0.12\n"));
  ASSERT_TRUE(arc.bridge.alignment);
  EXPECT_NEAR(arc.bridge.alignment->at(10.0).curvature, 1 / 150.0, 1e-15);
  EXPECT_NEAR(arc.bridge.alignment->at(10.0).cant, std::atan(0.12), 1e-15);
  const Scenario straight = load_scenario(write(kValid + "[alignment]\nradius = inf\n"));
  EXPECT_DOUBLE_EQ(straight.bridge.alignment->at(10.0).curvature, 0.0);
  const Scenario segments = load_scenario(write(kValid + R"([alignment]
segments = [ { kind = "straight", length = 5.0 },
             { kind = "clothoid", length = 10.0, ramp = "cosine" },
             { kind = "arc", length = 20.0, radius = 100.0, superelevation = 0.1, direction = "left" } ]
)"));
  EXPECT_NEAR(segments.bridge.alignment->at(30.0).curvature, -1 / 100.0, 1e-15);
  EXPECT_FALSE(load_scenario(write(kValid)).bridge.alignment);  // no [alignment]: straight
}

TEST_F(ScenarioFile, BadAlignmentIsNamed) {
  expect_error(kValid + "[alignment]\nradius = -5.0\n", {"alignment.radius", "-5", "positive"});
  expect_error(kValid + "[alignment]\nradius = 0.0\n", {"alignment.radius", "positive"});
  expect_error(kValid + "[alignment]\nradius = 150.0\nsuperelevation = 0.3\n", {"alignment.superelevation", "0.3", "±0.2"});
  expect_error(kValid + "[alignment]\nsegments = [ { kind = \"arc\", length = 10.0, radius = 100.0 } ]\n",
               {"alignment.segments", "less than the bridge"});
  expect_error(kValid + "[alignment]\nsegments = [ { kind = \"clothoid\", length = 10.0 }, { kind = \"arc\", length = 30.0, radius = 50.0 } ]\n",
               {"alignment.segments", "segment 1", "clothoid"});
  expect_error(kValid + "[alignment]\nsegments = [ { kind = \"arc\", length = 30.0, radius = 50.0, colour = 1 } ]\n",
               {"alignment.segments", "colour"});
}

const std::string kPiers = R"(
[bridge.supports]
type = "piers"
bearing_offset = 1.0
[bridge.piers]
height = 10.0
[bridge.piers.section]
E = 3.25e10
G = 1.35e10
A = 2.56
I_transverse = 0.5461
I_longitudinal = 0.5461
J = 0.92
density = 2500.0
)";

TEST_F(ScenarioFile, PiersAndBearingsAreRead) {
  const Scenario s = load_scenario(write(kValid + kPiers), {parse_override("bridge.spans=[20.0, 20.0]")});
  EXPECT_TRUE(s.bridge.supports.piers);
  EXPECT_DOUBLE_EQ(s.bridge.supports.pier.height, 10.0);
  EXPECT_DOUBLE_EQ(s.bridge.supports.pier.section.mass_per_length, 6400.0);
  EXPECT_EQ(s.bridge.supports.span_start, BearingType::fixed);
  EXPECT_EQ(s.bridge.supports.span_end, BearingType::expansion);
  expect_error(kValid + kPiers, {"bridge.piers.height", "positive"}, {parse_override("bridge.piers.height=-2")});
  expect_error(kValid + kPiers, {"bridge.supports.type", "\"stilts\""}, {parse_override("bridge.supports.type=stilts")});
  expect_error(kValid + kPiers, {"bridge.supports.span_end", "expansion"},
               {parse_override("bridge.supports.span_start=expansion")});
  expect_error(kValid + kPiers, {"bridge.piers.section.I_longitudinal", "finite"},
               {parse_override("bridge.piers.section.I_longitudinal=nan")});
}

TEST_F(ScenarioFile, ObservationPointsAreChecked) {
  const std::string point = "[[output.points]]\nname = \"p1\"\nspan = 1\nat = 0.25\n";
  const Scenario s = load_scenario(write(kValid + point));
  ASSERT_EQ(s.output.points.size(), 1u);
  EXPECT_EQ(s.output.points[0].name, "p1");
  EXPECT_DOUBLE_EQ(s.output.points[0].at, 0.25);
  expect_error(kValid + "[[output.points]]\nname = \"p1\"\nspan = 3\nat = 0.25\n", {"output.points", "span"});
  expect_error(kValid + "[[output.points]]\nname = \"p1\"\nspan = 1\nat = 1.5\n", {"output.points", "at"});
  expect_error(kValid + point + point, {"output.points", "taken"});
  // A sensor: an offset within the section's outline (0.85 m × 1.5 m), a known direction.
  const Scenario sensor = load_scenario(write(kValid + point + "y = -0.425\nz = 0.75\ndirection = \"section_normal\"\n"));
  EXPECT_DOUBLE_EQ(sensor.output.points[0].y, -0.425);
  EXPECT_DOUBLE_EQ(sensor.output.points[0].z, 0.75);
  EXPECT_EQ(sensor.output.points[0].direction, SensorDirection::section_normal);
  EXPECT_FALSE(s.output.points[0].direction);
  expect_error(kValid + point + "y = 0.5\n", {"output.points", "y = 0.5 m lies outside"});
  expect_error(kValid + point + "z = -0.8\n", {"output.points", "z = -0.8 m lies outside"});
  expect_error(kValid + point + "z = \"top\"\n", {"output.points", "z must be a number"});
  expect_error(kValid + point + "direction = \"up\"\n", {"output.points", "direction \"up\""});
  expect_error(kValid + point + "direction = 3\n", {"output.points", "direction (not a string)"});
  // Points on the substructure: a pier that exists, a known location, a direction a pier has.
  expect_error(kValid + "[[output.support_points]]\nname = \"p\"\npier = 1\n", {"output.support_points", "no piers"});
  const std::string jiaoxin = std::string(MONOVBI_SOURCE_DIR) + "/scenarios/jiaoxin.toml";
  const Scenario piers = load_scenario(
      jiaoxin, {parse_override("output.support_points=[{name = \"p\", pier = 2, location = \"cap_end_outside\", "
                               "z = -0.6, direction = \"tangent\"}]")});
  ASSERT_EQ(piers.output.support_points.size(), 1u);
  EXPECT_EQ(piers.output.support_points[0].location, SupportLocation::cap_end_outside);
  EXPECT_DOUBLE_EQ(piers.output.support_points[0].z, -0.6);
  // The error a one-override load of the default scenario gives names `fragment`.
  auto override_error = [&](const std::string& set, const std::string& fragment) {
    try {
      load_scenario(jiaoxin, {parse_override(set)});
      ADD_FAILURE() << "no error for " << set;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  auto support_error = [&](const std::string& entry, const std::string& fragment) {
    override_error("output.support_points=[{name = \"p\", " + entry + "}]", fragment);
  };
  support_error("pier = 3", "pier must be an integer from 1 to 2");
  support_error("pier = 1, location = \"bearing\"", "location \"bearing\"");
  support_error("pier = 1, direction = \"section_normal\"", "a pier has no canted section");
  support_error("pier = 1, z = 1e3", "z must be a number within ±50");
  support_error("pier = 1, colour = 1", "unknown key 'colour'");
  // Points on a car body: a car that exists, inside the body's envelope, a free name.
  auto car_error = [&](const std::string& entry, const std::string& fragment) {
    override_error("output.car_points=[{name = \"p\", " + entry + "}]", fragment);
  };
  car_error("car = 5", "car 5 does not exist: the train has 4 car(s)");
  car_error("car = 1, x = 8.0", "x = 8 m lies outside the 15.5 m long body");
  car_error("car = 2, y = -1.6", "y = -1.6 m lies outside the 2.98 m wide body");
  car_error("car = 1, z = 6.0", "z = 6 m must be from 0 to 5 m");
  car_error("car = \"one\"", "car must be a positive integer");
  // Joints between spans: one value for all or one per joint, within bounds.
  const Scenario joints = load_scenario(jiaoxin, {parse_override("irregularity.joints.vertical_step=[0.001, -0.002]"),
                                                  parse_override("irregularity.joints.kink=0.001")});
  ASSERT_TRUE(joints.irregularity.joints);
  EXPECT_EQ(joints.irregularity.joints->vertical_step, (std::vector<double>{0.001, -0.002}));
  EXPECT_EQ(joints.irregularity.joints->kink, (std::vector<double>{0.001, 0.001}));
  EXPECT_EQ(joints.irregularity.joints->lateral_step, (std::vector<double>{0.0, 0.0}));
  EXPECT_DOUBLE_EQ(joints.irregularity.joints->length, 0.3);
  EXPECT_FALSE(load_scenario(jiaoxin).irregularity.joints);
  override_error("irregularity.joints.lateral_step=[0.001]", "1 value(s) for the bridge's 2 joint(s)");
  override_error("irregularity.joints.length=-0.1", "irregularity.joints.length");
  override_error("irregularity.joints.length=20.0", "shorter than the shortest span");
  override_error("irregularity.joints.vertical_step=0.5", "beyond ±0.05 m");
  const Scenario seats = load_scenario(
      jiaoxin, {parse_override("output.car_points=[{name = \"seat\", car = 4, x = 3.0, y = -1.0, z = 1.6}]")});
  ASSERT_EQ(seats.output.car_points.size(), 1u);
  EXPECT_EQ(seats.output.car_points[0].car, 4);
}

TEST_F(ScenarioFile, MonorailKeysAreChecked) {
  const std::string jiaoxin = std::string(MONOVBI_SOURCE_DIR) + "/scenarios/jiaoxin.toml";
  const Scenario s = load_scenario(jiaoxin, {parse_override("vehicle.parameters.bogie_mass=4500.0")});
  EXPECT_EQ(s.vehicle.type, VehicleType::monorail);
  EXPECT_EQ(s.vehicle.cars, 4);
  ASSERT_EQ(s.vehicle.parameters.size(), 1u);
  EXPECT_EQ(s.vehicle.parameters[0].first, "bogie_mass");
  auto error = [&](const std::string& set, const std::vector<std::string>& fragments) {
    try {
      load_scenario(jiaoxin, {parse_override(set)});
      ADD_FAILURE() << "no error for " << set;
    } catch (const ScenarioError& e) {
      for (const auto& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  };
  error("vehicle.speed_kmh=120", {"vehicle.speed_kmh", "100 km/h"});
  error("vehicle.speed_kmh=0", {"vehicle.speed_kmh", "positive"});
  error("vehicle.preset=maglev", {"vehicle.preset", "unknown preset"});
  error("vehicle.parameters.guide_stiffness=-8e5", {"vehicle.parameters.guide_stiffness", "positive"});
  error("vehicle.parameters.bogie_mass=0", {"vehicle.parameters.bogie_mass", "positive"});
  error("vehicle.parameters.stabilising_depth=1.6", {"vehicle.parameters.stabilising_depth", "outside"});
  error("vehicle.parameters.wheel_colour=1", {"vehicle.parameters.wheel_colour", "unknown key"});
  error("vehicle.cars=0", {"vehicle.cars"});
}

TEST_F(ScenarioFile, OverridesReachAnyKeyAndAreChecked) {
  const fs::path path = write(kValid);
  const Scenario s = load_scenario(path, {parse_override("vehicle.speed_kmh=50"), parse_override("bridge.spans=[20.0, 20.0]"),
                                          parse_override("solver.name=ida"), parse_override("output.duration=1.5")});
  EXPECT_DOUBLE_EQ(s.vehicle.speed, 50 / 3.6);
  EXPECT_EQ(s.bridge.spans.size(), 2u);
  EXPECT_EQ(s.solver.name, "ida");  // a plain string
  EXPECT_DOUBLE_EQ(*s.output.duration, 1.5);
  expect_error(kValid, {"(--set)", "vehicle.mass", "positive"}, {parse_override("vehicle.mass=-1")});
  expect_error(kValid, {"vehicle.colour", "unknown key"}, {parse_override("vehicle.colour=red")});
  EXPECT_THROW(parse_override("no-equals-sign"), ScenarioError);
}

}  // namespace
}  // namespace monovbi
