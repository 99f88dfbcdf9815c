#pragma once
// Naming what is wrong in an input file: edit distances between key names, so that an
// unknown key that looks like a typo is reported with the key meant ("did you mean …?"),
// and the "FILE:LINE" of a TOML node. Used by every reader of app/ (scenario, sweep,
// validation file, measured records).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace monovbi {

/// Edit distance: insertions, deletions, substitutions and swaps of two neighbours.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// Whether `written` looks like a typo of `meant`: at most two edits, and at most a third of
/// the name (short names such as E and G are too close to one another to tell).
bool looks_like_typo(std::string_view written, std::string_view meant);

/// The candidate `written` looks most like a typo of, or "" when none does. With
/// `unit_suffix`, a candidate that is `written` plus a unit suffix ("sampling_rate" for
/// "sampling_rate_hz") counts as meant too.
std::string nearest_name(std::string_view written, const std::vector<std::string>& candidates,
                         bool unit_suffix = false);

/// "a.b.c" → ("a.b", "c"); a top-level key has an empty parent.
std::pair<std::string, std::string> split_key(const std::string& key);

/// "did you mean SUGGESTION?" or, without a suggestion, `otherwise`.
std::string did_you_mean(const std::string& suggestion, const std::string& otherwise);

/// "FILE:LINE" where the node has a source line, else "FILE".
std::string file_and_line(const std::string& file, const toml::node& node);

/// "WHERE: KEY = VALUE: problem": the one shape of an error about a value read from a file
/// (WHERE is "FILE", "FILE:LINE" or "FILE (--set)").
std::string key_value_error(const std::string& where, const std::string& key, const toml::node& node,
                            const std::string& problem);

/// "unknown key (did you mean SUGGESTION?)" or, without a suggestion, "unknown key (OTHERWISE)".
std::string unknown_key(const std::string& suggestion, const std::string& otherwise);

/// The first key of `table`, in its order, that is not among `allowed`, with its node;
/// nullopt when every key is allowed.
std::optional<std::pair<std::string, const toml::node*>> first_unknown_key(const toml::table& table,
                                                                          const std::vector<std::string>& allowed);

/// A node's value when it is of the kind asked for (a number: integer or float, finite or
/// not), or nullopt: when it is missing (null), or of another kind.
std::optional<double> number_value(const toml::node* node);
std::optional<std::int64_t> integer_value(const toml::node* node);
std::optional<std::string> string_value(const toml::node* node);

/// A value as one short line for an error message: strings quoted, floats in shortest form
/// with a decimal point (4.0),
/// tables and arrays of tables as "{…}" and "[[…]]".
std::string render_value(const toml::node& node);

/// "1.5 GiB", "820 MiB", "12 kiB": a size for an error message.
std::string readable_bytes(double bytes);

/// The largest measured record, profile or PSD table read (docs/reliability.md): its
/// numbers take about as much memory again as its text.
inline constexpr double kMaxMeasuredFileBytes = 512.0 * (1 << 20);

/// Throws ScenarioError "FILE:LINE: message": a CSV reader's error at a line of its file.
[[noreturn]] void fail_at(const std::filesystem::path& file, int line, const std::string& message);

/// Throws ScenarioError when `file` is larger than kMaxMeasuredFileBytes; `what` names it
/// ("measured file").
void check_file_size(const std::filesystem::path& file, const char* what);

/// Before a reader of model/ takes a CSV with a fixed header: a header column that looks
/// like a typo of an expected one is reported as "FILE:LINE: column 'vertcal': unknown column
/// (did you mean vertical?)". Any other header is left to the reader.
void check_csv_header_typos(const std::filesystem::path& file, const std::vector<std::string>& columns);

}  // namespace monovbi
