// [vehicle.motion] in a scenario (app/scenario/scenario.cpp, read_motion and check_motion): every bad
// motion is refused in one line naming the file, the key and its value; through the CLI with
// exit code 2 and nothing written. A valid braking law and a valid speed table are read into
// the stations and speeds worked out by hand.

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/scenario/scenario.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/error_message.hpp"
#include "tests/support/scenario_text.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

// A 25 m span and a one-car monorail train; [vehicle.motion] and what follows it are added
// by each test.
const std::string kMonorail = [] {
  namespace toml = testing::toml_text;
  return "\n" + toml::name("motion") + toml::bridge("[25.0]", 10) + toml::kJiaoxinSection + toml::solver("newmark") +
         "dt = 1e-3\n" + toml::kOneMonorailCar;
}();

// Long enough for every train here to stop or leave: no test fails for a missing duration
// unless it leaves this out.
const std::string kDuration = "[output]\nrate = 100.0\nduration = 20.0\n";

/// A scenario with [vehicle.motion] holding `motion`, in a folder of its own so that a speed
/// table can lie beside it (the table's path is relative to the scenario file).
class MotionInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = testing::fresh_dir("motion", test->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  [[nodiscard]] const fs::path& dir() const { return dir_; }

  /// kMonorail with `vehicle` added to [vehicle], then [vehicle.motion] with `motion`, then `tail`.
  fs::path write(const std::string& motion, const std::string& tail = kDuration, const std::string& vehicle = "") {
    const fs::path path = dir_ / "scenario.toml";
    std::ofstream(path) << kMonorail << vehicle << "[vehicle.motion]\n" << motion << tail;
    return path;
  }

  /// A speed table `name` beside the scenario: the header, then `rows`.
  void table(const std::string& name, const std::string& rows) {
    std::ofstream(dir_ / name) << "t_s,speed_m_per_s\n" << rows;
  }

  /// Expects the scenario file to be refused in one line naming its file and every fragment.
  void expect_file_refused(const fs::path& path, const std::vector<std::string>& fragments) {
    const std::string message = testing::error_message<ScenarioError>([&] { (void)load_scenario(path); });
    ASSERT_FALSE(message.empty()) << "not refused: expected " << fragments.front();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    testing::expect_one_line_with(message, fragments);
  }
  /// The same for kMonorail with `motion` and kDuration.
  void expect_refused(const std::string& motion, const std::vector<std::string>& fragments) {
    expect_file_refused(write(motion), fragments);
  }

 private:
  fs::path dir_;
};

TEST_F(MotionInput, NegativeSpeedIsNamedWithItsValue) {
  expect_refused("kind = \"constant\"\nspeed = -1\n", {"vehicle.motion.speed = -1", "must not be negative"});
  expect_refused("kind = \"constant\"\nspeed_kmh = -1\n", {"vehicle.motion.speed_kmh = -1", "must not be negative"});
  expect_refused("kind = \"uniform\"\nspeed = -1\nacceleration = 1\ntarget_speed = 5\n",
                 {"vehicle.motion.speed = -1", "must not be negative"});
  expect_refused("kind = \"uniform\"\nspeed = 5\nacceleration = 1\ntarget_speed_kmh = -3\n",
                 {"vehicle.motion.target_speed_kmh = -3", "must not be negative"});
}

TEST_F(MotionInput, SpeedInBothUnitsIsRefused) {
  expect_refused("kind = \"constant\"\nspeed = 10\nspeed_kmh = 36\n",
                 {"vehicle.motion.speed_kmh = 36", "not both"});
}

// μ·g = 0.45 × 9.81 = 4.41 m/s² with the default adhesion coefficient.
TEST_F(MotionInput, AccelerationBeyondAdhesionIsRefused) {
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = -5\n",
                 {"vehicle.motion.acceleration = -5", "|a| = 5 m/s²", "adhesion", "4.41",
                  "vehicle.parameters.adhesion_coefficient"});
  // A lower coefficient lowers the limit: 2 m/s² is refused at μ = 0.1 (0.981 m/s²).
  expect_file_refused(write("kind = \"uniform\"\nspeed = 10\nacceleration = -2\n", kDuration,
                       "[vehicle.parameters]\nadhesion_coefficient = 0.1\n"),
                 {"vehicle.motion.acceleration = -2", "0.981"});
  // From 10 to 4 m/s in 1 s: a slope of 6 m/s².
  table("fast.csv", "0,10\n1,4\n2,4\n");
  expect_refused("kind = \"table\"\ntable = \"fast.csv\"\n",
                 {"vehicle.motion.table = \"fast.csv\"", "|a| = 6 m/s²", "adhesion"});
}

