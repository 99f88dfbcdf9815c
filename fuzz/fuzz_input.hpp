#pragma once
// Shared by the fuzz targets: each input is written to a file in a private scratch folder
// (the readers take paths), and only the project's bad-input error may leave a reader.
// Anything else (another exception, a crash, a leak, a hang) is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace monovbi::fuzz {

/// The scratch folder of this process, made once: /tmp/monovbi-fuzz-<pid>/, removed at exit.
inline const std::filesystem::path& scratch() {
  // Never destroyed (reachable, so not a leak), so that the exit handler may still use it.
  static const std::filesystem::path* dir = [] {
    auto* d = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                        ("monovbi-fuzz-" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch(), ignored);
    });
    return d;
  }();
  return *dir;
}

/// Writes the bytes to `path` (replacing it) and returns the path.
inline std::filesystem::path write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace monovbi::fuzz
