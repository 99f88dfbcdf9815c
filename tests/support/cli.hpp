#pragma once
// Runs the monovbi command as a user would, with its stdout and stderr captured.

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/support/temp_files.hpp"

namespace monovbi::testing {

struct CliOutcome {
  int exit_code;
  std::string out, err;
};

/// The exit code of a shell command line (-1 if it did not exit).
inline int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// `monovbi ARGUMENTS`, its streams written to files in `scratch` (which must exist); run from
/// the folder `cwd` where one is given, as a user runs it from a project folder.
inline CliOutcome run_cli(const std::string& arguments, const std::filesystem::path& scratch,
                          const std::filesystem::path& cwd = {}) {
  const std::string in_folder = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  const int code = shell(in_folder + MONOVBI_BINARY + " " + arguments + " >" + (scratch / "stdout").string() + " 2>" +
                         (scratch / "stderr").string());
  return {code, read_text(scratch / "stdout"), read_text(scratch / "stderr")};
}

/// The same, the streams' files in this process's folder for them.
inline CliOutcome run_cli(const std::string& arguments) { return run_cli(arguments, process_dir("cli")); }

/// How many lines `text` has: an error message is one.
inline long line_count(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

}  // namespace monovbi::testing