TEST_F(MotionInput, TableWithTimesNotIncreasingIsRefused) {
  table("back.csv", "0,10\n2,9\n1,8\n");
  expect_refused("kind = \"table\"\ntable = \"back.csv\"\n",
                 {"vehicle.motion.table = \"back.csv\"", "back.csv:4", "does not increase"});
  table("same.csv", "0,10\n2,9\n2,8\n");
  expect_refused("kind = \"table\"\ntable = \"same.csv\"\n",
                 {"vehicle.motion.table = \"same.csv\"", "same.csv:4", "does not increase"});
}

TEST_F(MotionInput, TableWithNegativeSpeedIsRefused) {
  table("negative.csv", "0,1\n2,0\n4,-1\n");
  expect_refused("kind = \"table\"\ntable = \"negative.csv\"\n",
                 {"vehicle.motion.table = \"negative.csv\"", "negative.csv:4", "-1", "zero or positive"});
}

TEST_F(MotionInput, TableNotStartingAtZeroIsRefused) {
  table("late.csv", "1,10\n2,10\n");
  expect_refused("kind = \"table\"\ntable = \"late.csv\"\n",
                 {"vehicle.motion.table = \"late.csv\"", "first time must be 0 s"});
}

TEST_F(MotionInput, TableMissingOrMisheadedIsRefused) {
  expect_refused("kind = \"table\"\ntable = \"absent.csv\"\n",
                 {"vehicle.motion.table = \"absent.csv\": " + (dir() / "absent.csv").string() + ": cannot open"});
  std::ofstream(dir() / "header.csv") << "t,speed\n0,10\n1,10\n";
  expect_refused("kind = \"table\"\ntable = \"header.csv\"\n",
                 {"vehicle.motion.table = \"header.csv\": " + (dir() / "header.csv").string() + ":1: column 'speed'",
                  "did you mean speed_m_per_s?"});
  expect_refused("kind = \"table\"\n", {"vehicle.motion.table", "missing"});
}

TEST_F(MotionInput, ConstantSpeedAndMotionTogetherAreRefused) {
  expect_file_refused(write("kind = \"constant\"\nspeed = 10\n", kDuration, "speed_kmh = 36.0\n"),
                 {"vehicle.speed_kmh = 36", "[vehicle.motion], not both"});
  expect_file_refused(write("kind = \"constant\"\nspeed = 10\n", kDuration, "speed = 10.0\n"),
                 {"vehicle.speed = 10", "[vehicle.motion], not both"});
}

TEST_F(MotionInput, StartOffTheTrackIsRefused) {
  // Beyond the bridge's end (25 m).
  expect_refused("kind = \"constant\"\nspeed = 10\nstart_station = 26\n",
                 {"vehicle.motion.start_station = 26", "off the track", "0 … 25 m"});
  // Before the approach a train's length long.
  expect_refused("kind = \"constant\"\nspeed = 10\nstart_station = -1000\n",
                 {"vehicle.motion.start_station = -1000", "off the track", "train's length"});
  // Both ends of the range are on the track.
  EXPECT_NO_THROW((void)load_scenario(write("kind = \"constant\"\nspeed = 10\nstart_station = 25\n")));
  EXPECT_NO_THROW((void)load_scenario(write("kind = \"constant\"\nspeed = 10\nstart_station = 0\n")));
}

TEST_F(MotionInput, TargetOfTheWrongSignIsRefused) {
  // Braking towards a speed above the initial one.
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = -1\ntarget_speed = 15\n",
                 {"vehicle.motion.target_speed = 15", "from 10 m/s", "(-1 m/s² given)"});
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = -1\ntarget_speed_kmh = 54\n",
                 {"vehicle.motion.target_speed_kmh = 54", "(-1 m/s² given)"});
  // Accelerating towards a lower one.
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = 1\ntarget_speed = 5\n",
                 {"vehicle.motion.target_speed = 5", "(1 m/s² given)"});
  // Accelerating with no target: it would never stop accelerating.
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = 1\n",
                 {"vehicle.motion.target_speed", "missing", "when accelerating"});
  // Braking from standing (to the default target 0).
  expect_refused("kind = \"uniform\"\nspeed = 0\nacceleration = -1\n",
                 {"vehicle.motion.acceleration = -1", "braking from 0 m/s", "kind = \"constant\""});
  // A target equal to the speed is no change of speed.
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = -1\ntarget_speed = 10\n",
                 {"vehicle.motion.target_speed = 10", "kind = \"constant\""});
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = 0\ntarget_speed = 5\n",
                 {"vehicle.motion.acceleration = 0", "must not be zero"});
}

