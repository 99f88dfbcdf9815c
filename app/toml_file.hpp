#pragma once
// Reading a TOML file (scenario, sweep, validation list) with a parse error reported as the
// project's one-line bad-input error: FILE:LINE:COLUMN: what.

#include <filesystem>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "app/scenario.hpp"

namespace monovbi {

/// The parsed file; throws ScenarioError naming the file, line and column on a syntax error.
inline toml::table parse_toml_file(const std::filesystem::path& file) {
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& error) {
    const auto& where = error.source().begin;
    throw ScenarioError(fmt::format("{}:{}:{}: {}", file.string(), where.line, where.column, error.description()));
  }
}

}  // namespace monovbi
