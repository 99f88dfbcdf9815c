// A braking force on Frýba's beam through the whole chain, with every integrator, against the
// integrator-free modal reference (validation/closed_forms/moving_force_modal.hpp).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "validation/closed_forms/fryba.hpp"
#include "validation/closed_forms/moving_force_modal.hpp"
#include "tests/support/run_scenario.hpp"
#include "tests/support/temp_files.hpp"

namespace monovbi {
namespace {

namespace mfm = closed_forms::moving_force_modal;
namespace fryba = closed_forms::fryba;

using testing::scenario_path;

constexpr double P = 56407.5;  // N, scenarios/fryba.toml's vehicle.force

// An override can set a key but not remove one, and a uniform motion replaces vehicle.speed:
// scenarios/fryba.toml is copied without [vehicle] speed and run from the copy.
RunResult run_fryba_without_speed(const std::vector<std::string>& sets, const std::string& tag) {
  std::ifstream in(scenario_path("fryba.toml"));
  std::ostringstream out;
  std::string line, table;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '[') table = line.substr(first, line.find(']') - first + 1);
    const bool speed = table == "[vehicle]" && first != std::string::npos && line.compare(first, 5, "speed") == 0 &&
                       line.find_first_not_of(" \t", first + 5) == line.find('=', first);
    if (!speed) out << line << '\n';
  }
  const auto copy = testing::write_temp_file("braking_force_reference", tag + ".toml", out.str());
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  const Simulation simulation(load_scenario(copy, overrides));
  return simulation.run();
}

struct Braking {
  const char* name;
  double v0, a, duration;  // m/s, m/s² (negative), s
};

// v0 = 40 m/s (α ≈ 0.17). Stops at s = v0²/(2|a|): 40 m for −20 (off the span at
// t = 0.775 s: it crosses, braking), 20 m for −40 (at t = 1 s) and 12.5 m, mid-span, for −64
// (at t = 0.625 s); the standing ones are followed for 1 s after the stop.
const Braking cases[] = {
    {"crosses", 40.0, -20.0, 1.0},
    {"stops_at_20m", 40.0, -40.0, 2.0},
    {"stops_at_mid_span", 40.0, -64.0, 1.625},
};

class BrakingForceWithEveryIntegrator : public ::testing::TestWithParam<std::string> {};

// The mid-span deflection against the reference at the history's own times: the peak within
// 0.5 %, and RMS(difference)/max|reference| within 0.5 %. The beam has 20 elements with
// lumped mass (scenarios/fryba.toml), the reference 50 modes of the continuous beam: the
// discretisation is what the tolerance covers, as in Fryba.NewmarkDynamicAmplification.
TEST_P(BrakingForceWithEveryIntegrator, MidSpanDeflectionMatchesModalReference) {
  const mfm::Beam beam{fryba::L, fryba::EI, fryba::m};
  for (const Braking& c : cases) {
    const RunResult r = run_fryba_without_speed(
        {"solver.name=" + GetParam(), "vehicle.motion.kind=\"uniform\"", fmt::format("vehicle.motion.speed={}", c.v0),
         fmt::format("vehicle.motion.acceleration={}", c.a), "vehicle.motion.target_speed=0",
         fmt::format("output.duration={}", c.duration)},
        GetParam() + "-" + c.name);
    const std::size_t uz = r.history.column("span1.mid.uz");
    std::vector<double> t, theirs;
    for (const auto& row : r.history.rows) {
      t.push_back(row[0]);
      theirs.push_back(row[uz]);
    }
    ASSERT_FALSE(t.empty());
    const auto ours = mfm::midspan_deflection(
        beam, P, [&](double s) { return mfm::uniform_station(c.v0, c.a, s); }, t);
    const double peak_ref = testing::max_abs(ours), peak = testing::max_abs(theirs);
    double sum = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) sum += (theirs[i] - ours[i]) * (theirs[i] - ours[i]);
    const double rms = std::sqrt(sum / t.size()) / peak_ref;
    EXPECT_NEAR(peak / peak_ref, 1.0, 0.005) << GetParam() << ", " << c.name << ": " << peak << " vs " << peak_ref;
    EXPECT_LT(rms, 0.005) << GetParam() << ", " << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(All, BrakingForceWithEveryIntegrator, testing::all_integrators(),
                         testing::integrator_test_name);

}  // namespace
}  // namespace monovbi
