#pragma once
// Result files written whole or not at all, and the one error for a file that cannot be
// written (a full disk, an unwritable or missing folder): the command's exit code 5.

#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>

namespace monovbi {

/// A result that could not be written; what() names the file and the system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `path` whole or not at all: `write` fills PATH.partial, which is flushed, closed and
/// then renamed over PATH. On any failure the partial file is removed, PATH is left as it was,
/// and OutputError is thrown.
void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// `dir` and its parents made where missing; OutputError when they cannot be.
void make_output_directory(const std::filesystem::path& dir);

/// Removes `path` if it exists (an earlier run's file this run replaces or leaves out);
/// OutputError when it exists and cannot be removed.
void remove_output_file(const std::filesystem::path& path);

}  // namespace monovbi
