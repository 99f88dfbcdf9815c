#pragma once
// Reading a TOML file (scenario, sweep, validation list) with a parse error reported as the
// project's one-line bad-input error: FILE:LINE:COLUMN: what.

#include <filesystem>
#include <system_error>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "app/scenario/scenario.hpp"

namespace monovbi {

/// The parsed file; throws ScenarioError naming the file, line and column on a syntax error,
/// and the file alone when there is none to read.
inline toml::table parse_toml_file(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::exists(file, error)) throw ScenarioError(file.string() + ": no such file");
  if (std::filesystem::is_directory(file, error)) throw ScenarioError(file.string() + ": a folder, not a file");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    if (where.line == 0)  // not opened (no permission to read it): there is no line to name
      throw ScenarioError(fmt::format("{}: {}", file.string(), e.description()));
    throw ScenarioError(fmt::format("{}:{}:{}: {}", file.string(), where.line, where.column, e.description()));
  }
}

}  // namespace monovbi
