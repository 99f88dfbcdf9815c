#include "app/scenario/input_keys.hpp"
#include "app/scenario/scenario.hpp"
#include "model/track/csv.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace monovbi {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Optimal string alignment: the rows i-2, i-1 and i of the distance matrix.
  std::vector<std::size_t> before(b.size() + 1), previous(b.size() + 1), row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      row[j] = std::min({previous[j] + 1, row[j - 1] + 1, previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) row[j] = std::min(row[j], before[j - 2] + 1);
    }
    std::swap(before, previous);
    std::swap(previous, row);
  }
  return previous[b.size()];
}

bool looks_like_typo(std::string_view written, std::string_view meant) {
  if (written.size() < 3 || meant.size() < 3 || written == meant) return false;
  // Names far apart in length cannot be within two edits: skip the quadratic distance.
  if (std::max(written.size(), meant.size()) - std::min(written.size(), meant.size()) > 2) return false;
  const std::size_t distance = edit_distance(written, meant);
  return distance <= 2 && 3 * distance <= std::max(written.size(), meant.size());
}

std::string nearest_name(std::string_view written, const std::vector<std::string>& candidates, bool unit_suffix) {
  if (unit_suffix && written.size() >= 2)
    for (const std::string& candidate : candidates)
      if (candidate.size() > written.size() + 1 && candidate.starts_with(written) && candidate[written.size()] == '_')
        return candidate;
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const std::string& candidate : candidates) {
    if (!looks_like_typo(written, candidate)) continue;
    if (const std::size_t d = edit_distance(written, candidate); d < best_distance) best = candidate, best_distance = d;
  }
  return best;
}

std::pair<std::string, std::string> split_key(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  if (dot == std::string::npos) return {"", key};
  return {key.substr(0, dot), key.substr(dot + 1)};
}

std::string did_you_mean(const std::string& suggestion, const std::string& otherwise) {
  return suggestion.empty() ? otherwise : "did you mean " + suggestion + "?";
}

std::string file_and_line(const std::string& file, const toml::node& node) {
  const auto line = node.source().begin.line;
  return line > 0 ? fmt::format("{}:{}", file, line) : file;
}

std::string key_value_error(const std::string& where, const std::string& key, const toml::node& node,
                            const std::string& problem) {
  return fmt::format("{}: {} = {}: {}", where, key, render_value(node), problem);
}

std::string unknown_key(const std::string& suggestion, const std::string& otherwise) {
  return "unknown key (" + did_you_mean(suggestion, otherwise) + ")";
}

std::optional<std::pair<std::string, const toml::node*>> first_unknown_key(const toml::table& table,
                                                                          const std::vector<std::string>& allowed) {
  for (const auto& [key, node] : table)
    if (std::find(allowed.begin(), allowed.end(), key.str()) == allowed.end())
      return std::pair{std::string(key.str()), &node};
  return std::nullopt;
}

std::optional<double> number_value(const toml::node* node) {
  if (!node) return std::nullopt;
  // toml++ declines an integer that a double cannot hold exactly; a number it is all the same,
  // and the range checks that follow reject it with its key.
  if (const auto* integer = node->as_integer()) return static_cast<double>(integer->get());
  if (const auto* floating = node->as_floating_point()) return floating->get();
  return std::nullopt;
}

std::optional<std::int64_t> integer_value(const toml::node* node) {
  if (!node || !node->is_integer()) return std::nullopt;
  return node->value<std::int64_t>();
}

std::optional<std::string> string_value(const toml::node* node) {
  if (!node || !node->is_string()) return std::nullopt;
  return node->value<std::string>();
}

std::string render_value(const toml::node& node) {
  if (const auto* s = node.as_string()) return '"' + s->get() + '"';
  if (const auto* x = node.as_floating_point()) {
    // Shortest form, still a float as written: "cars = 4.0: expected an integer", not "= 4".
    std::string text = fmt::format("{}", x->get());
    if (text.find_first_of(".en") == std::string::npos) text += ".0";  // not 1e+20, inf, nan
    return text;
  }
  if (node.is_table()) return "{…}";
  if (const auto* a = node.as_array()) {
    if (a->empty()) return "[]";
    if (a->is_array_of_tables()) return "[[…]]";
    std::vector<std::string> items;  // one line, each item as TOML writes it: [ 25.0, nan ]
    for (const toml::node& item : *a) {
      if (item.is_array() || item.is_table()) {
        items.push_back(render_value(item));
      } else {
        std::ostringstream text;
        item.visit([&text](const auto& n) { text << n; });
        items.push_back(text.str());
      }
    }
    return fmt::format("[ {} ]", fmt::join(items, ", "));
  }
  std::ostringstream out;
  node.visit([&out](const auto& n) { out << n; });
  std::string text = out.str();
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

std::string readable_bytes(double bytes) {
  if (bytes >= 1024.0 * 1024 * 1024 * 1024) return fmt::format("{:.3g} TiB", bytes / (1024.0 * 1024 * 1024 * 1024));
  if (bytes >= 1024.0 * 1024 * 1024) return fmt::format("{:.3g} GiB", bytes / (1024.0 * 1024 * 1024));
  if (bytes >= 1024.0 * 1024) return fmt::format("{:.3g} MiB", bytes / (1024.0 * 1024));
  return fmt::format("{:.3g} kiB", bytes / 1024.0);
}

void fail_at(const std::filesystem::path& file, int line, const std::string& message) {
  throw ScenarioError(fmt::format("{}:{}: {}", file.string(), line, message));
}

void check_file_size(const std::filesystem::path& file, const char* what) {
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  if (error || static_cast<double>(size) <= kMaxMeasuredFileBytes) return;
  throw ScenarioError(fmt::format("{}: a {} of {}, more than the {} allowed (its numbers would take ≈ {} of memory "
                                  "more); cut it to the time or stations the run needs",
                                  file.string(), what, readable_bytes(static_cast<double>(size)),
                                  readable_bytes(kMaxMeasuredFileBytes), readable_bytes(static_cast<double>(size))));
}

void check_csv_header_typos(const std::filesystem::path& file, const std::vector<std::string>& columns) {
  std::ifstream in(file);
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (line == 1 && text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);  // a spreadsheet's UTF-8 BOM
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    for (const std::string& field : csv::split(text)) {
      if (std::find(columns.begin(), columns.end(), field) != columns.end()) continue;
      if (const std::string meant = nearest_name(field, columns, true); !meant.empty())
        throw ScenarioError(
            fmt::format("{}:{}: column '{}': unknown column (did you mean {}?)", file.string(), line, field, meant));
    }
    return;  // the header line only
  }
}

}  // namespace monovbi
