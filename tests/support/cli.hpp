#pragma once
// Runs the monovbi command as a user would, with its stdout and stderr captured.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace monovbi::testing {

struct CliOutcome {
  int exit_code;
  std::string out, err;
};

/// `monovbi ARGUMENTS`, its streams written to files in `scratch` (which must exist).
inline CliOutcome run_cli(const std::string& arguments, const std::filesystem::path& scratch) {
  const std::string command = std::string(MONOVBI_BINARY) + " " + arguments + " >" + (scratch / "stdout").string() +
                              " 2>" + (scratch / "stderr").string();
  const int status = std::system(command.c_str());
  auto slurp = [](const std::filesystem::path& p) {
    std::stringstream s;
    s << std::ifstream(p).rdbuf();
    return s.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(scratch / "stdout"), slurp(scratch / "stderr")};
}

}  // namespace monovbi::testing
