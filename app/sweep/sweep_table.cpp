#include "app/sweep/sweep_table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "app/run/tyre_forces.hpp"

namespace monovbi {

namespace {

nlohmann::ordered_json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  try {
    return nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

/// "m/s^2" -> "_m_s2", so that a column name carries its unit and stays one word.
std::string unit_suffix(const nlohmann::ordered_json& units, const std::string& leaf) {
  if (!units.contains(leaf) || !units[leaf].is_string()) return "";
  std::string unit = "_";
  for (const char c : units[leaf].get<std::string>()) {
    if (c == '/') unit += '_';
    else if (c != '^') unit += c;
  }
  return unit;
}

void set(std::vector<std::optional<double>>& cells, std::size_t index, double value) {
  if (cells.size() <= index) cells.resize(index + 1);
  cells[index] = value;
}

/// Shortest text that reads back to the same double: identical files for identical results.
std::string number_cell(const std::optional<double>& value) { return value ? fmt::format("{}", *value) : ""; }

/// summary.json's tyres, one pair of columns per kind of force: tyres.radial_min_N, …
void add_tyre_extremes(ColumnSet& metrics, SweepRow& row, const nlohmann::ordered_json& tyres) {
  // Per kind, the extremes over every tyre (80 on a 4-car train; each tyre's own are in
  // summary.json): a negative cornering force is no tyre unloading.
  for (const TyreForce kind : {TyreForce::radial, TyreForce::lateral, TyreForce::longitudinal}) {
    double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
    for (const auto& [column, values] : tyres.items())
      if (tyre_force_of(column) == kind)
        lowest = std::min(lowest, values.value("min_N", lowest)), highest = std::max(highest, values.value("max_N", highest));
    if (std::isfinite(lowest)) set(row.metrics, metrics.index(fmt::format("tyres.{}_min_N", to_string(kind))), lowest);
    if (std::isfinite(highest)) set(row.metrics, metrics.index(fmt::format("tyres.{}_max_N", to_string(kind))), highest);
  }
}

}  // namespace

std::size_t ColumnSet::index(const std::string& name) {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it != names_.end()) return static_cast<std::size_t>(it - names_.begin());
  names_.push_back(name);
  return names_.size() - 1;
}

void SweepTable::add_summary(SweepRow& row, const nlohmann::ordered_json& summary) {
  const nlohmann::ordered_json units = summary.value("units", nlohmann::ordered_json::object());
  // Numeric leaves of a section, named by their path; bridge probes and vehicle bodies go
  // without the section's name (span1.mid.az_max_m_s2, car1.az_max_m_s2), as in history.csv.
  std::function<void(const nlohmann::ordered_json&, const std::string&)> walk =
      [&](const nlohmann::ordered_json& node, const std::string& prefix) {
        for (const auto& [name, value] : node.items()) {
          const std::string path = prefix.empty() ? name : prefix + "." + name;
          if (value.is_object()) walk(value, path);
          else if (value.is_number()) set(row.metrics, metrics.index(path + unit_suffix(units, name)), value.get<double>());
        }
      };
  for (const auto& [section, content] : summary.items()) {
    // The bridge model's description (its unknowns, modes) and what produced the case
    // (provenance: settings, not results) are in each case's summary.json.
    if (section == "units" || section == "column_units" || section == "bridge_model" || section == "provenance")
      continue;
    if (section == "scenario") {
      if (content.contains("duration_s")) set(row.metrics, metrics.index("duration_s"), content["duration_s"].get<double>());
    } else if (section == "solver") {
      for (const auto& [name, value] : content.items()) {
        if (!value.is_number()) continue;
        if (name == "wall_s") set(row.timings, timings.index("timing.solver_wall_s"), value.get<double>());
        else set(row.counters, counters.index("solver." + name), value.get<double>());
      }
    } else if (section == "tyres") {
      add_tyre_extremes(metrics, row, content);
    } else if (content.is_object()) {
      walk(content, section == "bridge" || section == "vehicles" ? "" : section);
    }
  }
  // How many kinds of limit the case left (its summary.json says which), after the peaks.
  if (const auto warnings = summary.find("warnings"); warnings != summary.end() && warnings->is_array())
    set(row.metrics, metrics.index("warnings.count"), static_cast<double>(warnings->size()));
}

SweepTable tabulate_sweep(const SweepDefinition& sweep, const std::filesystem::path& dir) {
  SweepTable table;
  table.keys = sweep.keys;
  for (const SweepCase& c : sweep.cases) {
    const std::filesystem::path folder = dir / "cases" / c.id;
    if (!std::filesystem::is_directory(folder))
      throw std::runtime_error(fmt::format("case {} has no folder {} (rerun with --resume)", c.id, folder.string()));
    const nlohmann::ordered_json record = read_json(folder / "case.json");
    SweepRow row{c.id, {}, record.at("status").get<std::string>(), record.value("message", ""), {}, {}, {}};
    for (const std::string& value : c.values) row.keys.push_back(display_value(value));
    if (row.status == kCaseOk) table.add_summary(row, read_json(folder / "summary.json"));
    if (record.contains("case_wall_s"))
      set(row.timings, table.timings.index("timing.case_wall_s"), record["case_wall_s"].get<double>());
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

void write_sweep_csv(std::ostream& out, const SweepTable& table) {
  std::vector<std::string> header{"case_id"};
  for (const std::string& key : table.keys) header.push_back(csv_cell(key));
  header.push_back("status");
  for (const auto* columns : {&table.metrics, &table.counters})
    for (const std::string& name : columns->names()) header.push_back(csv_cell(name));
  header.push_back("message");
  for (const std::string& name : table.timings.names()) header.push_back(csv_cell(name));
  fmt::print(out, "{}\n", fmt::join(header, ","));
  for (const SweepRow& row : table.rows) {
    std::vector<std::string> cells{row.id};
    for (const std::string& key : row.keys) cells.push_back(csv_cell(key));
    cells.push_back(row.status);
    auto numbers = [&cells](const std::vector<std::optional<double>>& values, std::size_t columns) {
      for (std::size_t j = 0; j < columns; ++j) cells.push_back(number_cell(j < values.size() ? values[j] : std::nullopt));
    };
    numbers(row.metrics, table.metrics.names().size());
    numbers(row.counters, table.counters.names().size());
    cells.push_back(csv_cell(row.message));
    numbers(row.timings, table.timings.names().size());
    fmt::print(out, "{}\n", fmt::join(cells, ","));
  }
}

Statistics statistics(const std::vector<double>& values) {
  Statistics s;
  s.count = values.size();
  if (values.empty()) return s;
  double sum = 0.0;
  for (const double x : values) sum += x;
  s.mean = sum / static_cast<double>(s.count);
  double squares = 0.0;  // two passes: no cancellation for large, close values
  for (const double x : values) squares += (x - s.mean) * (x - s.mean);
  s.standard_deviation = s.count > 1 ? std::sqrt(squares / static_cast<double>(s.count - 1))
                                     : std::numeric_limits<double>::quiet_NaN();
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

std::vector<SeedGroup> aggregate_over_seeds(const SweepTable& table) {
  const auto seed = std::find(table.keys.begin(), table.keys.end(), kSeedKey);
  if (seed == table.keys.end()) return {};
  const auto seed_column = static_cast<std::size_t>(seed - table.keys.begin());
  struct Collected {
    SeedGroup group;
    std::vector<std::vector<double>> values;  // per metric
  };
  std::vector<Collected> collected;
  const std::size_t metrics = table.metrics.names().size();
  for (const SweepRow& row : table.rows) {
    std::vector<std::string> keys = row.keys;
    keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(seed_column));
    auto it = std::find_if(collected.begin(), collected.end(), [&](const Collected& c) { return c.group.keys == keys; });
    if (it == collected.end()) {
      collected.push_back({SeedGroup{keys, 0, 0, {}}, std::vector<std::vector<double>>(metrics)});
      it = collected.end() - 1;
    }
    if (row.status != kCaseOk) {
      ++it->group.failed;
      continue;
    }
    ++it->group.ok;
    for (std::size_t j = 0; j < std::min(metrics, row.metrics.size()); ++j)
      if (row.metrics[j]) it->values[j].push_back(*row.metrics[j]);
  }
  std::vector<SeedGroup> groups;
  for (Collected& c : collected) {
    for (const auto& values : c.values) c.group.metrics.push_back(statistics(values));
    groups.push_back(std::move(c.group));
  }
  return groups;
}

void write_aggregate_csv(std::ostream& out, const SweepTable& table, const std::vector<SeedGroup>& groups) {
  std::vector<std::string> header;
  for (const std::string& key : table.keys)
    if (key != kSeedKey) header.push_back(csv_cell(key));
  header.insert(header.end(), {"cases_ok", "cases_failed"});
  for (const std::string& name : table.metrics.names())
    for (const char* statistic : {"mean", "std", "min", "max"}) header.push_back(csv_cell(name + "." + statistic));
  fmt::print(out, "{}\n", fmt::join(header, ","));
  for (const SeedGroup& group : groups) {
    std::vector<std::string> cells;
    for (const std::string& key : group.keys) cells.push_back(csv_cell(key));
    cells.push_back(std::to_string(group.ok));
    cells.push_back(std::to_string(group.failed));
    for (const Statistics& s : group.metrics) {
      const bool any = s.count > 0;
      cells.push_back(number_cell(any ? std::optional(s.mean) : std::nullopt));
      cells.push_back(number_cell(s.count > 1 ? std::optional(s.standard_deviation) : std::nullopt));
      cells.push_back(number_cell(any ? std::optional(s.min) : std::nullopt));
      cells.push_back(number_cell(any ? std::optional(s.max) : std::nullopt));
    }
    fmt::print(out, "{}\n", fmt::join(cells, ","));
  }
}

}  // namespace monovbi
