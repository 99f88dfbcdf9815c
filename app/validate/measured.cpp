#include "app/validate/measured.hpp"
#include "app/scenario/input_keys.hpp"
#include "app/scenario/toml_file.hpp"
#include "model/track/csv.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <limits>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

namespace monovbi {

namespace {

double number_at(const std::filesystem::path& file, int line, const std::string& what, const std::string& field) {
  const auto value = csv::finite_number(field);
  if (!value) fail_at(file, line, fmt::format("{}: '{}' is not a finite number", what, field));
  return *value;
}

/// SI factor of a unit, with the quantity it measures.
struct UnitFactor {
  Quantity quantity;
  double factor;
};
const std::map<std::string, UnitFactor>& units() {
  static const std::map<std::string, UnitFactor> table = {
      {"m/s^2", {Quantity::acceleration, 1.0}},
      {"m/s2", {Quantity::acceleration, 1.0}},
      {"mm/s^2", {Quantity::acceleration, 1e-3}},
      {"g", {Quantity::acceleration, 9.80665}},
      {"m", {Quantity::displacement, 1.0}},
      {"mm", {Quantity::displacement, 1e-3}},
      {"N", {Quantity::force, 1.0}},
      {"kN", {Quantity::force, 1e3}},
  };
  return table;
}

/// The SI factor of `unit` for `channel`; fails when the unit is unknown or measures
/// another quantity than the channel.
double unit_factor(const std::filesystem::path& file, int line, const std::string& channel, const std::string& unit) {
  const auto it = units().find(unit);
  if (it == units().end())
    fail_at(file, line, fmt::format("unit '{}' is not one of m/s^2, m/s2, mm/s^2, g, m, mm, N, kN", unit));
  if (it->second.quantity != quantity_of(channel))
    fail_at(
        file, line,
        fmt::format("unit '{}' does not fit channel '{}' (expected {})", unit, channel, si_unit(quantity_of(channel))));
  return it->second.factor;
}

void check_channel(const std::filesystem::path& file, int line, const std::string& channel) {
  const bool ok = !channel.empty() && channel.find_first_of(" \t\"'") == std::string::npos && channel != "t";
  if (!ok) fail_at(file, line, fmt::format("channel '{}' is not a history.csv column name", channel));
}

struct Lines {
  std::vector<std::pair<int, std::string>> data;            ///< non-comment, non-empty lines
  std::map<std::string, std::pair<int, std::string>> meta;  ///< "# key = value" of known keys
};

Lines read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the measured file", file.string()));
  check_file_size(file, "measured file");
  static const std::set<std::string> known = {"sampling_rate_hz", "t0_s", "speed_kmh", "unit"};
  Lines lines;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    const std::string line = csv::trimmed(text);
    if (line.empty()) continue;
    if (line.front() == '#') {
      const auto eq = line.find('=');
      if (eq == std::string::npos) continue;
      const std::string key = csv::trimmed(std::string_view(line).substr(1, eq - 1));
      if (!known.count(key)) {  // free text, unless it looks like a typo of a known key
        const std::string meant = nearest_name(key, {known.begin(), known.end()}, true);
        if (!meant.empty())
          fail_at(file, number, fmt::format("# {} = {}: unknown key (did you mean {}?)", key,
                                            csv::trimmed(std::string_view(line).substr(eq + 1)), meant));
        continue;
      }
      if (lines.meta.count(key)) fail_at(file, number, fmt::format("'{}' given twice", key));
      lines.meta[key] = {number, csv::trimmed(std::string_view(line).substr(eq + 1))};
      continue;
    }
    lines.data.emplace_back(number, line);
  }
  return lines;
}

