#pragma once
// What produced a result (docs/output.md, "Provenance"): the program and its source commit,
// the scenario file and a hash of its bytes, the overrides as given, and the settings the
// solver and the bridge model ran with.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/scenario/scenario.hpp"

namespace monovbi {

/// The project's version, from CMake's project(VERSION), e.g. "0.1.0".
[[nodiscard]] std::string_view program_version();

/// `git describe --always --dirty` of the source tree when it was configured; "unknown"
/// when it was no git checkout.
[[nodiscard]] std::string_view source_commit();

/// "monovbi 0.1.0 (commit 1a2b3c4d5e6f)", what `monovbi --version` prints.
[[nodiscard]] std::string version_line();

/// 64-bit FNV-1a of the bytes, as 16 lower-case hex digits: a fingerprint of an input
/// file, not a cryptographic hash.
[[nodiscard]] std::string fnv1a64_hex(std::string_view bytes);

/// fnv1a64_hex of the file's content; throws std::runtime_error when it cannot be read.
[[nodiscard]] std::string file_fnv1a64_hex(const std::filesystem::path& file);

/// summary.json's "provenance": `overrides` are the KEY=VALUE assignments as the user gave
/// them (--set, a sweep's fixed keys and case values), in order.
[[nodiscard]] nlohmann::ordered_json provenance_of(const Scenario& scenario, const std::vector<std::string>& overrides);

/// The same for a scenario read from tables in memory rather than a file (the Python
/// module's dict): `scenario_file` null, the hash that of the tables' TOML text.
[[nodiscard]] nlohmann::ordered_json provenance_of_tables(const Scenario& scenario, std::string_view toml_text,
                                                          const std::vector<std::string>& overrides);

}  // namespace monovbi
