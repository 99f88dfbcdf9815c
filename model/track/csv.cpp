#include "model/track/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace monovbi::csv {

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return std::string(s.substr(first, s.find_last_not_of(" \t\r") - first + 1));
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> fields;
  for (std::size_t start = 0;;) {
    const auto comma = line.find(',', start);
    fields.push_back(trimmed(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

std::optional<double> number(std::string_view field) {
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<double> finite_number(std::string_view field) {
  const auto value = number(field);
  if (!value || !std::isfinite(*value)) return std::nullopt;
  return value;
}

std::vector<NumberRow> read_numbers(const std::filesystem::path& path, const std::vector<std::string_view>& header) {
  const std::string file = path.string();
  const std::string expected = fmt::format("{}", fmt::join(header, ","));
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot open the file for reading", file));
  std::string text;
  int line = 0;
  bool have_header = false;
  std::vector<NumberRow> rows;
  while (std::getline(in, text)) {
    ++line;
    std::string_view view = text;
    if (line == 1 && view.starts_with("\xEF\xBB\xBF")) view.remove_prefix(3);  // a spreadsheet's UTF-8 BOM
    if (trimmed(view).empty()) continue;
    const auto fields = split(view);
    if (!have_header) {
      if (!std::equal(fields.begin(), fields.end(), header.begin(), header.end()))
        throw std::invalid_argument(
            fmt::format("{}:{}: expected the header line '{}', found '{}'", file, line, expected, trimmed(view)));
      have_header = true;
      continue;
    }
    if (fields.size() != header.size())
      throw std::invalid_argument(fmt::format("{}:{}: expected {} comma-separated values ({}), found {}", file, line,
                                              header.size(), expected, fields.size()));
    NumberRow row{line, {}};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      std::string_view field = fields[i];
      if (field.starts_with('+')) field.remove_prefix(1);
      const auto value = field.empty() ? std::nullopt : number(field);
      if (!value)
        throw std::invalid_argument(
            fmt::format("{}:{}: column '{}': '{}' is not a number", file, line, header[i], fields[i]));
      if (!std::isfinite(*value))
        throw std::invalid_argument(
            fmt::format("{}:{}: column '{}': '{}' is not a finite number", file, line, header[i], fields[i]));
      row.values.push_back(*value);
    }
    rows.push_back(std::move(row));
  }
  if (!have_header)
    throw std::invalid_argument(fmt::format("{}: the file is empty; expected the header line '{}'", file, expected));
  return rows;
}

}  // namespace monovbi::csv