PeakTable read_peak_table(const std::filesystem::path& file, const Lines& lines) {
  if (lines.data.empty()) fail_at(file, 1, "no header line (expected speed_kmh,channel,value,unit[,tolerance])");
  const auto& [header_line, header_text] = lines.data.front();
  const std::vector<std::string> header = csv::split(header_text);
  std::map<std::string, std::size_t> at;
  for (std::size_t j = 0; j < header.size(); ++j) {
    static const std::set<std::string> allowed = {"speed_kmh", "channel", "value", "unit", "tolerance"};
    if (!allowed.count(header[j])) {
      const std::string meant = nearest_name(header[j], {allowed.begin(), allowed.end()}, true);
      if (!meant.empty())
        fail_at(file, header_line, fmt::format("column '{}': unknown column (did you mean {}?)", header[j], meant));
      fail_at(file, header_line,
              fmt::format("column '{}' is not one of speed_kmh, channel, value, unit, tolerance "
                          "(a time history needs a '# sampling_rate_hz = …' line)",
                          header[j]));
    }
    if (!at.emplace(header[j], j).second) fail_at(file, header_line, fmt::format("column '{}' given twice", header[j]));
  }
  for (const char* required : {"speed_kmh", "channel", "value", "unit"})
    if (!at.count(required)) fail_at(file, header_line, fmt::format("column '{}' is missing", required));
  PeakTable table{file, {}};
  for (std::size_t k = 1; k < lines.data.size(); ++k) {
    const auto& [line, text] = lines.data[k];
    const std::vector<std::string> f = csv::split(text);
    if (f.size() != header.size())
      fail_at(file, line, fmt::format("{} fields, expected {} ('{}')", f.size(), header.size(), text));
    PeakRow row;
    row.line = line;
    row.speed_kmh = number_at(file, line, "speed_kmh", f[at["speed_kmh"]]);
    if (!(row.speed_kmh > 0)) fail_at(file, line, fmt::format("speed_kmh: {} must be positive", f[at["speed_kmh"]]));
    row.channel = f[at["channel"]];
    check_channel(file, line, row.channel);
    const double factor = unit_factor(file, line, row.channel, f[at["unit"]]);
    row.value = factor * number_at(file, line, "value", f[at["value"]]);
    if (at.count("tolerance") && !f[at["tolerance"]].empty()) {
      const double tolerance = number_at(file, line, "tolerance", f[at["tolerance"]]);
      if (tolerance < 0) fail_at(file, line, fmt::format("tolerance: {} must not be negative", f[at["tolerance"]]));
      row.tolerance = factor * tolerance;
    }
    table.rows.push_back(row);
  }
  if (table.rows.empty()) fail_at(file, header_line, "the table has no rows");
  return table;
}

MeasuredHistory read_history(const std::filesystem::path& file, const Lines& lines) {
  MeasuredHistory h;
  h.file = file;
  auto meta_number = [&](const std::string& key) -> std::optional<double> {
    const auto it = lines.meta.find(key);
    if (it == lines.meta.end()) return std::nullopt;
    return number_at(file, it->second.first, key, it->second.second);
  };
  h.sample_rate_hz = *meta_number("sampling_rate_hz");
  if (!(h.sample_rate_hz > 0))
    fail_at(file, lines.meta.at("sampling_rate_hz").first,
            fmt::format("sampling_rate_hz: {} must be positive", h.sample_rate_hz));
  h.t0 = meta_number("t0_s").value_or(0.0);
  h.speed_kmh = meta_number("speed_kmh");
  if (h.speed_kmh && !(*h.speed_kmh > 0))
    fail_at(file, lines.meta.at("speed_kmh").first, fmt::format("speed_kmh: {} must be positive", *h.speed_kmh));
  const std::string unit = lines.meta.count("unit") ? lines.meta.at("unit").second : "m/s^2";
  const int unit_line = lines.meta.count("unit") ? lines.meta.at("unit").first : 0;
  if (lines.data.empty()) fail_at(file, 1, "no header line of channel names");
  h.header_line = lines.data.front().first;
  h.channels = csv::split(lines.data.front().second);
  std::vector<double> factors;
  std::set<std::string> seen;
  for (const std::string& channel : h.channels) {
    check_channel(file, h.header_line, channel);
    if (!seen.insert(channel).second) fail_at(file, h.header_line, fmt::format("channel '{}' given twice", channel));
    factors.push_back(unit_factor(file, unit_line ? unit_line : h.header_line, channel, unit));
  }
  h.values.assign(h.channels.size(), {});
  for (std::size_t k = 1; k < lines.data.size(); ++k) {
    const auto& [line, text] = lines.data[k];
    const std::vector<std::string> f = csv::split(text);
    if (f.size() != h.channels.size())
      fail_at(file, line, fmt::format("{} fields, expected {} ('{}')", f.size(), h.channels.size(), text));
    for (std::size_t j = 0; j < f.size(); ++j)
      h.values[j].push_back(factors[j] * number_at(file, line, h.channels[j], f[j]));
  }
  if (h.values.front().size() < 2) fail_at(file, h.header_line, "a time history needs at least two samples");
  return h;
}

