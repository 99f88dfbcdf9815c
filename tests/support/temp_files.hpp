#pragma once
// Files a test writes, under the system's temporary folder in a folder of its process: ctest
// runs the tests of one file in parallel as separate processes, each rewriting its own files.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace monovbi::testing {

/// monovbi_TAG_PID in the temporary folder, created if absent; what it holds is kept.
inline std::filesystem::path process_dir(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("monovbi_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// `name` in process_dir(tag), removed: for an output a test expects to be written or not.
inline std::filesystem::path absent_path(const std::string& tag, const std::string& name) {
  const auto path = process_dir(tag) / name;
  std::filesystem::remove_all(path);
  return path;
}

/// The folder `name` in process_dir(tag), emptied.
inline std::filesystem::path fresh_dir(const std::string& tag, const std::string& name) {
  const auto dir = absent_path(tag, name);
  std::filesystem::create_directories(dir);
  return dir;
}

/// `text` written to `path`, which is returned.
inline std::filesystem::path write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

/// `text` written to the file `name` in process_dir(tag).
inline std::filesystem::path write_temp_file(const std::string& tag, const std::string& name, const std::string& text) {
  return write_text(process_dir(tag) / name, text);
}

/// process_dir(tag) for the files of one test file, named once.
struct ProcessFolder {
  std::string tag;
  [[nodiscard]] std::filesystem::path path() const { return process_dir(tag); }
  /// `text` written to the file `name` in it.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    return write_temp_file(tag, name, text);
  }
};

/// The bytes of `path` ("" if it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::stringstream text;
  text << std::ifstream(path, std::ios::binary).rdbuf();
  return text.str();
}

}  // namespace monovbi::testing
