// A deliberately unstable or impossible case fails cleanly under every integrator: exit
// code 3, one line on stderr naming the time and the integrator's flag, and nothing written.

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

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
  const fs::path dir = fs::temp_directory_path() / ("monovbi_solver_failure_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const std::string command = std::string(MONOVBI_BINARY) + " run " + MONOVBI_SOURCE_DIR +
                              "/tests/bad_input/base.toml --solver " + f.solver + " " + f.sets + " --out " +
                              out.string() + " >" + (dir / "stdout").string() + " 2>" + (dir / "stderr").string();
  const int status = std::system(command.c_str());
  std::ifstream in(dir / "stderr");
  std::stringstream err;
  err << in.rdbuf();
  const std::string text = err.str();
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 3) << text;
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
  const fs::path dir = fs::temp_directory_path() / ("monovbi_sweep_failure_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(MONOVBI_SOURCE_DIR) / "tests/bad_input/base.toml", dir / "base.toml");
  std::ofstream(dir / "sweep.toml") << R"(scenario = "base.toml"
[[case]]
solver.name = "newmark-staggered"
solver.beta = 0.01
solver.gamma = 0.9
solver.dt = 0.01
[[case]]
solver.name = "newmark"
solver.beta = 0.01
solver.gamma = 0.9
solver.dt = 0.01
[[case]]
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
  const std::string command = std::string(MONOVBI_BINARY) + " sweep " + (dir / "sweep.toml").string() + " --jobs 1 --out " +
                              (dir / "out").string() + " >" + (dir / "log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 3);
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
