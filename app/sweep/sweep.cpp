#include "app/sweep/sweep.hpp"
#include "app/scenario/input_keys.hpp"
#include "app/scenario/toml_file.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace monovbi {

namespace {

/// More cases than this is almost surely a mistake (and would not fit one folder well).
constexpr std::size_t kMaxCases = 1'000'000;

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04X}", static_cast<int>(c));
        else out += c;
    }
  }
  return out + '"';
}

/// A value as TOML text that parses back to the same value and type (a float keeps its
/// decimal point, so an override of a float key stays a float).
std::string toml_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return quoted(s->get());
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* f = node.as_floating_point()) {
    const double x = f->get();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    std::string text = fmt::format("{}", x);  // shortest text that reads back exactly
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
  }
  if (const auto* a = node.as_array()) {
    std::vector<std::string> items;
    for (const toml::node& item : *a) items.push_back(toml_text(item));
    return "[" + fmt::format("{}", fmt::join(items, ", ")) + "]";
  }
  if (const auto* t = node.as_table()) {
    std::vector<std::string> items;
    for (const auto& [name, value] : *t) items.push_back(quoted(std::string(name.str())) + " = " + toml_text(value));
    return "{" + fmt::format("{}", fmt::join(items, ", ")) + "}";
  }
  std::ostringstream out;  // dates and times
  node.visit([&out](const auto& n) { out << n; });
  return out.str();
}

/// A scenario key and its value somewhere in the sweep file.
struct Leaf {
  std::string key;
  const toml::node* node;
  std::size_t line;
};

std::size_t line_of(const toml::node& node) { return node.source().begin.line; }

/// The leaves under a table as dotted keys ("vehicle.speed_kmh"), in the file's order
/// (toml++ iterates a table by key name).
std::vector<Leaf> leaves(const toml::table& table) {
  std::vector<Leaf> out;
  auto walk = [&out](auto& self, const toml::table& t, const std::string& prefix) -> void {
    for (const auto& [name, node] : t) {
      const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
      if (const toml::table* sub = node.as_table()) self(self, *sub, key);
      else out.push_back({key, &node, line_of(node)});
    }
  };
  walk(walk, table, "");
  std::stable_sort(out.begin(), out.end(), [](const Leaf& a, const Leaf& b) {
    const auto& pa = a.node->source().begin;
    const auto& pb = b.node->source().begin;
    return std::pair(pa.line, pa.column) < std::pair(pb.line, pb.column);
  });
  return out;
}

/// One axis of the cartesian product: its keys and, per entry, one TOML text per key.
struct Dimension {
  std::size_t line;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> entries;
};

class SweepReader {
 public:
  explicit SweepReader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(std::size_t line, const std::string& what, const std::string& problem) const {
    throw ScenarioError(fmt::format("{}:{}: {}: {}", file_.string(), line, what, problem));
  }

  /// Each scenario key may be set in one place only: [set], one grid key, one paired list
  /// or the [[case]] list.
  void claim(const Leaf& leaf, const std::string& place) {
    const auto [it, fresh] = owners_.try_emplace(leaf.key, Owner{place, leaf.line});
    if (!fresh && it->second.place != place)
      fail(leaf.line, place + "." + leaf.key,
           fmt::format("key given twice (also in {} at line {})", it->second.place, it->second.line));
    if (!fresh && place != "case")
      fail(leaf.line, place + "." + leaf.key, fmt::format("key given twice (also at line {})", it->second.line));
  }

  /// Where a scenario key is set in the sweep file: ("grid", its line), or ("", 0) if nowhere.
  [[nodiscard]] std::pair<std::string, std::size_t> owner_of(const std::string& key) const {
    const auto it = owners_.find(key);
    if (it == owners_.end()) return {"", 0};
    return {it->second.place, it->second.line};
  }

  /// A non-empty array of values for one key.
  const toml::array& values(const Leaf& leaf, const std::string& place) const {
    const toml::array* array = leaf.node->as_array();
    if (!array) fail(leaf.line, place + "." + leaf.key + " = " + toml_text(*leaf.node), "expected a list of values");
    if (array->empty()) fail(leaf.line, place + "." + leaf.key + " = []", "an empty list gives no cases");
    return *array;
  }

 private:
  struct Owner {
    std::string place;
    std::size_t line;
  };
  std::filesystem::path file_;
  std::map<std::string, Owner> owners_;
};