/// "FILE:LINE: case[N].KEY = VALUE: problem".
[[noreturn]] void fail_case_key(const std::string& file, const std::string& where, const std::string& key,
                                const toml::node& node, const std::string& problem) {
  throw ScenarioError(key_value_error(file_and_line(file, node), where + "." + key, node, problem));
}

template <class T>
T table_value(const toml::table& table, const std::string& key, const std::string& file, const std::string& where,
              const char* expected) {
  const toml::node* node = table.get(key);
  if constexpr (std::is_same_v<T, double>) {
    if (const auto x = number_value(node); x && std::isfinite(*x)) return *x;
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (auto s = string_value(node)) return std::move(*s);
  } else {
    if (const auto n = integer_value(node);
        n && *n >= std::numeric_limits<T>::min() && *n <= std::numeric_limits<T>::max())
      return static_cast<T>(*n);
  }
  fail_case_key(file, where, key, *node, fmt::format("expected {}", expected));
}

std::pair<double, double> number_pair(const toml::table& table, const std::string& key, const std::string& file,
                                      const std::string& where) {
  const toml::node& node = *table.get(key);
  const toml::array* array = node.as_array();
  auto finite = [&](std::size_t i) {
    const auto value = number_value(array->get(i));
    return value && std::isfinite(*value);
  };
  if (!array || array->size() != 2 || !finite(0) || !finite(1))
    fail_case_key(file, where, key, node, "expected two finite numbers [low, high]");
  return {*number_value(array->get(0)), *number_value(array->get(1))};
}

}  // namespace

Quantity quantity_of(const std::string& channel) {
  auto ends_with = [&](const char* suffix) { return channel.ends_with(suffix); };
  if (ends_with(".az") || ends_with(".ay")) return Quantity::acceleration;
  if (ends_with(".uz") || ends_with(".uy")) return Quantity::displacement;
  return Quantity::force;
}

const char* si_unit(Quantity quantity) {
  switch (quantity) {
    case Quantity::acceleration:
      return "m/s^2";
    case Quantity::displacement:
      return "m";
    case Quantity::force:
      return "N";
  }
  return "";
}

const char* to_string(Processing::Metric metric) { return metric == Processing::Metric::peak ? "peak" : "rms"; }

MeasuredRecord read_measured(const std::filesystem::path& file) {
  const Lines lines = read_lines(file);
  if (lines.meta.count("sampling_rate_hz")) return read_history(file, lines);
  for (const char* key : {"t0_s", "speed_kmh", "unit"})
    if (lines.meta.count(key))
      fail_at(file, lines.meta.at(key).first,
              fmt::format("'{}' belongs to a time history, which needs a '# sampling_rate_hz = …' line", key));
  return read_peak_table(file, lines);
}

void check_processing(const Processing& p, const std::string& where) {
  if (!std::isfinite(p.band_low_hz) || !std::isfinite(p.band_high_hz) || p.band_low_hz < 0 || p.band_high_hz < 0 ||
      (p.band_high_hz > 0 && p.band_low_hz >= p.band_high_hz))
    throw ScenarioError(fmt::format("{}: band [{:g}, {:g}] Hz must be increasing, non-negative edges (0: none)", where,
                                    p.band_low_hz, p.band_high_hz));
  if (p.filter_order < 1 || p.filter_order > 12)
    throw ScenarioError(fmt::format("{}: filter order {} must be 1–12", where, p.filter_order));
  if (!(p.window.start >= 0) || !std::isfinite(p.window.start) ||
      (p.window.end && !(std::isfinite(*p.window.end) && *p.window.end > p.window.start)))
    throw ScenarioError(fmt::format("{}: window [{:g}, {:g}] s must be increasing and start at t ≥ 0", where,
                                    p.window.start, p.window.end.value_or(0.0)));
  if (!(p.tolerance >= 0) || !std::isfinite(p.tolerance))
    throw ScenarioError(fmt::format("{}: tolerance {:g} must be a finite number, not negative", where, p.tolerance));
}

