// A const Simulation may be shared: its const members change nothing that a later call sees,
// so two runs of one Simulation on two threads at once give exactly the histories of two runs
// one after the other, on the reduced bridge (the default) and on the finite-element one.
// Under AddressSanitizer (scripts/test.sh) a run that wrote into state another run reads
// would also show as a use of freed or overwritten memory.

#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/run_scenario.hpp"

namespace monovbi {
namespace {

Simulation shipped_main_job(const std::string& reduction) {
  std::vector<Override> overrides;
  // Long enough for the train to reach the first span and its tyres to change elements.
  for (const std::string& set :
       std::vector<std::string>{"output.duration=0.6", "output.rate=200", "bridge.reduction=" + reduction})
    overrides.push_back(parse_override(set));
  return Simulation(load_scenario(testing::scenario_path("jiaoxin.toml"), overrides));
}

void expect_same(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.history.columns, b.history.columns);
  EXPECT_EQ(a.history.rows, b.history.rows);  // bit for bit
  EXPECT_EQ(a.tyres.rows, b.tyres.rows);
  EXPECT_EQ(a.counters.steps, b.counters.steps);
}

class SharedSimulation : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedSimulation, TwoThreadsRunAsTwoSequentialRuns) {
  const Simulation simulation = shipped_main_job(GetParam());
  const RunResult first = simulation.run();
  const RunResult second = simulation.run();
  expect_same(first, second);  // a run leaves nothing behind that changes the next

  RunResult left, right;
  std::thread other([&] { left = simulation.run(); });
  right = simulation.run();
  other.join();
  expect_same(left, first);
  expect_same(right, first);
}

TEST_P(SharedSimulation, StaticStatesAreTheSameFromAnyThread) {
  const Simulation simulation = shipped_main_job(GetParam());
  const Vector at_start = simulation.initial_state();
  const Vector later = simulation.static_state(0.5);
  Vector start_there, later_there;
  std::thread other([&] { start_there = simulation.initial_state(); });
  later_there = simulation.static_state(0.5);
  other.join();
  EXPECT_EQ(start_there, at_start);
  EXPECT_EQ(later_there, later);
  EXPECT_EQ(simulation.initial_state(), at_start);  // a static solve at 0.5 s changed nothing either
}

INSTANTIATE_TEST_SUITE_P(EveryModel, SharedSimulation, ::testing::Values("modal", "none"),
                         [](const auto& info) { return info.param == "modal" ? "reduced" : "fe"; });

}  // namespace
}  // namespace monovbi