TEST_F(MotionInput, UnknownOrMissingKindIsRefused) {
  expect_refused("kind = \"sinusoidal\"\nspeed = 10\n", {"vehicle.motion.kind = \"sinusoidal\"", "unknown kind"});
  expect_refused("speed = 10\n", {"vehicle.motion.kind", "missing"});
  expect_refused("kind = 3\nspeed = 10\n", {"vehicle.motion.kind = 3", "expected a string"});
}

TEST_F(MotionInput, KeyOfAnotherKindIsRefused) {
  expect_refused("kind = \"constant\"\nspeed = 10\nacceleration = 1\n",
                 {"vehicle.motion.acceleration = 1", "only with vehicle.motion.kind = \"uniform\" (here \"constant\")"});
  expect_refused("kind = \"constant\"\nspeed = 10\ntarget_speed = 5\n",
                 {"vehicle.motion.target_speed = 5", "only with vehicle.motion.kind = \"uniform\""});
  table("speeds.csv", "0,10\n1,10\n");
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = -1\ntable = \"speeds.csv\"\n",
                 {"vehicle.motion.table = \"speeds.csv\"", "only with vehicle.motion.kind = \"table\" (here \"uniform\")"});
  expect_refused("kind = \"table\"\nspeed = 10\ntable = \"speeds.csv\"\n",
                 {"vehicle.motion.speed = 10", "(here \"table\")"});
  expect_refused("kind = \"table\"\nacceleration = -1\ntable = \"speeds.csv\"\n",
                 {"vehicle.motion.acceleration = -1", "(here \"table\")"});
  expect_refused("kind = \"uniform\"\nspeed = 10\n", {"vehicle.motion.acceleration", "missing"});
  expect_refused("kind = \"constant\"\n", {"vehicle.motion.speed", "missing"});
}

TEST_F(MotionInput, UnknownMotionKeyIsNamed) {
  expect_refused("kind = \"constant\"\nspeed = 10\naccel = 1\n", {"vehicle.motion.accel = 1", "unknown key"});
}

// 8 m/s at −1 m/s² from −10 m: stopped at 8 s with the head at 22 m, before the one-car
// train's tail (12.1 m behind it) is off the 25 m span.
TEST_F(MotionInput, StoppingTrainNeedsADuration) {
  const std::string braking = "kind = \"uniform\"\nspeed = 8\nacceleration = -1\nstart_station = -10\n";
  expect_file_refused(write(braking, ""), {"vehicle.motion", "stops at 22 m", "output.duration"});
  // From 10 m/s to a stop in 4 s: 20 m.
  table("stop.csv", "0,10\n4,0\n");
  expect_file_refused(write("kind = \"table\"\ntable = \"stop.csv\"\n", ""),
                      {"vehicle.motion", "stops at 20 m", "output.duration"});
  EXPECT_NO_THROW((void)load_scenario(write(braking)));
}

TEST_F(MotionInput, UniformBrakingIsReadInStationsAndSpeeds) {
  const Scenario s = load_scenario(
      write("kind = \"uniform\"\nspeed_kmh = 28.8\nacceleration = -1\nstart_station = -10\n"));
  const MotionLaw& m = s.vehicle.motion;
  EXPECT_TRUE(s.vehicle.motion_given);
  EXPECT_EQ(s.vehicle.motion_key, "vehicle.motion.acceleration");
  EXPECT_NEAR(s.vehicle.speed, 8.0, 1e-12);
  EXPECT_NEAR(m.start_station(), -10.0, 1e-12);
  // s = −10 + 8 t − t²/2, v = 8 − t, until the stop at t = 8 s (s = 22 m); then standing.
  EXPECT_NEAR(m.station(2.0), 4.0, 1e-9);
  EXPECT_NEAR(m.speed(2.0), 6.0, 1e-9);
  EXPECT_NEAR(m.acceleration(2.0), -1.0, 1e-12);
  EXPECT_NEAR(m.station(8.0), 22.0, 1e-9);
  EXPECT_NEAR(m.speed(8.0), 0.0, 1e-9);
  EXPECT_NEAR(m.station(15.0), 22.0, 1e-9);
  EXPECT_NEAR(m.speed(15.0), 0.0, 1e-12);
  EXPECT_NEAR(m.max_abs_acceleration(), 1.0, 1e-12);
}

// With a jerk of 2 m/s³ the same braking ramps a over 0.5 s at each end: it stops 0.5 s
// later and v₀τ/2 = 2 m further on: at 24 m instead of 22 m.
TEST_F(MotionInput, UniformBrakingWithAJerkIsRead) {
  const MotionLaw m = load_scenario(write("kind = \"uniform\"\nspeed_kmh = 28.8\nacceleration = -1\njerk = 2\n"
                                          "start_station = -10\n")).vehicle.motion;
  EXPECT_NEAR(m.acceleration(0.25), -0.5, 1e-12);
  EXPECT_NEAR(m.knots().back().t, 8.5, 1e-12);
  EXPECT_NEAR(m.station(20.0), 24.0, 1e-9);
  EXPECT_TRUE(m.jumps(0.0, 20.0).empty());
}

