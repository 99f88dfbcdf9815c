#pragma once
// The one CSV reading of every input file (measured profiles and spectrum tables here; measured
// records and other codes' histories in app/): fields split at commas and trimmed, numbers that
// fill their field, and rows of numbers under a fixed header.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace monovbi::csv {

/// s without its leading and trailing blanks (space, tab, carriage return).
std::string trimmed(std::string_view s);

/// The comma-separated fields of a line, each trimmed ("a, b," → "a", "b", "").
std::vector<std::string> split(std::string_view line);

/// The number (finite or not: "inf", "nan") that fills the whole field, or nullopt.
std::optional<double> number(std::string_view field);

/// A finite number filling the whole field, or nullopt.
std::optional<double> finite_number(std::string_view field);

struct NumberRow {
  int line;  ///< in the file, from 1
  std::vector<double> values;
};

/// The rows of finite numbers (a leading '+' allowed) under exactly this header line; blank
/// lines and a spreadsheet's UTF-8 byte-order mark are skipped. Throws std::invalid_argument
/// "FILE:LINE: reason" (or "FILE: reason" for the file as a whole).
std::vector<NumberRow> read_numbers(const std::filesystem::path& path, const std::vector<std::string_view>& header);

}  // namespace monovbi::csv