void read_grid(SweepReader& reader, const toml::node& node, std::vector<Dimension>& dimensions) {
  const toml::table* grid = node.as_table();
  if (!grid) reader.fail(line_of(node), "grid", "expected a table of key = [values]");
  const std::vector<Leaf> keys = leaves(*grid);
  if (keys.empty()) reader.fail(line_of(node), "grid", "empty grid (no keys): nothing to sweep");
  for (const Leaf& leaf : keys) {
    reader.claim(leaf, "grid");
    Dimension d{leaf.line, {leaf.key}, {}};
    for (const toml::node& value : reader.values(leaf, "grid")) d.entries.push_back({toml_text(value)});
    dimensions.push_back(std::move(d));
  }
}

void read_paired(SweepReader& reader, const toml::node& node, std::vector<Dimension>& dimensions) {
  const toml::array* blocks = node.as_array();
  if (!blocks || !blocks->is_array_of_tables())
    reader.fail(line_of(node), "paired", "expected [[paired]] tables of key = [values] of equal length");
  for (const toml::node& block : *blocks) {
    const std::vector<Leaf> keys = leaves(*block.as_table());
    if (keys.empty()) reader.fail(line_of(block), "paired", "empty [[paired]] table (no keys): nothing to sweep");
    Dimension d{keys.front().line, {}, {}};
    const std::size_t length = reader.values(keys.front(), "paired").size();
    d.entries.resize(length);
    for (const Leaf& leaf : keys) {
      reader.claim(leaf, "paired");
      const toml::array& values = reader.values(leaf, "paired");
      if (values.size() != length)
        reader.fail(leaf.line, "paired." + leaf.key,
                    fmt::format("{} value(s) here, {} in paired.{} (line {}): paired lists vary together and "
                                "need equal lengths", values.size(), length, keys.front().key, keys.front().line));
      d.keys.push_back(leaf.key);
      for (std::size_t j = 0; j < length; ++j) d.entries[j].push_back(toml_text(values[j]));
    }
    dimensions.push_back(std::move(d));
  }
}

/// [[case]] tables: one dimension whose entries may each set different keys.
void read_cases(SweepReader& reader, const toml::node& node, std::vector<Dimension>& dimensions) {
  const toml::array* cases = node.as_array();
  if (!cases || cases->empty() || !cases->is_array_of_tables())
    reader.fail(line_of(node), "case", "expected [[case]] tables of key = value");
  Dimension d{line_of(cases->front()), {}, {}};
  std::vector<std::vector<Leaf>> per_case;
  for (const toml::node& c : *cases) {
    per_case.push_back(leaves(*c.as_table()));
    std::map<std::string, std::size_t> in_this_case;
    for (const Leaf& leaf : per_case.back()) {
      if (const auto [it, fresh] = in_this_case.try_emplace(leaf.key, leaf.line); !fresh)
        reader.fail(leaf.line, "case." + leaf.key, fmt::format("key given twice (also at line {})", it->second));
      reader.claim(leaf, "case");
      if (std::find(d.keys.begin(), d.keys.end(), leaf.key) == d.keys.end()) d.keys.push_back(leaf.key);
    }
  }
  for (const auto& set : per_case) {
    std::vector<std::string> entry(d.keys.size());
    for (const Leaf& leaf : set)
      entry[std::find(d.keys.begin(), d.keys.end(), leaf.key) - d.keys.begin()] = toml_text(*leaf.node);
    d.entries.push_back(std::move(entry));
  }
  dimensions.push_back(std::move(d));
}

}  // namespace

std::vector<Override> SweepDefinition::overrides(const SweepCase& c) const {
  std::vector<Override> all = fixed;
  for (std::size_t k = 0; k < keys.size(); ++k)
    if (!c.values[k].empty()) all.push_back({keys[k], c.values[k]});
  return all;
}

std::string display_value(const std::string& toml_text) {
  if (toml_text.size() < 2 || toml_text.front() != '"') return toml_text;
  try {
    return toml::parse("v = " + toml_text)["v"].value<std::string>().value_or(toml_text);
  } catch (const toml::parse_error&) {
    return toml_text;
  }
}

