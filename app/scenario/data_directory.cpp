#include "app/scenario/data_directory.hpp"

#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>

namespace monovbi {

namespace {

bool holds_data(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir / "scenarios", ec) && std::filesystem::is_directory(dir / "scripts", ec);
}

}  // namespace

std::filesystem::path executable_path() {
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error(fmt::format("cannot read /proc/self/exe: {}", ec.message()));
  return exe;
}

std::filesystem::path data_directory(const std::filesystem::path& executable, const std::filesystem::path& from_bindir) {
  const std::filesystem::path bindir = executable.parent_path();
  const std::filesystem::path marker = bindir / kDataDirectoryMarker;
  if (std::ifstream in(marker); in) {
    std::string line;
    std::getline(in, line);
    const std::filesystem::path named = (bindir / line).lexically_normal();  // an absolute line replaces bindir
    if (!holds_data(named))
      throw std::runtime_error(fmt::format("{} names {}, which holds no scenarios/ and scripts/", marker.string(),
                                           named.string()));
    return named;
  }
  const std::filesystem::path installed = (bindir / from_bindir).lexically_normal();
  if (!holds_data(installed))
    throw std::runtime_error(fmt::format("monovbi's data files (scenarios/, scripts/) not found: no {} and no {}",
                                         marker.string(), installed.string()));
  return installed;
}

std::filesystem::path data_directory() { return data_directory(executable_path(), MONOVBI_DATA_FROM_BINDIR); }

}  // namespace monovbi