TEST_F(MotionInput, JerkMustBePositiveAndUniform) {
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = -1\njerk = 0\n",
                 {"vehicle.motion.jerk = 0", "must be positive"});
  expect_refused("kind = \"uniform\"\nspeed = 10\nacceleration = -1\njerk = -3\n",
                 {"vehicle.motion.jerk = -3", "must be positive"});
  expect_refused("kind = \"constant\"\nspeed = 10\njerk = 1\n", {"vehicle.motion.jerk = 1", "only with"});
}

TEST_F(MotionInput, UniformAccelerationIsReadInStationsAndSpeeds) {
  const Scenario s = load_scenario(
      write("kind = \"uniform\"\nspeed = 5\nacceleration = 0.5\ntarget_speed_kmh = 54\nstart_station = -10\n", ""));
  const MotionLaw& m = s.vehicle.motion;
  // s = −10 + 5 t + t²/4 up to 15 m/s at t = 20 s (s = 190 m); then at 15 m/s.
  EXPECT_NEAR(m.station(4.0), 14.0, 1e-9);
  EXPECT_NEAR(m.speed(4.0), 7.0, 1e-9);
  EXPECT_NEAR(m.station(22.0), 220.0, 1e-9);
  EXPECT_NEAR(m.speed(22.0), 15.0, 1e-9);
}

TEST_F(MotionInput, SpeedTableIsReadInStationsAndSpeeds) {
  table("speeds.csv", "0,10\n2,8\n4,8\n");
  const Scenario s = load_scenario(write("kind = \"table\"\ntable = \"speeds.csv\"\nstart_station = -10\n", ""));
  const MotionLaw& m = s.vehicle.motion;
  EXPECT_EQ(s.vehicle.motion_key, "vehicle.motion.table");
  EXPECT_NEAR(s.vehicle.speed, 10.0, 1e-12);
  // Straight lines between the rows: −1 m/s² for 2 s, then 8 m/s, and on at 8 m/s.
  EXPECT_NEAR(m.speed(1.0), 9.0, 1e-12);
  EXPECT_NEAR(m.station(1.0), -0.5, 1e-12);  // −10 + (10 + 9)/2
  EXPECT_NEAR(m.station(2.0), 8.0, 1e-12);   // −10 + (10 + 8)/2 × 2
  EXPECT_NEAR(m.acceleration(3.0), 0.0, 1e-12);
  EXPECT_NEAR(m.station(4.0), 24.0, 1e-12);
  EXPECT_NEAR(m.station(6.0), 40.0, 1e-12);
  EXPECT_NEAR(m.speed(6.0), 8.0, 1e-12);
  EXPECT_NEAR(m.max_abs_acceleration(), 1.0, 1e-12);
}

TEST_F(MotionInput, ConstantMotionIsReadWithItsStart) {
  const Scenario s = load_scenario(write("kind = \"constant\"\nspeed_kmh = 72\nstart_station = -5\n", ""));
  EXPECT_NEAR(s.vehicle.motion.station(3.0), 55.0, 1e-9);
  EXPECT_NEAR(s.vehicle.motion.speed(3.0), 20.0, 1e-12);
}

// Through `monovbi run` as a user would: exit 2, one line on stderr, nothing written.
TEST_F(MotionInput, CliRefusesABadMotionAndWritesNothing) {
  table("back.csv", "0,10\n2,9\n1,8\n");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"kind = \"uniform\"\nspeed = 10\nacceleration = -5\n", "vehicle.motion.acceleration = -5"},
      {"kind = \"constant\"\nspeed_kmh = -1\n", "vehicle.motion.speed_kmh = -1"},
      {"kind = \"table\"\ntable = \"back.csv\"\n", "vehicle.motion.table = \"back.csv\""},
      {"kind = \"constant\"\nspeed = 10\nstart_station = 26\n", "vehicle.motion.start_station = 26"}};
  const fs::path out = dir() / "out";
  for (const auto& [motion, key] : cases) {
    const fs::path scenario = write(motion);
    const auto o = testing::run_cli("run " + scenario.string() + " --out " + out.string(), dir());
    EXPECT_EQ(o.exit_code, 2) << o.err;
    EXPECT_EQ(testing::line_count(o.err), 1) << o.err;
    EXPECT_NE(o.err.find(scenario.string()), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(key), std::string::npos) << o.err;
    EXPECT_TRUE(o.out.empty()) << o.out;
    EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << key;
  }
}

}  // namespace
}  // namespace monovbi