SweepDefinition load_sweep(const std::filesystem::path& file) {
  const toml::table root = parse_toml_file(file);
  SweepReader reader(file);
  SweepDefinition sweep;
  sweep.file = file;
  std::vector<Dimension> dimensions;
  // In the file's order, so that "given twice" points at the later place.
  std::vector<std::pair<std::string, const toml::node*>> sections;
  for (const auto& [name, node] : root) sections.emplace_back(std::string(name.str()), &node);
  std::stable_sort(sections.begin(), sections.end(),
                   [](const auto& a, const auto& b) { return line_of(*a.second) < line_of(*b.second); });
  // Unknown keys first, before any value is read.
  static const std::vector<std::string> known = {"scenario", "set", "grid", "paired", "case"};
  for (const auto& [key, node_pointer] : sections)
    if (std::find(known.begin(), known.end(), key) == known.end())
      reader.fail(line_of(*node_pointer), key,
                  unknown_key(nearest_name(key, known), "expected scenario, set, grid, paired, case; see docs/sweep.md"));
  for (const auto& [key, node_pointer] : sections) {
    const toml::node& node = *node_pointer;
    if (key == "scenario") {
      const auto path = node.value<std::string>();
      if (!path || path->empty()) reader.fail(line_of(node), "scenario", "expected the base scenario's path (a string)");
      sweep.scenario = std::filesystem::path(*path).is_absolute() ? std::filesystem::path(*path)
                                                                  : file.parent_path() / *path;
      std::error_code error;  // a path the system cannot look up (too long, …) is bad input too
      const bool found = std::filesystem::is_regular_file(sweep.scenario, error);
      const bool absent =
          !error || error == std::errc::no_such_file_or_directory || error == std::errc::not_a_directory;
      if (!found)
        reader.fail(line_of(node), fmt::format("scenario = {}", quoted(*path)),
                    absent ? fmt::format("no such file ({}; relative paths start at the sweep file's folder)",
                                         sweep.scenario.string())
                           : fmt::format("cannot be read: {}", error.message()));
    } else if (key == "set") {
      if (!node.is_table()) reader.fail(line_of(node), "set", "expected a table of key = value");
      for (const Leaf& leaf : leaves(*node.as_table())) {
        reader.claim(leaf, "set");
        sweep.fixed.push_back({leaf.key, toml_text(*leaf.node)});
      }
    } else if (key == "grid") {
      read_grid(reader, node, dimensions);
    } else if (key == "paired") {
      read_paired(reader, node, dimensions);
    } else if (key == "case") {
      read_cases(reader, node, dimensions);
    }
  }
  if (sweep.scenario.empty()) reader.fail(1, "scenario", "missing (required: the base scenario's path)");
  if (dimensions.empty()) reader.fail(1, "grid", "nothing to sweep: give [grid], [[paired]] or [[case]]");
  std::stable_sort(dimensions.begin(), dimensions.end(),
                   [](const Dimension& a, const Dimension& b) { return a.line < b.line; });

  std::size_t count = 1;
  for (const Dimension& d : dimensions) {
    count *= d.entries.size();
    if (count > kMaxCases) reader.fail(d.line, d.keys.front(), fmt::format("more than {} cases", kMaxCases));
    sweep.keys.insert(sweep.keys.end(), d.keys.begin(), d.keys.end());
  }
  const std::size_t width = std::max<std::size_t>(4, std::to_string(count - 1).size());
  for (std::size_t i = 0; i < count; ++i) {
    SweepCase c{fmt::format("{:0{}}", i, width), {}};
    std::size_t rest = i, stride = count;
    for (const Dimension& d : dimensions) {  // mixed radix: the first dimension varies slowest
      stride /= d.entries.size();
      const auto& entry = d.entries[rest / stride];
      rest %= stride;
      c.values.insert(c.values.end(), entry.begin(), entry.end());
    }
    sweep.cases.push_back(std::move(c));
  }
  for (const SweepCase& c : sweep.cases) {
    try {
      (void)load_scenario(sweep.scenario, sweep.overrides(c));
    } catch (const ScenarioError& e) {
      // An error about a key this file sets names the line that sets it.
      const auto [place, line] = reader.owner_of(e.overridden_key());
      if (line > 0)
        throw ScenarioError(fmt::format("{}:{}: {}.{}: case {}: {}", file.string(), line, place, e.overridden_key(), c.id,
                                        e.what()));
      throw ScenarioError(fmt::format("{}: case {}: {}", file.string(), c.id, e.what()));
    }
  }
  return sweep;
}

}  // namespace monovbi
