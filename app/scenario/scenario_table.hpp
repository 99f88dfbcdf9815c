#pragma once
// load_scenario from a TOML table already in memory (the Python module's dictionaries):
// the same overrides and validation as from a file, with `file` naming the source in errors
// and serving as the base of relative paths.

#include <filesystem>
#include <vector>

#include <toml++/toml.h>

#include "app/scenario/scenario.hpp"

namespace monovbi {

Scenario load_scenario(toml::table root, const std::filesystem::path& file, const std::vector<Override>& overrides = {},
                       bool allow_large_output = false);

/// The table of scenario `file` with `overrides` applied as load_scenario applies them (an
/// override in one unit replacing the file's value in the other), and the file's relative
/// paths made absolute, so that the table written elsewhere is the same scenario.
toml::table overridden_table(const std::filesystem::path& file, const std::vector<Override>& overrides);

}  // namespace monovbi
