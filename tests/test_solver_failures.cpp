// A deliberately unstable or impossible case fails cleanly under every integrator: exit
// code 3, one line on stderr naming the time and the integrator's flag, and nothing written.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli.hpp"

namespace {

namespace fs = std::filesystem;

struct Failure {
  const char* solver;
  const char* sets;  ///< --set arguments
  const char* flag;  ///< the flag the message names, in brackets
};

class SolverFailure : public testing::TestWithParam<Failure> {};

TEST_P(SolverFailure, ExitsWithThreeInOneLineAndWritesNothing) {
  const Failure& f = GetParam();
  const fs::path dir = monovbi::testing::fresh_dir("solver_failure", "run");
  const fs::path out = dir / "out";
  const std::string base = std::string(MONOVBI_SOURCE_DIR) + "/tests/bad_input/base.toml";
  const auto o = monovbi::testing::run_cli(
      "run " + base + " --solver " + f.solver + " " + f.sets + " --out " + out.string(), dir);
  const std::string& text = o.err;
  EXPECT_EQ(o.exit_code, 3) << text;
  EXPECT_TRUE(text.starts_with("solver failure at t = ")) << text;
  EXPECT_NE(text.find(std::string("[") + f.flag + "]"), std::string::npos) << text;
  EXPECT_EQ(text.find('\n'), text.size() - 1) << "one line: " << text;
  EXPECT_FALSE(fs::exists(out)) << "wrote " << out;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    EveryIntegrator, SolverFailure,
    testing::Values(
        // β < γ/2: conditionally stable, and dt far above its limit: the state grows without bound.
        Failure{"newmark-staggered", "--set solver.beta=0.01 --set solver.gamma=0.9 --set solver.dt=0.01",
                "COUPLING_DIVERGED"},
        Failure{"newmark", "--set solver.beta=0.01 --set solver.gamma=0.9 --set solver.dt=0.01", "NEWTON_DIVERGED"},
        // A spring of 1e30 N/m: Newton cannot settle in its iterations.
        Failure{"generalized-alpha", "--set vehicle.stiffness=1e30", "NEWTON_NOT_CONVERGED"},
        Failure{"newmark-staggered", "--set vehicle.stiffness=1e30", "COUPLING_NOT_CONVERGED"},
        // Tolerances below the precision of doubles, and a single step allowed.
        Failure{"ida", "--set solver.rtol=1e-300 --set solver.atol=1e-300 --set solver.atol_velocity=1e-300",
                "IDA_CONV_FAIL"},
        Failure{"ida", "--set solver.max_steps=1", "IDA_TOO_MUCH_WORK"},
        Failure{"arkode", "--set solver.rtol=1e-300 --set solver.atol=1e-300 --set solver.atol_velocity=1e-300",
                "ARK_CONV_FAILURE"},
        Failure{"arkode", "--set solver.max_steps=1", "ARK_TOO_MUCH_WORK"},
        Failure{"arkode", "--set vehicle.stiffness=1e30", "ARK_ERR_FAILURE"}),
    [](const testing::TestParamInfo<Failure>& info) { return "case" + std::to_string(info.index); });

// A sweep records each failing case (sweep.csv: solver_failure and the message), runs the
// others, and exits with 3 at the end.
TEST(SolverFailureInSweep, EveryIntegratorsFailureIsRecordedAndTheSweepGoesOn) {
  const fs::path dir = monovbi::testing::fresh_dir("solver_failure", "sweep");
  fs::copy_file(fs::path(MONOVBI_SOURCE_DIR) / "tests/bad_input/base.toml", dir / "base.toml");
  // The Newmark schemes' failure of the run above: β < γ/2, and dt far above its limit.
  const std::string unstable = "solver.beta = 0.01\nsolver.gamma = 0.9\nsolver.dt = 0.01\n";
  std::ofstream(dir / "sweep.toml") << "scenario = \"base.toml\"\n[[case]]\nsolver.name = \"newmark-staggered\"\n"
                                    << unstable << "[[case]]\nsolver.name = \"newmark\"\n" << unstable << R"([[case]]
solver.name = "generalized-alpha"
vehicle.stiffness = 1e30
[[case]]
solver.name = "ida"
solver.max_steps = 1
[[case]]
solver.name = "arkode"
solver.max_steps = 1
[[case]]
solver.name = "newmark"
)";
  const auto o =
      monovbi::testing::run_cli("sweep " + (dir / "sweep.toml").string() + " --jobs 1 --out " + (dir / "out").string(), dir);
  EXPECT_EQ(o.exit_code, 3);
  std::ifstream csv(dir / "out" / "sweep.csv");
  std::string header, row;
  std::getline(csv, header);
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(std::getline(csv, row)) << "case " << i;
    EXPECT_NE(row.find(",solver_failure,"), std::string::npos) << row;
    EXPECT_NE(row.find("solver failure at t = "), std::string::npos) << row;
  }
  ASSERT_TRUE(std::getline(csv, row));
  EXPECT_NE(row.find(",ok,"), std::string::npos) << row;
  fs::remove_all(dir);
}

}  // namespace