std::vector<ValidationCase> read_validation_file(const std::filesystem::path& file) {
  if (!std::ifstream(file)) throw ScenarioError(fmt::format("{}: cannot open the validation file", file.string()));
  const toml::table root = parse_toml_file(file);
  const std::string name = file.string();
  if (const auto unknown = first_unknown_key(root, {"case"}))
    throw ScenarioError(key_value_error(file_and_line(name, *unknown->second), unknown->first, *unknown->second,
                                        unknown_key(nearest_name(unknown->first, {"case"}), "expected [[case]] tables")));
  const toml::array* cases = root.get_as<toml::array>("case");
  if (!cases || cases->empty() || !cases->is_array_of_tables())
    throw ScenarioError(fmt::format("{}: case: expected one or more [[case]] tables", name));
  const std::filesystem::path base = file.parent_path();
  // Unknown keys first, in every case, before any value is read.
  static const std::vector<std::string> allowed = {"name",         "scenario", "measured", "set",      "band_hz",
                                                   "filter_order", "window_s", "metric",   "tolerance"};
  for (std::size_t i = 0; i < cases->size(); ++i)
    if (const auto unknown = first_unknown_key(*cases->get(i)->as_table(), allowed))
      fail_case_key(name, fmt::format("case[{}]", i + 1), unknown->first, *unknown->second,
                    unknown_key(nearest_name(unknown->first, allowed),
                                "allowed: name, scenario, measured, set, band_hz, filter_order, window_s, metric, "
                                "tolerance"));
  std::vector<ValidationCase> out;
  for (std::size_t i = 0; i < cases->size(); ++i) {
    const toml::table& t = *cases->get(i)->as_table();
    const std::string where = fmt::format("case[{}]", i + 1);
    for (const char* required : {"scenario", "measured"})
      if (!t.contains(required))
        throw ScenarioError(
            fmt::format("{}: {}.{}: missing (required)", file_and_line(name, *cases->get(i)), where, required));
    ValidationCase c;
    c.name = t.contains("name") ? table_value<std::string>(t, "name", name, where, "a string") : fmt::format("case{}", i + 1);
    c.scenario = (base / table_value<std::string>(t, "scenario", name, where, "a path (string)")).lexically_normal();
    c.measured = (base / table_value<std::string>(t, "measured", name, where, "a path (string)")).lexically_normal();
    const std::string located = fmt::format("{}: {}", file_and_line(name, *cases->get(i)), where);
    if (t.contains("set")) {
      const toml::array* sets = t.get("set")->as_array();
      if (!sets) fail_case_key(name, where, "set", *t.get("set"), "expected an array of \"key=value\" strings");
      for (const toml::node& s : *sets) {
        if (!s.is_string()) fail_case_key(name, where, "set", s, "expected an array of \"key=value\" strings");
        try {
          c.overrides.push_back(parse_override(s.value<std::string>().value()));
        } catch (const ScenarioError& e) {
          throw ScenarioError(fmt::format("{}: {}.set: {}", file_and_line(name, s), where, e.what()));
        }
      }
    }
    Processing& p = c.processing;
    if (t.contains("band_hz")) std::tie(p.band_low_hz, p.band_high_hz) = number_pair(t, "band_hz", name, where);
    if (t.contains("filter_order")) p.filter_order = table_value<int>(t, "filter_order", name, where, "an integer");
    if (t.contains("window_s")) {
      const auto [start, end] = number_pair(t, "window_s", name, where);
      p.window = {start, end};
    }
    if (t.contains("metric")) {
      const std::string metric = table_value<std::string>(t, "metric", name, where, "\"peak\" or \"rms\"");
      if (metric != "peak" && metric != "rms")
        throw ScenarioError(fmt::format("{}: {}.metric: '{}' is not \"peak\" or \"rms\"",
                                        file_and_line(name, *t.get("metric")), where, metric));
      p.metric = metric == "peak" ? Processing::Metric::peak : Processing::Metric::rms;
    }
    if (t.contains("tolerance")) p.tolerance = table_value<double>(t, "tolerance", name, where, "a number (relative)");
    check_processing(p, located);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace monovbi
