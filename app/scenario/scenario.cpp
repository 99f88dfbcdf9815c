#include "app/scenario/scenario.hpp"
#include "app/scenario/input_keys.hpp"
#include "app/scenario/toml_file.hpp"
#include "app/scenario/scenario_table.hpp"

#include "app/scenario/model_from_scenario.hpp"
#include "model/track/csv.hpp"
#include "model/track/irregularity.hpp"
#include "model/vehicle/monorail.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

namespace monovbi {

namespace {

/// Reads keys from a parsed scenario, remembering which it read so that every other key
/// can be rejected as unknown, and turning each bad value into a one-line ScenarioError.
/// An unknown key that looks like a typo of a key read is named with that key: the one
/// read if it is missing (`spanz` for a missing `spans`), the nearest read otherwise.
class KeyReader {
 public:
  KeyReader(const toml::table& root, std::string file, std::set<std::string> overridden)
      : root_(root), file_(std::move(file)), overridden_(std::move(overridden)) {}

  /// The node at key, or nullptr; a value where one of key's tables is meant is an error.
  [[nodiscard]] const toml::node* find(const std::string& key) {
    consumed_.insert(key);
    for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1)) {
      const std::string table = key.substr(0, dot);
      const toml::node* node = root_.at_path(table).node();
      if (!node) break;
      if (!node->is_table()) fail_structure(table, *node, fmt::format("expected a table ([{}])", table));
    }
    return root_.at_path(key).node();
  }

  /// "FILE:LINE: KEY = VALUE: problem", for a node of the wrong kind (a value where a table is
  /// meant, or the reverse).
  [[noreturn]] void fail_structure(const std::string& key, const toml::node& node, const std::string& problem) const {
    const bool overridden = overridden_.count(key) != 0;
    const std::string where = overridden ? file_ + " (--set)" : file_and_line(file_, node);
    throw ScenarioError(key_value_error(where, key, node, problem), overridden ? key : "");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    const toml::node* node = root_.at_path(key).node();
    if (!node) reject_typo_of(key);
    const bool overridden = overridden_.count(key) != 0;
    const std::string origin = overridden ? " (--set)" : "";
    const std::string set_key = overridden ? key : "";
    const bool composite = node && (node->is_table() || (node->is_array() && node->as_array()->is_array_of_tables()));
    if (node && !composite)
      throw ScenarioError(key_value_error(file_ + origin, key, *node, problem), set_key);
    throw ScenarioError(fmt::format("{}{}: {}: {}", file_, origin, key, problem), set_key);
  }

  /// A finite number (integer or float); `unit` only documents the error message.
  std::optional<double> optional_number(const std::string& key, const char* unit) {
    const toml::node* node = find(key);
    if (!node) return std::nullopt;
    if (node->is_table()) fail_structure(key, *node, fmt::format("expected a number ({}), not a table", unit));
    const auto value = number_value(node);
    if (!value) fail(key, fmt::format("expected a number ({})", unit));
    if (!std::isfinite(*value)) fail(key, fmt::format("expected a finite number ({})", unit));
    return value;
  }

  double number(const std::string& key, const char* unit) {
    if (auto value = optional_number(key, unit)) return *value;
    fail(key, fmt::format("missing (required, {})", unit));
  }

  double number_or(const std::string& key, double fallback, const char* unit) {
    return optional_number(key, unit).value_or(fallback);
  }

  /// A number that may be +inf (a straight "radius = inf").
  std::optional<double> optional_number_or_infinity(const std::string& key, const char* unit) {
    const toml::node* node = find(key);
    if (!node) return std::nullopt;
    const auto value = number_value(node);
    if (!value || std::isnan(*value)) fail(key, fmt::format("expected a number ({}) or inf", unit));
    return value;
  }

  /// The array of tables at key (each one's keys are checked by the caller), or nullopt.
  const toml::array* optional_table_array(const std::string& key) {
    const toml::node* node = find(key);
    if (!node) return nullptr;
    const toml::array* array = node->as_array();
    if (!array || !array->is_array_of_tables()) fail(key, "expected an array of tables");
    return array;
  }

  std::optional<long> optional_integer(const std::string& key) {
    const toml::node* node = find(key);
    if (!node) return std::nullopt;
    if (node->is_table()) fail_structure(key, *node, "expected an integer, not a table");
    const auto value = integer_value(node);
    if (!value) fail(key, "expected an integer");
    return static_cast<long>(*value);
  }

  std::optional<std::string> optional_string(const std::string& key) {
    const toml::node* node = find(key);
    if (!node) return std::nullopt;
    if (node->is_table()) fail_structure(key, *node, "expected a string, not a table");
    const auto value = string_value(node);
    if (!value) fail(key, "expected a string");
    return value;
  }

  std::optional<std::vector<double>> optional_numbers(const std::string& key, const char* unit) {
    const toml::node* node = find(key);
    if (!node) return std::nullopt;
    const toml::array* array = node->as_array();
    if (node->is_table()) fail_structure(key, *node, fmt::format("expected an array of numbers ({}), not a table", unit));
    if (!array) fail(key, fmt::format("expected an array of numbers ({})", unit));
    std::vector<double> values;
    for (const toml::node& item : *array) {
      const auto value = number_value(&item);
      if (!value || !std::isfinite(*value)) fail(key, fmt::format("expected an array of finite numbers ({})", unit));
      values.push_back(*value);
    }
    return values;
  }

  /// Every key present but never read is unknown: the first one found is an error.
  void reject_unknown() const { reject_unknown_in(root_, ""); }

  /// The same, in these tables only (those read in full).
  void reject_unknown_in_tables(const std::vector<std::string>& tables) const {
    for (const std::string& table : tables)
      if (const toml::table* t = root_.get_as<toml::table>(table)) reject_unknown_in(*t, table);
  }

  /// A top-level value other than the ones read so far (the name) and those named (the
  /// tables, whose wrong kind is reported when they are read) is unknown.
  void reject_unknown_values_at_root(const std::set<std::string>& tables) const {
    for (const auto& [name, node] : root_) {
      const std::string key(name.str());
      if (!node.is_table() && !consumed_.count(key) && !tables.count(key)) fail_unknown(key, node, nearest_read(key));
    }
  }

 private:
  void reject_unknown_in(const toml::table& table, const std::string& prefix) const {
    for (const auto& [name, node] : table) {
      const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
      if (name.str().find_first_of(".[]") != std::string_view::npos)  // a quoted "a.b": no key has such a name
        fail_unknown(key, node, "");
      if (const toml::table* sub = node.as_table()) {
        if (sub->empty() && !is_known_table(key)) fail_unknown(key, node, nearest_read(key));
        reject_unknown_in(*sub, key);
      } else if (!consumed_.count(key)) {
        fail_unknown(key, node, nearest_read(key));
      }
    }
  }

  /// Whether some key read lies in this table.
  [[nodiscard]] bool is_known_table(const std::string& table) const {
    const std::string prefix = table + ".";
    const auto it = consumed_.lower_bound(prefix);
    return it != consumed_.end() && it->starts_with(prefix);
  }

  /// The key read in the same table whose name looks most like key's, or "".
  [[nodiscard]] std::string nearest_read(const std::string& key) const {
    const auto [parent, name] = split_key(key);
    std::string best;
    std::size_t best_distance = std::string::npos;
    for (const std::string& read : consumed_) {
      const auto [read_parent, read_name] = split_key(read);
      if (read_parent != parent || !looks_like_typo(name, read_name)) continue;
      if (const std::size_t d = edit_distance(name, read_name); d < best_distance) best = read, best_distance = d;
    }
    if (!best.empty()) return best;
    // A misspelt table ([vehicel] speed = …): the whole dotted key against every key read.
    for (const std::string& read : consumed_) {
      if (!looks_like_typo(key, read)) continue;
      if (const std::size_t d = edit_distance(key, read); d < best_distance) best = read, best_distance = d;
    }
    return best;
  }

  /// A required key is missing: if the same table holds an unread key that looks like a typo
  /// of it, that key is the user's error, and is reported as unknown.
  void reject_typo_of(const std::string& missing) const {
    const auto [parent, name] = split_key(missing);
    const toml::table* table = parent.empty() ? &root_ : root_.at_path(parent).as_table();
    if (!table) return;
    for (const auto& [other, node] : *table) {
      const std::string key = parent.empty() ? std::string(other.str()) : parent + "." + std::string(other.str());
      if (!node.is_table() && !consumed_.count(key) && looks_like_typo(other.str(), name)) fail_unknown(key, node, missing);
    }
  }

  /// "FILE:LINE: KEY = VALUE: unknown key (did you mean SUGGESTION?)"; no line for a --set key.
  /// The node is passed, not looked up: a quoted key may hold dots or brackets ("a.b" = 1).
  [[noreturn]] void fail_unknown(const std::string& key, const toml::node& node, const std::string& suggestion) const {
    const bool overridden = overridden_.count(key) != 0;
    const std::string where = overridden ? file_ + " (--set)" : file_and_line(file_, node);
    throw ScenarioError(key_value_error(where, key, node, unknown_key(suggestion, "see docs/scenario.md")),
                        overridden ? key : "");
  }

  const toml::table& root_;
  std::string file_;
  std::set<std::string> overridden_;
  std::set<std::string> consumed_;
};

/// The key of the same quantity in the other unit (vehicle.speed and vehicle.speed_kmh), or "".
std::string other_unit_key(const std::string& key) {
  const auto [parent, name] = split_key(key);
  const std::string table = parent.empty() ? "" : parent + ".";
  if (name == "speed" || name == "target_speed") return table + name + "_kmh";
  if (name == "speed_kmh" || name == "target_speed_kmh") return table + name.substr(0, name.size() - 4);
  return "";
}

/// An override in one unit replaces the file's value in the other: --set vehicle.speed=13.9
/// on a file with speed_kmh. Overrides of both units stay, and are refused as the file's would be.
void drop_other_units(toml::table& root, const std::set<std::string>& overridden) {
  for (const std::string& key : overridden) {
    const std::string other = other_unit_key(key);
    if (other.empty() || overridden.count(other)) continue;
    const auto [parent, name] = split_key(other);
    if (toml::table* table = parent.empty() ? &root : root.at_path(parent).as_table()) table->erase(name);
  }
}

void apply_override(toml::table& root, const Override& override_, const std::string& file) {
  toml::table* table = &root;
  std::string_view rest = override_.key;
  for (std::size_t dot; (dot = rest.find('.')) != std::string_view::npos; rest.remove_prefix(dot + 1)) {
    const std::string part(rest.substr(0, dot));
    if (!table->contains(part)) table->insert(part, toml::table{});
    table = (*table)[part].as_table();
    if (!table)
      throw ScenarioError(fmt::format("{} (--set): {}: '{}' is not a table", file, override_.key, part));
  }
  try {
    toml::table parsed = toml::parse("value = " + override_.value);
    table->insert_or_assign(std::string(rest), *parsed.get("value"));
  } catch (const toml::parse_error&) {
    table->insert_or_assign(std::string(rest), override_.value);  // a plain string
  }
}

template <class Check>
double checked(KeyReader& keys, const std::string& key, double value, Check ok, const char* rule) {
  if (!ok(value)) keys.fail(key, rule);
  return value;
}

const auto positive = [](double x) { return x > 0.0; };
const auto non_negative = [](double x) { return x >= 0.0; };

/// A section table: E, G, A, two second moments (named by the member's orientation), J,
/// and density or mass_per_length.
SectionProperties read_section(KeyReader& keys, const std::string& table, const char* first_moment,
                               const char* second_moment) {
  SectionProperties s;
  auto required_positive = [&](const std::string& name, const char* unit) {
    const std::string key = table + "." + name;
    return checked(keys, key, keys.number(key, unit), positive, "must be positive");
  };
  s.E = required_positive("E", "Pa");
  s.G = required_positive("G", "Pa");
  s.A = required_positive("A", "m²");
  s.I_vertical = required_positive(first_moment, "m⁴");
  s.I_lateral = required_positive(second_moment, "m⁴");
  s.J = required_positive("J", "m⁴");
  const auto density = keys.optional_number(table + ".density", "kg/m³");
  const auto mass_per_length = keys.optional_number(table + ".mass_per_length", "kg/m");
  if (density) checked(keys, table + ".density", *density, positive, "must be positive");
  if (mass_per_length) checked(keys, table + ".mass_per_length", *mass_per_length, positive, "must be positive");
  if (!density && !mass_per_length)
    keys.fail(table + ".mass_per_length", "missing (give mass_per_length in kg/m or density in kg/m³)");
  s.mass_per_length = mass_per_length ? *mass_per_length : *density * s.A;
  return s;
}

BearingType read_bearing(KeyReader& keys, const std::string& key, BearingType fallback) {
  const auto name = keys.optional_string(key);
  if (!name) return fallback;
  if (*name == "fixed") return BearingType::fixed;
  if (*name == "expansion") return BearingType::expansion;
  keys.fail(key, "must be \"fixed\" or \"expansion\"");
}

/// [bridge.supports] and, for piers, [bridge.piers] with its section and cap beam.
void read_supports(KeyReader& keys, SupportSpec& supports) {
  const std::string type = keys.optional_string("bridge.supports.type").value_or("rigid");
  if (type != "rigid" && type != "piers")
    keys.fail("bridge.supports.type", "must be \"rigid\" or \"piers\"");
  supports.piers = type == "piers";
  supports.span_start = read_bearing(keys, "bridge.supports.span_start", supports.span_start);
  supports.span_end = read_bearing(keys, "bridge.supports.span_end", supports.span_end);
  if (supports.span_start == BearingType::expansion && supports.span_end == BearingType::expansion)
    keys.fail("bridge.supports.span_end", "both span ends on expansion bearings: nothing holds a span longitudinally");
  supports.bearing_offset =
      checked(keys, "bridge.supports.bearing_offset",
              keys.number_or("bridge.supports.bearing_offset", supports.bearing_offset, "m"), non_negative,
              "must not be negative (m, girder centroid to bearing seat)");
  if (!supports.piers) return;
  PierSpec& pier = supports.pier;
  pier.height = checked(keys, "bridge.piers.height", keys.number("bridge.piers.height", "m"), positive,
                        "must be positive (m)");
  if (auto n = keys.optional_integer("bridge.piers.elements")) {
    if (*n < 1 || *n > 1000) keys.fail("bridge.piers.elements", "must be an integer from 1 to 1000");
    pier.elements = static_cast<int>(*n);
  }
  pier.section = read_section(keys, "bridge.piers.section", "I_transverse", "I_longitudinal");
  pier.cap_length = checked(keys, "bridge.piers.cap.length", keys.number_or("bridge.piers.cap.length", 0.0, "m"),
                            non_negative, "must not be negative (m)");
  if (pier.cap_length > 0.0) {
    pier.cap_section = read_section(keys, "bridge.piers.cap.section", "I_vertical", "I_lateral");
    if (auto n = keys.optional_integer("bridge.piers.cap.elements")) {
      if (*n < 1 || *n > 100) keys.fail("bridge.piers.cap.elements", "must be an integer from 1 to 100");
      pier.cap_elements = static_cast<int>(*n);
    }
  }
}

void read_bridge(KeyReader& keys, BridgeSpec& bridge) {
  const auto spans = keys.optional_numbers("bridge.spans", "m");
  if (!spans) keys.fail("bridge.spans", "missing (required, array of span lengths in m)");
  if (spans->empty()) keys.fail("bridge.spans", "needs at least one span");
  // The upper bound is well beyond any span built (the longest, 2023 m); a larger one is a typo.
  constexpr double longest_span = 5000.0;
  for (double L : *spans)
    if (L <= 0.0 || L > longest_span)
      keys.fail("bridge.spans", fmt::format("every span length must be positive and at most {:.0f} m", longest_span));
  bridge.spans = *spans;

  if (auto n = keys.optional_integer("bridge.elements_per_span")) {
    if (*n < 2 || *n > 10000) keys.fail("bridge.elements_per_span", "must be an integer from 2 to 10000");
    bridge.elements_per_span = static_cast<int>(*n);
  }

  bridge.section = read_section(keys, "bridge.section", "I_vertical", "I_lateral");
  bridge.outline.width = checked(keys, "bridge.section.width",
                                 keys.number_or("bridge.section.width", bridge.outline.width, "m"), positive,
                                 "must be positive (m)");
  bridge.outline.depth = checked(keys, "bridge.section.depth",
                                 keys.number_or("bridge.section.depth", bridge.outline.depth, "m"), positive,
                                 "must be positive (m)");
  read_supports(keys, bridge.supports);

  bridge.damping_ratio = checked(keys, "bridge.damping.ratio", keys.number_or("bridge.damping.ratio", 0.0, "1"),
                                 [](double z) { return z >= 0.0 && z < 1.0; }, "must be in [0, 1)");
  if (auto f = keys.optional_numbers("bridge.damping.frequencies", "Hz")) {
    if (f->size() != 2 || (*f)[0] <= 0.0 || (*f)[1] <= 0.0 || (*f)[0] == (*f)[1])
      keys.fail("bridge.damping.frequencies", "expected two distinct positive frequencies (Hz)");
    bridge.damping_frequencies = std::array<double, 2>{(*f)[0], (*f)[1]};
  }
}

/// bridge.reduction and its keys, read with the bridge; `modal` is unset when the file leaves
/// the choice to the vehicle type's built-in default.
struct ReductionChoice {
  std::optional<bool> modal;
  ReductionSpec spec;
};

ReductionChoice read_reduction(KeyReader& keys, bool rigid_bridge) {
  ReductionChoice choice;
  if (const auto kind = keys.optional_string("bridge.reduction")) {
    if (*kind != "none" && *kind != "modal") keys.fail("bridge.reduction", "must be \"none\" or \"modal\"");
    choice.modal = *kind == "modal";
  }
  const auto cutoff = keys.optional_number("bridge.modes_up_to", "Hz");
  const auto points = keys.optional_integer("bridge.correction_points");
  if (choice.modal.value_or(false) && rigid_bridge)
    keys.fail("bridge.reduction", "a rigid bridge (bridge.rigid = true) has nothing to reduce");
  if (cutoff) {
    if (!(*cutoff > 0.0) || !std::isfinite(*cutoff)) keys.fail("bridge.modes_up_to", "must be a positive frequency (Hz)");
    choice.spec.modes_up_to = *cutoff;
  }
  if (points) {
    if (*points < 0 || *points > 50) keys.fail("bridge.correction_points", "must be an integer from 0 to 50");
    choice.spec.correction_points = static_cast<int>(*points);
  }
  // With "none" the reduction's keys are checked but unused, so that a scenario written for
  // the reduced bridge runs the finite-element one with only bridge.reduction = "none".
  return choice;
}

void read_span_window(KeyReader& keys, SpanWindow& window) {
  const std::string kind = keys.optional_string("bridge.spans_modelled").value_or("reached");
  if (kind != "reached" && kind != "all") keys.fail("bridge.spans_modelled", "must be \"reached\" or \"all\"");
  window.all = kind == "all";
  if (const auto beyond = keys.optional_integer("bridge.spans_beyond_reach")) {
    if (*beyond < 0 || *beyond > 1000) keys.fail("bridge.spans_beyond_reach", "must be an integer from 0 to 1000 (spans)");
    window.beyond_reach = static_cast<int>(*beyond);
  }
}

/// A speed in m/s from KEY (m/s) or KEY_kmh (km/h), not both; the key read, or "" if neither.
std::optional<double> speed_pair(KeyReader& keys, const std::string& key, std::string& read) {
  const auto in_ms = keys.optional_number(key, "m/s");
  const auto in_kmh = keys.optional_number(key + "_kmh", "km/h");
  if (in_ms && in_kmh) keys.fail(key + "_kmh", fmt::format("give either {} (m/s) or {}_kmh, not both", key, key));
  if (!in_ms && !in_kmh) return std::nullopt;
  read = in_ms ? key : key + "_kmh";
  const double value = in_ms ? *in_ms : *in_kmh / 3.6;
  checked(keys, read, value, non_negative, "must not be negative");
  return value;
}

/// [vehicle.couplers] (docs/scenario.md): couplers between the cars when the table is
/// there, and [vehicle.motion]'s failed_brakes, which need them.
void read_couplers(KeyReader& keys, VehicleSpec& vehicle) {
  if (const toml::node* table = keys.find("vehicle.couplers")) {
    if (!table->is_table()) keys.fail("vehicle.couplers", "expected a table ([vehicle.couplers])");
    if (vehicle.cars < 2)
      keys.fail("vehicle.couplers", fmt::format("couplers need a train of at least two cars (vehicle.cars = {})", vehicle.cars));
    CouplerParameters couplers;
    for (const std::string& name : coupler_parameter_names()) {
      const std::string key = "vehicle.couplers." + name;
      const auto value = keys.optional_number(key, "SI");
      if (!value) continue;
      const bool may_be_zero = name != "height";
      if (*value < 0.0 || (*value == 0.0 && !may_be_zero))
        keys.fail(key, may_be_zero ? "must not be negative" : "must be positive (m above the running surface)");
      *coupler_parameter(couplers, name) = *value;
    }
    vehicle.coupling.couplers = couplers;
  }
  const auto failed = keys.optional_numbers("vehicle.motion.failed_brakes", "car numbers from 1");
  if (!failed) return;
  if (!vehicle.coupling.couplers)
    keys.fail("vehicle.motion.failed_brakes", "a failed brake needs couplers ([vehicle.couplers]): the other cars brake its car through them");
  for (double car : *failed) {
    if (car != std::floor(car) || car < 1 || car > vehicle.cars)
      keys.fail("vehicle.motion.failed_brakes", fmt::format("{} is not a car of the train (1 to {})", car, vehicle.cars));
    const int index = static_cast<int>(car) - 1;
    if (std::find(vehicle.coupling.failed_brakes.begin(), vehicle.coupling.failed_brakes.end(), index) !=
        vehicle.coupling.failed_brakes.end())
      keys.fail("vehicle.motion.failed_brakes", fmt::format("car {} is listed twice", index + 1));
    vehicle.coupling.failed_brakes.push_back(index);
  }
  if (static_cast<int>(vehicle.coupling.failed_brakes.size()) == vehicle.cars)
    keys.fail("vehicle.motion.failed_brakes", "every car's brake has failed: nothing can change the train's speed");
}

/// [vehicle.motion] (docs/scenario.md): the law, and the key that sets its top speed.
std::string read_motion(KeyReader& keys, VehicleSpec& vehicle, const std::filesystem::path& file) {
  const auto kind = keys.optional_string("vehicle.motion.kind");
  if (!kind) keys.fail("vehicle.motion.kind", "missing (required: \"constant\", \"uniform\" or \"table\")");
  if (*kind != "constant" && *kind != "uniform" && *kind != "table")
    keys.fail("vehicle.motion.kind", "unknown kind (expected \"constant\", \"uniform\" or \"table\")");
  const double start = keys.number_or("vehicle.motion.start_station", 0.0, "m");
  std::string speed_key, target_key;
  const auto speed = speed_pair(keys, "vehicle.motion.speed", speed_key);
  const auto target = speed_pair(keys, "vehicle.motion.target_speed", target_key);
  const auto acceleration = keys.optional_number("vehicle.motion.acceleration", "m/s²");
  const auto table = keys.optional_string("vehicle.motion.table");
  const auto jerk = keys.optional_number_or_infinity("vehicle.motion.jerk", "m/s³");
  if (jerk && !(*jerk > 0.0)) keys.fail("vehicle.motion.jerk", "must be positive (m/s³), or inf for a step in the acceleration");
  const auto only_for = [&](bool present, const std::string& key, const char* kinds) {
    if (present) keys.fail(key, fmt::format("only with vehicle.motion.kind = {} (here \"{}\")", kinds, *kind));
  };
  vehicle.motion_given = true;
  if (*kind == "table") {
    only_for(speed.has_value(), speed_key, "\"constant\" or \"uniform\"");
    only_for(acceleration.has_value(), "vehicle.motion.acceleration", "\"uniform\"");
    only_for(target.has_value(), target_key, "\"uniform\"");
    only_for(jerk.has_value(), "vehicle.motion.jerk", "\"uniform\"");
    if (!table) keys.fail("vehicle.motion.table", "missing (required with kind = \"table\": a CSV of t_s,speed_m_per_s)");
    const std::filesystem::path path = file.parent_path() / *table;
    std::vector<double> times, speeds;
    try {
      check_file_size(path, "speed table");
      check_csv_header_typos(path, {"t_s", "speed_m_per_s"});
      std::vector<int> lines;
      for (const csv::NumberRow& row : csv::read_numbers(path, {"t_s", "speed_m_per_s"})) {
        times.push_back(row.values[0]);
        speeds.push_back(row.values[1]);
        lines.push_back(row.line);
      }
      // The law's own checks count rows; the file's lines are what a user edits.
      try {
        vehicle.motion = MotionLaw::table(times, speeds, start);
      } catch (const std::invalid_argument& e) {
        std::string why = e.what();
        if (why.starts_with("row ")) {
          const std::size_t row = std::stoul(why.substr(4)), colon = why.find(": ");
          why = fmt::format("{}:{}: {}", path.string(), lines.at(row - 1), why.substr(colon + 2));
        }
        throw std::invalid_argument(why);
      }
    } catch (const std::exception& e) {
      // The CSV reader's messages name the file already; the speed table's do not.
      const std::string what = e.what();
      keys.fail("vehicle.motion.table",
                what.find(path.string()) != std::string::npos ? what : fmt::format("{}: {}", path.string(), what));
    }
    vehicle.speed = speeds.front();
    vehicle.motion_key = "vehicle.motion.table";
    return "vehicle.motion.table";
  }
  only_for(table.has_value(), "vehicle.motion.table", "\"table\"");
  if (!speed) keys.fail("vehicle.motion.speed", "missing (required: vehicle.motion.speed in m/s or vehicle.motion.speed_kmh)");
  vehicle.speed = *speed;
  if (*kind == "constant") {
    only_for(acceleration.has_value(), "vehicle.motion.acceleration", "\"uniform\"");
    only_for(target.has_value(), target_key, "\"uniform\"");
    only_for(jerk.has_value(), "vehicle.motion.jerk", "\"uniform\"");
    vehicle.motion = MotionLaw::constant(*speed, start);
    return speed_key;
  }
  if (!acceleration) keys.fail("vehicle.motion.acceleration", "missing (required with kind = \"uniform\", m/s², negative to brake)");
  if (*acceleration == 0.0) keys.fail("vehicle.motion.acceleration", "must not be zero (use kind = \"constant\")");
  if (!target && *acceleration > 0.0)
    keys.fail("vehicle.motion.target_speed", "missing (required when accelerating: the speed to reach, m/s or _kmh)");
  const double to = target.value_or(0.0);  // braking: to a stop by default
  if (to == *speed)
    keys.fail(target ? target_key : "vehicle.motion.acceleration",
              target ? fmt::format("the target equals the speed ({:g} m/s): no change of speed (use kind = \"constant\")", to)
                     : std::string("braking from 0 m/s to a stop (the default target): no change of speed "
                                   "(use kind = \"constant\")"));
  if ((to - *speed) * *acceleration < 0.0)
    keys.fail(target ? target_key : "vehicle.motion.acceleration",
              fmt::format("a target of {:g} m/s from {:g} m/s needs an acceleration of the other sign ({:g} m/s² given)",
                          to, *speed, *acceleration));
  vehicle.motion = MotionLaw::uniform(*speed, *acceleration, to, start, jerk.value_or(INFINITY));
  vehicle.motion_key = "vehicle.motion.acceleration";
  return std::max(*speed, to) == *speed ? speed_key : target_key;
}

void read_vehicle(KeyReader& keys, VehicleSpec& vehicle, const std::filesystem::path& file) {
  const auto type = keys.optional_string("vehicle.type");
  if (!type) keys.fail("vehicle.type", "missing (required: \"monorail\", \"sprung_mass\" or \"moving_force\")");
  if (*type == "sprung_mass") vehicle.type = VehicleType::sprung_mass;
  else if (*type == "moving_force") vehicle.type = VehicleType::moving_force;
  else if (*type == "monorail") vehicle.type = VehicleType::monorail;
  else keys.fail("vehicle.type", "unknown vehicle type (expected \"monorail\", \"sprung_mass\" or \"moving_force\")");

  const auto speed = keys.optional_number("vehicle.speed", "m/s");
  const auto speed_kmh = keys.optional_number("vehicle.speed_kmh", "km/h");
  std::string speed_key;
  if (const toml::node* motion = keys.find("vehicle.motion")) {
    if (speed || speed_kmh)
      keys.fail(speed ? "vehicle.speed" : "vehicle.speed_kmh",
                "give either a constant speed (vehicle.speed or vehicle.speed_kmh) or [vehicle.motion], not both");
    if (!motion->is_table()) keys.fail("vehicle.motion", "expected a table ([vehicle.motion])");
    speed_key = read_motion(keys, vehicle, file);
  } else {
    if (speed && speed_kmh) keys.fail("vehicle.speed_kmh", "give either vehicle.speed (m/s) or vehicle.speed_kmh, not both");
    if (!speed && !speed_kmh)
      keys.fail("vehicle.speed", "missing (required: vehicle.speed in m/s, vehicle.speed_kmh, or a [vehicle.motion] table)");
    speed_key = speed ? "vehicle.speed" : "vehicle.speed_kmh";
    vehicle.speed = speed ? *speed : *speed_kmh / 3.6;
    checked(keys, speed_key, vehicle.speed, positive, "must be positive");
    vehicle.motion = MotionLaw::constant(vehicle.speed);
  }

  if (vehicle.type == VehicleType::monorail) {
    if (vehicle.motion.max_speed() > kMonorailSpeedLimit)
      keys.fail(speed_key, "above the monorail model's limit of 100 km/h (27.8 m/s)");
    vehicle.preset = keys.optional_string("vehicle.preset").value_or(vehicle.preset);
    if (vehicle.preset != "chongqing-jiaoxin")
      keys.fail("vehicle.preset", "unknown preset (available: \"chongqing-jiaoxin\")");
    if (auto n = keys.optional_integer("vehicle.cars")) {
      if (*n < 1 || *n > 20) keys.fail("vehicle.cars", "must be an integer from 1 to 20");
      vehicle.cars = static_cast<int>(*n);
    }
    vehicle.passenger_density = checked(keys, "vehicle.passenger_density",
                                        keys.number_or("vehicle.passenger_density", vehicle.passenger_density, "persons/m²"),
                                        non_negative, "must not be negative (persons/m²)");
    vehicle.passenger_mass = checked(keys, "vehicle.passenger_mass",
                                     keys.number_or("vehicle.passenger_mass", vehicle.passenger_mass, "kg"), non_negative,
                                     "must not be negative (kg)");
    if (auto unilateral = keys.find("vehicle.unilateral_tyres")) {
      if (!unilateral->is_boolean()) keys.fail("vehicle.unilateral_tyres", "expected true or false");
      vehicle.unilateral_tyres = unilateral->value<bool>().value();
    }
    if (auto coriolis = keys.find("vehicle.coriolis")) {
      if (!coriolis->is_boolean()) keys.fail("vehicle.coriolis", "expected true or false");
      vehicle.coriolis = coriolis->value<bool>().value();
    }
    for (const std::string& name : monorail_parameter_names()) {
      const std::string key = "vehicle.parameters." + name;
      const auto value = keys.optional_number(key, "SI");
      if (!value) continue;
      const bool may_be_zero = name.ends_with("_damping") || name.ends_with("_preload") || name == "passenger_mass" ||
                               name == "cornering_stiffness" || name == "aligning_stiffness" ||
                               name == "anti_roll_stiffness" || name == "lateral_stop_clearance" ||
                               name == "carcass_lateral_stiffness";
      if (*value < 0.0 || (*value == 0.0 && !may_be_zero))
        keys.fail(key, may_be_zero ? "must not be negative" : "must be positive");
      vehicle.parameters.emplace_back(name, *value);
    }
    read_couplers(keys, vehicle);
  } else if (vehicle.type == VehicleType::sprung_mass) {
    vehicle.mass = checked(keys, "vehicle.mass", keys.number("vehicle.mass", "kg"), positive, "must be positive");
    vehicle.stiffness = checked(keys, "vehicle.stiffness", keys.number("vehicle.stiffness", "N/m"), positive,
                                "must be positive");
    vehicle.damping = checked(keys, "vehicle.damping", keys.number_or("vehicle.damping", 0.0, "N·s/m"),
                              non_negative, "must not be negative");
  } else {
    vehicle.force = checked(keys, "vehicle.force", keys.number("vehicle.force", "N"), positive,
                            "must be positive (N, acting downward)");
  }
}

void read_solver(KeyReader& keys, IntegratorOptions& solver) {
  if (auto name = keys.optional_string("solver.name")) {
    const auto& names = integrator_names();
    if (std::find(names.begin(), names.end(), *name) == names.end())
      keys.fail("solver.name", fmt::format("unknown solver (expected one of: {})", fmt::join(names, ", ")));
    solver.name = *name;
  }
  auto positive_or = [&](const char* key, double& target, const char* unit) {
    target = checked(keys, key, keys.number_or(key, target, unit), positive, "must be positive");
  };
  positive_or("solver.dt", solver.dt, "s");
  positive_or("solver.rtol", solver.rtol, "1");
  // Absolute tolerances not given follow rtol as in the work–precision studies
  // (docs/integrators.md): the train's car bodies move by ~0.1 mm and ~1 mm/s.
  solver.atol = std::max(kAtolPerRtol * solver.rtol, kAtolFloor);
  solver.atol_velocity = std::max(kAtolVelocityPerRtol * solver.rtol, kAtolVelocityFloor);
  positive_or("solver.atol", solver.atol, "m or rad");
  positive_or("solver.atol_velocity", solver.atol_velocity, "m/s or rad/s");
  positive_or("solver.coupling_tolerance", solver.coupling_tolerance, "1");
  solver.beta = checked(keys, "solver.beta", keys.number_or("solver.beta", solver.beta, "1"),
                        [](double b) { return b > 0.0 && b <= 0.5; }, "must be in (0, 0.5]");
  solver.gamma = checked(keys, "solver.gamma", keys.number_or("solver.gamma", solver.gamma, "1"),
                         [](double g) { return g >= 0.5 && g <= 1.0; }, "must be in [0.5, 1]");
  solver.rho_inf = checked(keys, "solver.rho_inf", keys.number_or("solver.rho_inf", solver.rho_inf, "1"),
                           [](double r) { return r >= 0.0 && r <= 1.0; }, "must be in [0, 1]");
  solver.fixed_step = checked(keys, "solver.fixed_step", keys.number_or("solver.fixed_step", 0.0, "s"),
                              non_negative, "must not be negative");
  if (auto table = keys.optional_string("solver.table")) solver.table = *table;
  if (auto linear = keys.optional_string("solver.linear_solver")) {
    if (*linear != "schur" && *linear != "full")
      keys.fail("solver.linear_solver", fmt::format("unknown linear solver '{}' (expected schur or full)", *linear));
    solver.linear_solver = *linear;
  }
  if (auto policy = keys.optional_string("solver.at_breakpoints")) {
    if (*policy != "restart" && *policy != "continue")
      keys.fail("solver.at_breakpoints", "must be \"restart\" or \"continue\"");
    solver.at_breakpoints = *policy;
  }
  if (auto corrector = keys.optional_string("solver.sensitivity_corrector")) {
    if (*corrector != "staggered" && *corrector != "simultaneous")
      keys.fail("solver.sensitivity_corrector", "must be \"staggered\" or \"simultaneous\"");
    solver.sensitivity_corrector = *corrector;
  }
  if (auto control = keys.find("solver.sensitivity_error_control")) {
    if (!control->is_boolean()) keys.fail("solver.sensitivity_error_control", "expected true or false");
    solver.sensitivity_error_control = control->value<bool>().value();
  }
  if (auto n = keys.optional_integer("solver.max_steps")) {
    if (*n < 1) keys.fail("solver.max_steps", "must be a positive integer");
    solver.max_steps = *n;
  }
  if (auto n = keys.optional_integer("solver.max_order")) {
    if (*n < 1 || *n > 5) keys.fail("solver.max_order", "must be an integer from 1 to 5");
    solver.max_order = static_cast<int>(*n);
  }
  if (auto n = keys.optional_integer("solver.max_coupling_iterations")) {
    if (*n < 2) keys.fail("solver.max_coupling_iterations", "must be an integer ≥ 2");
    solver.max_coupling_iterations = static_cast<int>(*n);
  }
}

/// solver.error_estimate: true (2 runs), false (none), or the number of runs, 2 or 3.
int read_error_estimate(KeyReader& keys) {
  const toml::node* node = keys.find("solver.error_estimate");
  if (!node) return 0;
  if (node->is_boolean()) return node->value<bool>().value() ? 2 : 0;
  if (node->is_integer() && (node->value<std::int64_t>() == 2 || node->value<std::int64_t>() == 3))
    return static_cast<int>(node->value<std::int64_t>().value());
  keys.fail("solver.error_estimate", "expected true, false, 2 or 3 (runs in all: Δt, Δt/2[, Δt/4])");
}

AlignmentSegmentSpec read_segment(KeyReader& keys, const std::string& key, const toml::table& table) {
  static const std::set<std::string> allowed{"kind", "length", "radius", "direction", "superelevation", "ramp"};
  for (const auto& [name, node] : table)
    if (!allowed.count(std::string(name.str())))
      keys.fail(key, fmt::format("unknown key '{}' in this segment (allowed: kind, length, radius, direction, "
                                 "superelevation, ramp)", name.str()));
  AlignmentSegmentSpec segment;
  auto text = [&](const char* field) -> std::optional<std::string> {
    if (!table.contains(field)) return std::nullopt;
    if (!table[field].is_string()) keys.fail(key, fmt::format("{} must be a string", field));
    return table[field].value<std::string>();
  };
  auto number = [&](const char* field) -> std::optional<double> {
    if (!table.contains(field)) return std::nullopt;
    const auto value = number_value(table.get(field));
    if (!value || std::isnan(*value)) keys.fail(key, fmt::format("{} must be a number", field));
    return value;
  };
  const auto kind = text("kind");
  if (!kind) keys.fail(key, "kind missing (\"straight\", \"arc\" or \"clothoid\")");
  const auto parsed_kind = segment_kind_from_name(*kind);
  if (!parsed_kind) keys.fail(key, fmt::format("unknown kind \"{}\" (expected straight, arc or clothoid)", *kind));
  segment.kind = *parsed_kind;
  const auto length = number("length");
  if (!length) keys.fail(key, "length missing (m)");
  segment.length = *length;
  if (auto radius = number("radius")) segment.radius = *radius;
  if (auto e = number("superelevation")) segment.superelevation = *e;
  if (auto direction = text("direction")) {
    const auto parsed = curve_direction_from_name(*direction);
    if (!parsed) keys.fail(key, fmt::format("direction \"{}\" must be \"right\" or \"left\"", *direction));
    segment.direction = *parsed;
  }
  if (auto ramp = text("ramp")) {
    const auto parsed = cant_ramp_from_name(*ramp);
    if (!parsed) keys.fail(key, fmt::format("ramp \"{}\" must be \"linear\" or \"cosine\"", *ramp));
    segment.ramp = *parsed;
  }
  return segment;
}

/// The [alignment] table: the short form (one arc, or straight) or a list of segments.
void read_alignment(KeyReader& keys, BridgeSpec& bridge) {
  double length = 0.0;
  for (double L : bridge.spans) length += L;
  const auto radius = keys.optional_number_or_infinity("alignment.radius", "m");
  const auto superelevation = keys.optional_number("alignment.superelevation", "1 (slope)");
  const auto direction = keys.optional_string("alignment.direction");
  const toml::array* segments = keys.optional_table_array("alignment.segments");
  if (segments && (radius || superelevation || direction))
    keys.fail("alignment.segments", "give either segments or the short form (radius, superelevation, direction)");
  try {
    if (segments) {
      std::vector<AlignmentSegmentSpec> specs;
      for (std::size_t i = 0; i < segments->size(); ++i)
        specs.push_back(read_segment(keys, "alignment.segments", *segments->get(i)->as_table()));
      bridge.alignment = std::make_shared<const Alignment>(Alignment::from_segments(specs));
      if (bridge.alignment->length() < length - Alignment::station_tolerance)
        keys.fail("alignment.segments", fmt::format("the segments cover {} m, less than the bridge's {} m",
                                                    bridge.alignment->length(), length));
      return;
    }
    if (!radius && !superelevation && !direction) return;  // straight, level
    if (radius && !(*radius > 0.0)) keys.fail("alignment.radius", "must be positive (m), or inf for a straight");
    const double e = superelevation.value_or(0.0);
    if (std::abs(e) > 0.2) keys.fail("alignment.superelevation", "must be within ±0.2 (a slope: 0.12 = 12 %)");
    if (std::isfinite(radius.value_or(INFINITY)) && e < 0.0)
      keys.fail("alignment.superelevation", "on a curve, give the magnitude (it lifts the outer side)");
    const auto side = curve_direction_from_name(direction.value_or("right"));
    if (!side) keys.fail("alignment.direction", "must be \"right\" or \"left\"");
    bridge.alignment = std::make_shared<const Alignment>(
        Alignment::circular_arc(length, radius.value_or(INFINITY), *side, e));
  } catch (const std::invalid_argument& e) {
    keys.fail(segments ? "alignment.segments" : "alignment", e.what());
  }
}

/// [irregularity.joints]: per joint, or one value for all; the blend shorter than every span.
void read_joints(KeyReader& keys, IrregularitySpec& irregularity, const BridgeSpec& bridge) {
  const char* const keys_of_joints[] = {"irregularity.joints.vertical_step", "irregularity.joints.lateral_step",
                                        "irregularity.joints.kink", "irregularity.joints.length"};
  bool any = false;
  for (const char* key : keys_of_joints) any |= keys.find(key) != nullptr;
  if (!any) return;
  const std::size_t joints = bridge.spans.size() - 1;
  if (joints == 0) keys.fail("irregularity.joints", "a bridge of one span has no joints between spans");
  IrregularitySpec::Joints values;
  const auto per_joint = [&](const std::string& key, const char* unit, double limit) {
    std::vector<double> v;
    if (const toml::node* node = keys.find(key); node && node->is_number()) v.assign(joints, *keys.optional_number(key, unit));
    else if (node) v = *keys.optional_numbers(key, unit);
    else v.assign(joints, 0.0);
    if (v.size() != joints)
      keys.fail(key, fmt::format("{} value(s) for the bridge's {} joint(s): give one for all or one per joint",
                                 v.size(), joints));
    for (double x : v)
      if (std::abs(x) > limit) keys.fail(key, fmt::format("{} {} is beyond ±{} {}", x, unit, limit, unit));
    return v;
  };
  values.vertical_step = per_joint("irregularity.joints.vertical_step", "m", 0.05);
  values.lateral_step = per_joint("irregularity.joints.lateral_step", "m", 0.05);
  values.kink = per_joint("irregularity.joints.kink", "rad", 0.05);
  if (auto length = keys.optional_number("irregularity.joints.length", "m")) {
    double shortest = INFINITY;
    for (double L : bridge.spans) shortest = std::min(shortest, L);
    if (!(*length > 0.0) || *length >= shortest)
      keys.fail("irregularity.joints.length", fmt::format("must be positive and shorter than the shortest span ({} m)",
                                                          shortest));
    values.length = *length;
  }
  irregularity.joints = values;
}

void read_irregularity(KeyReader& keys, IrregularitySpec& irregularity, const std::filesystem::path& file) {
  const auto names = spectrum_names();
  auto profile = [&](const std::string& key, std::string& target, std::optional<std::filesystem::path>& table,
                     std::optional<std::array<double, 3>>& rational) {
    const auto name = keys.optional_string(key);
    if (!name) return;
    target = *name;
    if (target == "table") {
      const auto path = keys.optional_string(key + "_table");
      if (!path) keys.fail(key + "_table", "missing: the CSV of (omega_rad_per_m, psd_m2_per_rad_per_m) for \"table\"");
      table = file.parent_path() / *path;
    } else if (target == "rational") {
      const auto coefficients = keys.optional_numbers(key + "_rational", "α, β, n");
      if (!coefficients || coefficients->size() != 3 || (*coefficients)[0] <= 0 || (*coefficients)[1] <= 0 ||
          (*coefficients)[2] <= 0)
        keys.fail(key + "_rational", "expected [alpha, beta, n], all positive, for S(Ω) = α/(Ω^n + β^n)");
      rational = std::array<double, 3>{(*coefficients)[0], (*coefficients)[1], (*coefficients)[2]};
    } else if (std::find(names.begin(), names.end(), target) == names.end()) {
      keys.fail(key, fmt::format("unknown spectrum (expected one of: {}, rational, table)", fmt::join(names, ", ")));
    }
  };
  std::optional<std::array<double, 3>> unused_rational;
  std::optional<std::filesystem::path> unused_table;
  profile("irregularity.vertical", irregularity.vertical, irregularity.vertical_table, irregularity.vertical_rational);
  profile("irregularity.lateral", irregularity.lateral, irregularity.lateral_table, irregularity.lateral_rational);
  if (auto stabilising = keys.optional_string("irregularity.stabilising")) {
    if (std::find(names.begin(), names.end(), *stabilising) == names.end())
      keys.fail("irregularity.stabilising", fmt::format("unknown spectrum (expected one of: {})", fmt::join(names, ", ")));
    irregularity.stabilising = *stabilising;
  }
  if (auto seed = keys.optional_integer("irregularity.seed")) {
    if (*seed < 0) keys.fail("irregularity.seed", "must be a non-negative integer");
    irregularity.seed = static_cast<std::uint64_t>(*seed);
  }
  irregularity.wavelength_min = checked(keys, "irregularity.wavelength_min",
                                        keys.number_or("irregularity.wavelength_min", irregularity.wavelength_min, "m"),
                                        positive, "must be positive (m)");
  irregularity.wavelength_max = checked(keys, "irregularity.wavelength_max",
                                        keys.number_or("irregularity.wavelength_max", irregularity.wavelength_max, "m"),
                                        positive, "must be positive (m)");
  if (!(irregularity.wavelength_min < irregularity.wavelength_max))
    keys.fail("irregularity.wavelength_max", fmt::format("must exceed wavelength_min ({} m)", irregularity.wavelength_min));
  if (auto n = keys.optional_integer("irregularity.components")) {
    if (*n < 1 || *n > 1000000) keys.fail("irregularity.components", "must be an integer from 1 to 1000000");
    irregularity.components = static_cast<int>(*n);
  }
  if (auto measured = keys.optional_string("irregularity.measured")) irregularity.measured = file.parent_path() / *measured;
  irregularity.vertical_scale =
      checked(keys, "irregularity.vertical_scale", keys.number_or("irregularity.vertical_scale", 1.0, "1"),
              [](double x) { return std::isfinite(x) && x >= 0.0; }, "must be a finite factor ≥ 0");
  irregularity.lateral_scale =
      checked(keys, "irregularity.lateral_scale", keys.number_or("irregularity.lateral_scale", 1.0, "1"),
              [](double x) { return std::isfinite(x) && x >= 0.0; }, "must be a finite factor ≥ 0");
}

/// One table of an [[output.*points]] or [[output.sections]] array: its keys checked against
/// those allowed, then its fields read, every error under the array's key as "point N: …"
/// ("section N: …"), or "point N (NAME): …" once the name is known.
class PointEntry {
 public:
  PointEntry(KeyReader& keys, std::string array, std::size_t index, const toml::table& table,
             const std::vector<std::string>& allowed)
      : keys_(keys), array_(std::move(array)), number_(index + 1), table_(table) {
    if (const auto unknown = first_unknown_key(table, allowed))
      fail(fmt::format("unknown key '{}' (allowed: {})", unknown->first, fmt::join(allowed, ", ")));
  }

  [[noreturn]] void fail(const std::string& why) const {
    const char* noun = array_ == "output.sections" ? "section" : "point";
    keys_.fail(array_, fmt::format("{} {}{}", noun, number_, why.starts_with("(") ? " " + why : ": " + why));
  }
  [[noreturn]] void fail_named(const std::string& why) const { fail(fmt::format("({}): {}", name_, why)); }

  /// The point's name, non-empty, without , . " or spaces; with `taken`, also none of those
  /// and not starting with span or car (it is added to them).
  const std::string& name(std::set<std::string>* taken) {
    const auto name = table_["name"].value<std::string>();
    if (!name || name->empty() || name->find_first_of(",.\" ") != std::string::npos)
      fail("name must be a non-empty string without , . \" or spaces");
    if (taken && (!taken->insert(*name).second || name->starts_with("span") || name->starts_with("car")))
      fail(fmt::format("name \"{}\" is taken (or starts with span/car)", *name));
    name_ = *name;
    return name_;
  }

  [[nodiscard]] bool contains(const char* key) const { return table_.contains(key); }
  [[nodiscard]] std::optional<std::int64_t> integer(const char* key) const { return integer_value(table_.get(key)); }
  [[nodiscard]] std::optional<double> number(const char* key) const { return number_value(table_.get(key)); }
  [[nodiscard]] std::optional<std::string> text(const char* key) const { return table_[key].value<std::string>(); }
  [[nodiscard]] const toml::array* array(const char* key) const { return table_[key].as_array(); }

  /// The girder station of the entry: `span` (1-based, of `spans`) and `at` (a fraction of
  /// it); `why` is added to each error.
  std::pair<int, double> girder_station(std::size_t spans, const std::string& why) const {
    const auto span = integer("span");
    if (!span || *span < 1 || *span > static_cast<std::int64_t>(spans))
      fail_named(fmt::format("span must be an integer from 1 to {}{}", spans, why));
    const auto at = number("at");
    if (!at || !(*at >= 0.0 && *at <= 1.0)) fail_named("at must be a fraction of the span in [0, 1]" + why);
    return {static_cast<int>(*span), *at};
  }

  /// The coordinate `axis` (m) where it is given: a finite number, within ±limit if one is set.
  [[nodiscard]] std::optional<double> coordinate(const char* axis, std::optional<double> limit = {}) const {
    if (!table_.contains(axis)) return std::nullopt;
    const auto value = number(axis);
    if (!value || !std::isfinite(*value) || (limit && std::abs(*value) > *limit))
      fail_named(limit ? fmt::format("{} must be a number within ±{} (m)", axis, *limit)
                       : fmt::format("{} must be a number (m)", axis));
    return value;
  }

 private:
  KeyReader& keys_;
  std::string array_;
  std::size_t number_;
  const toml::table& table_;
  std::string name_;
};

/// The tables of [[key]], each as a PointEntry.
template <class Read>
void read_point_entries(KeyReader& keys, const std::string& key, const std::vector<std::string>& allowed, Read read) {
  const toml::array* points = keys.optional_table_array(key);
  if (!points) return;
  for (std::size_t i = 0; i < points->size(); ++i) {
    PointEntry entry(keys, key, i, *points->get(i)->as_table(), allowed);
    read(entry);
  }
}

void read_output(KeyReader& keys, OutputSpec& output, const BridgeSpec& bridge) {
  std::set<std::string> names;
  read_point_entries(keys, "output.points", {"name", "span", "at", "y", "z", "direction"}, [&](PointEntry& entry) {
    ObservationPoint point;
    point.name = entry.name(&names);
    std::tie(point.span, point.at) = entry.girder_station(bridge.spans.size(), "");
    // The offset lies on or inside the girder's outline (a rectangle around the centroid).
    const auto offset = [&](const char* axis, double half, const char* extent) {
      const auto value = entry.coordinate(axis);
      if (!value) return 0.0;
      if (std::abs(*value) > half * (1 + 1e-12))
        entry.fail_named(fmt::format("{} = {} m lies outside the girder's section ({} within ±{} m, half its {})",
                                     axis, *value, axis, half, extent));
      return *value;
    };
    point.y = offset("y", 0.5 * bridge.outline.width, "width");
    point.z = offset("z", 0.5 * bridge.outline.depth, "depth");
    if (entry.contains("direction")) {
      static const std::map<std::string, SensorDirection, std::less<>> directions{
          {"lateral", SensorDirection::lateral}, {"vertical", SensorDirection::vertical},
          {"section_lateral", SensorDirection::section_lateral}, {"section_normal", SensorDirection::section_normal},
          {"tangent", SensorDirection::tangent}};
      const auto text = entry.text("direction");
      const auto found = text ? directions.find(*text) : directions.end();
      if (found == directions.end())
        entry.fail_named(fmt::format("direction {} must be \"lateral\", \"vertical\", \"section_lateral\", "
                                     "\"section_normal\" or \"tangent\"", text ? "\"" + *text + "\"" : "(not a string)"));
      point.direction = found->second;
    }
    output.points.push_back(point);
  });
  const int piers = bridge.supports.piers ? static_cast<int>(bridge.spans.size()) - 1 : 0;
  read_point_entries(keys, "output.support_points", {"name", "pier", "location", "x", "y", "z", "direction"},
                     [&](PointEntry& entry) {
    SupportObservationPoint point;
    point.name = entry.name(&names);
    const auto pier = entry.integer("pier");
    if (!pier || *pier < 1 || *pier > piers)
      entry.fail_named(piers == 0 ? "the bridge has no piers (bridge.supports.type = \"piers\" with 2 or more spans)"
                                  : fmt::format("pier must be an integer from 1 to {} (the support lines between spans)",
                                                piers));
    point.pier = static_cast<int>(*pier);
    const std::string location = entry.text("location").value_or("pier_top");
    if (location == "pier_top") point.location = SupportLocation::pier_top;
    else if (location == "cap_end_outside") point.location = SupportLocation::cap_end_outside;
    else if (location == "cap_end_inside") point.location = SupportLocation::cap_end_inside;
    else entry.fail_named(fmt::format("location \"{}\" must be \"pier_top\", \"cap_end_outside\" or \"cap_end_inside\"",
                                      location));
    if (point.location != SupportLocation::pier_top && !(bridge.supports.pier.cap_length > 0.0))
      entry.fail_named(fmt::format("location \"{}\" needs a cap beam (bridge.piers.cap.length > 0)", location));
    for (auto [axis, target] : {std::pair{"x", &point.x}, std::pair{"y", &point.y}, std::pair{"z", &point.z}})
      if (const auto value = entry.coordinate(axis, 50.0)) *target = *value;
    if (entry.contains("direction")) {
      const auto text = entry.text("direction");
      if (text == "lateral") point.direction = SensorDirection::lateral;
      else if (text == "vertical") point.direction = SensorDirection::vertical;
      else if (text == "tangent") point.direction = SensorDirection::tangent;
      else entry.fail_named(fmt::format("direction {} must be \"lateral\", \"vertical\" or \"tangent\" (a pier has no "
                                        "canted section)", text ? "\"" + *text + "\"" : "(not a string)"));
    }
    output.support_points.push_back(point);
  });
  read_point_entries(keys, "output.car_points", {"name", "car", "x", "y", "z"}, [&](PointEntry& entry) {
    CarObservationPoint point;
    point.name = entry.name(nullptr);
    const auto car = entry.integer("car");
    if (!car || *car < 1) entry.fail_named("car must be a positive integer");
    point.car = static_cast<int>(*car);
    for (auto [axis, target] : {std::pair{"x", &point.x}, std::pair{"y", &point.y}, std::pair{"z", &point.z}})
      if (const auto value = entry.coordinate(axis)) *target = *value;
    for (const CarObservationPoint& other : output.car_points)
      if (other.car == point.car && other.name == point.name)
        entry.fail_named(fmt::format("car {} has this point twice", point.car));
    output.car_points.push_back(point);
  });
  read_point_entries(keys, "output.sections", {"name", "span", "at", "components"}, [&](PointEntry& entry) {
    SectionObservation section;
    section.name = entry.name(&names);
    std::tie(section.span, section.at) = entry.girder_station(bridge.spans.size(), " (a section of the girder)");
    if (entry.contains("components")) {
      const toml::array* components = entry.array("components");
      const std::string allowed = fmt::format("\"{}\"", fmt::join(kSectionComponentNames, "\", \""));
      if (!components || components->empty())
        entry.fail_named(fmt::format("components must be a non-empty array of {}", allowed));
      section.components.fill(false);
      for (const toml::node& item : *components) {
        const auto name = item.value<std::string>();
        const auto found = name ? std::find(kSectionComponentNames.begin(), kSectionComponentNames.end(), *name)
                                : kSectionComponentNames.end();
        if (found == kSectionComponentNames.end())
          entry.fail_named(fmt::format("component {} is not a section force (one of {})",
                                       name ? "\"" + *name + "\"" : "(not a string)", allowed));
        section.components[static_cast<std::size_t>(found - kSectionComponentNames.begin())] = true;
      }
    }
    output.sections.push_back(section);
  });
  if (auto method = keys.optional_string("output.recovery")) {
    if (*method == "mode-acceleration") output.recovery = ForceRecoveryMethod::mode_acceleration;
    else if (*method == "mode-displacement") output.recovery = ForceRecoveryMethod::mode_displacement;
    else keys.fail("output.recovery", "must be \"mode-acceleration\" or \"mode-displacement\"");
  }
  output.rate = checked(keys, "output.rate", keys.number_or("output.rate", output.rate, "Hz"), positive,
                        "must be positive (Hz)");
  if (auto duration = keys.optional_number("output.duration", "s"))
    output.duration = checked(keys, "output.duration", *duration, positive, "must be positive (s)");
  if (auto forces = keys.find("output.bridge_forces")) {
    if (!forces->is_boolean()) keys.fail("output.bridge_forces", "expected true or false");
    output.bridge_forces = forces->value<bool>().value();
  }
  if (auto suspension = keys.find("output.suspension")) {
    if (!suspension->is_boolean()) keys.fail("output.suspension", "expected true or false");
    output.suspension = suspension->value<bool>().value();
  }
  if (auto tyres = keys.find("output.tyres")) {
    if (!tyres->is_boolean()) keys.fail("output.tyres", "expected true or false");
    output.tyres = tyres->value<bool>().value();
  }
  if (auto history = keys.optional_string("output.history")) {
    if (*history == "csv") output.history = HistoryFile::csv;
    else if (*history == "peaks") output.history = HistoryFile::peaks;
    else keys.fail("output.history", "must be \"csv\" or \"peaks\"");
  }
  if (auto format = keys.optional_string("output.format")) {
    if (*format == "csv") {
      output.format = OutputFormat::csv;
    } else if (*format == "hdf5") {
      if (!MONOVBI_HDF5)
        keys.fail("output.format", "this build of monovbi has no HDF5 (libhdf5-dev was not found when it was "
                                   "configured: scripts/setup.sh installs it); use \"csv\"");
      output.format = OutputFormat::hdf5;
      // A column's name is a dataset's name in results.h5, where / separates groups.
      const auto check = [&](const std::string& array, const std::string& name) {
        if (name.find('/') != std::string::npos)
          keys.fail(array, fmt::format("name \"{}\" holds a /, which results.h5 (output.format = \"hdf5\") "
                                       "cannot hold in a column's name", name));
      };
      for (const auto& p : output.points) check("output.points", p.name);
      for (const auto& p : output.support_points) check("output.support_points", p.name);
      for (const auto& p : output.car_points) check("output.car_points", p.name);
      for (const auto& p : output.sections) check("output.sections", p.name);
    } else {
      keys.fail("output.format", "must be \"csv\" or \"hdf5\"");
    }
  }
}

/// [[output.car_points]] against the train: a car that exists, a point inside its body's
/// envelope (its length and width; up to 5 m above the running surface), a free name.
void check_car_points(KeyReader& keys, const Scenario& scenario) {
  const auto& points = scenario.output.car_points;
  if (points.empty()) return;
  if (scenario.vehicle.type != VehicleType::monorail)
    keys.fail("output.car_points", "car points need a monorail train (vehicle.type = \"monorail\")");
  const std::vector<MonorailCarParameters> cars = monorail_cars(scenario.vehicle);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const CarObservationPoint& point = points[i];
    auto fail = [&](const std::string& why) {
      keys.fail("output.car_points", fmt::format("point {} ({}): {}", i + 1, point.name, why));
    };
    if (point.car > static_cast<int>(cars.size()))
      fail(fmt::format("car {} does not exist: the train has {} car(s)", point.car, cars.size()));
    const MonorailCarParameters& car = cars[static_cast<std::size_t>(point.car - 1)];
    if (std::abs(point.x) > 0.5 * car.length)
      fail(fmt::format("x = {} m lies outside the {} m long body (x within ±{} m of its centre)", point.x, car.length,
                       0.5 * car.length));
    if (std::abs(point.y) > 0.5 * car.width)
      fail(fmt::format("y = {} m lies outside the {} m wide body", point.y, car.width));
    if (point.z < 0.0 || point.z > 5.0) fail(fmt::format("z = {} m must be from 0 to 5 m above the running surface", point.z));
    if (point.name == "floor1" || point.name == "floor2") fail("the name is taken (the floor above each bogie)");
  }
}

/// The limits of scenario.hpp: bridge unknowns, history rows, irregularity work and memory.
/// Refuses a motion the model cannot run: a start off the track, a speed change beyond the
/// running tyres' adhesion, a train that never leaves the bridge with no output.duration.
void check_motion(KeyReader& keys, const Scenario& scenario, const VehicleModel& vehicle, double bridge_length) {
  const VehicleSpec& spec = scenario.vehicle;
  const MotionLaw& motion = spec.motion;
  if (!spec.motion_given) return;
  const double start = motion.start_station(), train = vehicle.length();
  if (start < -train || start > bridge_length)
    keys.fail("vehicle.motion.start_station",
              fmt::format("the head at {:g} m is off the track: it must be on the bridge (0 … {:g} m) or on the "
                          "approach within the train's length ({:g} m) before it", start, bridge_length, train));
  if (spec.type == VehicleType::monorail) {
    double mu = INFINITY;
    for (const MonorailCarParameters& car : monorail_cars(spec)) mu = std::min(mu, car.adhesion_coefficient);
    const double limit = mu * kGravity;
    if (motion.max_abs_acceleration() > limit)
      keys.fail(spec.motion_key,
                fmt::format("|a| = {:g} m/s² is beyond the running tyres' adhesion μ·g = {:g} × {:g} = {:.3g} m/s² "
                            "(vehicle.parameters.adhesion_coefficient)", motion.max_abs_acceleration(), mu, kGravity,
                            limit));
  }
  if (!scenario.output.duration && !motion.time_at(bridge_length + train))
    keys.fail("vehicle.motion", fmt::format("the train stops at {:.6g} m, before its tail leaves the bridge: give "
                                            "output.duration (s)", motion.station(motion.knots().back().t)));
}

void check_limits(KeyReader& keys, const Scenario& scenario, bool allow_large_output) {
  const BridgeSpec& bridge = scenario.bridge;
  const double spans = static_cast<double>(bridge.spans.size());
  double nodes = spans * bridge.elements_per_span + 1;
  if (bridge.supports.piers)
    nodes += (spans - 1) * (bridge.supports.pier.elements + 2 * bridge.supports.pier.cap_elements + 3);
  const double unknowns = 6 * nodes;
  if (unknowns > kMaxBridgeUnknowns)
    keys.fail("bridge.elements_per_span",
              fmt::format("{:.0f} span(s) of {} elements{} give ≈ {:.0f} bridge unknowns, more than the {:.0f} a "
                          "run may have (it would need ≈ {} of memory)", spans, bridge.elements_per_span,
                          bridge.supports.piers ? " on piers" : "", unknowns, kMaxBridgeUnknowns,
                          readable_bytes(unknowns * kBytesPerBridgeUnknown)));

  VehicleModel vehicle;
  try {
    vehicle = make_vehicle(scenario.vehicle, bridge);
  } catch (const std::invalid_argument& e) {
    keys.fail("vehicle", e.what());
  }
  check_car_points(keys, scenario);
  double length = 0.0;
  for (double L : bridge.spans) length += L;
  const MotionLaw& motion = scenario.vehicle.motion;
  check_motion(keys, scenario, vehicle, length);
  const double crossing = default_duration(motion, vehicle.length(), length);
  const double duration = scenario.output.duration.value_or(crossing);
  const double rows = std::floor(duration * scenario.output.rate) + 1;
  double columns = 1 + 4 * spans;
  for (const ObservationPoint& point : scenario.output.points) columns += point.direction ? 7 : 4;
  for (const SupportObservationPoint& point : scenario.output.support_points) columns += point.direction ? 7 : 4;
  columns += 2 * static_cast<double>(scenario.output.car_points.size());
  columns += 6 * static_cast<double>(scenario.output.sections.size());
  for (const VehicleBody& body : vehicle.bodies) columns += 2 + 2 * static_cast<double>(body.points.size());
  if (rows > kMaxOutputRows && !allow_large_output)
    keys.fail(scenario.output.duration ? "output.duration" : "output.rate",
              fmt::format("{:g} Hz over {:g} s gives {:.0f} history rows, more than {:.0f} (≈ {} of memory for {:.0f} "
                          "columns); lower output.rate, or run with --force", scenario.output.rate, duration, rows,
                          kMaxOutputRows, readable_bytes(rows * (8 * columns + 32)), columns));

  const IrregularitySpec& irregularity = scenario.irregularity;
  if (!irregularity.measured && !irregularity.smooth()) {
    double profiles = 0;
    for (const std::string* name : {&irregularity.vertical, &irregularity.lateral})
      if (*name != "none") profiles += 1;
    if (irregularity.stabilising && *irregularity.stabilising != "none") profiles += 1;
    // The stations the contacts travel over (Simulation), on a grid of 8 intervals per λ_min.
    const double stations_length =
        vehicle.length() + 2 * kIrregularityMargin + motion.station(std::max(crossing, duration)) - motion.start_station();
    const double stations = std::ceil(stations_length * 8 / irregularity.wavelength_min) + 1;
    const double terms = profiles * stations * irregularity.components;
    const double bytes = profiles * stations * 72;  // 6 coefficients per interval, 3 values per node
    if (terms > kMaxIrregularityTerms || bytes > kMaxIrregularityBytes)
      keys.fail("irregularity.components",
                fmt::format("{:g} profile(s) × {:.3g} grid stations (8 per wavelength_min over {:.0f} m) × {} "
                            "components = {:.3g} terms (limit {:.0e}), grids of ≈ {} (limit {}); raise "
                            "irregularity.wavelength_min or lower irregularity.components",
                            profiles, stations, stations_length, irregularity.components, terms,
                            kMaxIrregularityTerms, readable_bytes(bytes), readable_bytes(kMaxIrregularityBytes)));
  }
}

}  // namespace

BuiltInDefaults built_in_defaults(VehicleType type) {
  switch (type) {
    // The train: the fastest setting at ≤ 1 % peak error on the girder and car-body
    // accelerations (docs/benchmarks.md, "Work–precision: the default scenario"), on the
    // bridge reduced to 200 Hz with one correction station per span, within 1 % of the
    // finite-element bridge over the 69 cases of docs/validation.md.
    case VehicleType::monorail: return {"newmark-staggered", 1e-3, true};
    // The sprung mass: the fastest at ≤ 1 % damped, raw (docs/benchmarks.md, "Work–precision:
    // the Yang & Yau sprung mass"); no study chose a reduction for it.
    case VehicleType::sprung_mass: return {"newmark-staggered", 5e-4, false};
    // A moving force has no study of its own: Newmark's average acceleration at the
    // paper's step, on the finite-element bridge.
    case VehicleType::moving_force: return {"newmark", 1e-4, false};
  }
  throw std::logic_error("unknown vehicle type");
}

Override parse_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError(fmt::format("--set {}: expected KEY=VALUE, e.g. vehicle.speed_kmh=50", assignment));
  const std::string key = assignment.substr(0, eq);
  const bool bad_key = key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos ||
                       key.find_first_of(" \t\"'[]{}#=") != std::string::npos;
  if (bad_key)
    throw ScenarioError(fmt::format("--set {}: '{}' is not a key (names joined by dots, e.g. vehicle.speed_kmh)",
                                    assignment, key));
  return {key, assignment.substr(eq + 1)};
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<Override>& overrides,
                       bool allow_large_output) {
  return load_scenario(parse_toml_file(file), file, overrides, allow_large_output);
}

toml::table overridden_table(const std::filesystem::path& file, const std::vector<Override>& overrides) {
  toml::table root = parse_toml_file(file);
  std::set<std::string> overridden;
  for (const Override& o : overrides) {
    apply_override(root, o, file.string());
    overridden.insert(o.key);
  }
  drop_other_units(root, overridden);
  for (const char* key : {"vehicle.motion.table", "irregularity.vertical_table", "irregularity.lateral_table",
                          "irregularity.measured"})
    if (toml::node* node = root.at_path(key).node(); node && node->is_string()) {
      const std::filesystem::path path = node->as_string()->get();
      if (path.is_relative()) *node->as_string() = std::filesystem::absolute(file.parent_path() / path).string();
    }
  return root;
}

Scenario load_scenario(toml::table root, const std::filesystem::path& file, const std::vector<Override>& overrides,
                       bool allow_large_output) {
  // The overrides are applied to root.
  std::set<std::string> overridden;
  for (const Override& o : overrides) {
    apply_override(root, o, file.string());
    overridden.insert(o.key);
  }
  drop_other_units(root, overridden);

  KeyReader keys(root, file.string(), overridden);
  Scenario scenario;
  scenario.file = file;
  // The tables are read one after another; once one has been read, any key left in it is
  // unknown, and is reported before a bad value found in a later table.
  std::vector<std::string> read_tables;
  auto stage = [&](const char* table, const auto& read) {
    try {
      read();
    } catch (const ScenarioError&) {
      keys.reject_unknown_in_tables(read_tables);
      throw;
    }
    read_tables.emplace_back(table);
  };
  scenario.name = keys.optional_string("name").value_or(file.stem().string());
  if (scenario.name.empty() || scenario.name.find_first_of("/\\") != std::string::npos || scenario.name == "." ||
      scenario.name == "..")
    keys.fail("name", "must be a non-empty name usable as a folder (no slashes)");
  keys.reject_unknown_values_at_root({"bridge", "alignment", "vehicle", "solver", "output", "irregularity"});
  ReductionChoice reduction;
  stage("bridge", [&] {
    read_bridge(keys, scenario.bridge);
    if (auto rigid = keys.find("bridge.rigid")) {
      if (!rigid->is_boolean()) keys.fail("bridge.rigid", "expected true or false");
      scenario.rigid_bridge = rigid->value<bool>().value();
    }
    reduction = read_reduction(keys, scenario.rigid_bridge);
    read_span_window(keys, scenario.spans_modelled);
  });
  stage("alignment", [&] { read_alignment(keys, scenario.bridge); });
  stage("vehicle", [&] {
    read_vehicle(keys, scenario.vehicle, file);
    if (scenario.vehicle.type == VehicleType::monorail) {
      // Tyre heights must lie on the girder's side faces.
      MonorailCarParameters car = monorail_cars(scenario.vehicle).front();
      for (const char* name : {"guide_depth", "stabilising_depth"})
        if (!(*monorail_parameter(car, name) < scenario.bridge.outline.depth))
          keys.fail(std::string("vehicle.parameters.") + name,
                    fmt::format("{} m below the running surface lies outside the {} m deep girder "
                                "(bridge.section.depth)", *monorail_parameter(car, name), scenario.bridge.outline.depth));
      // A bump stop softer than the air springs it backs would not stop anything.
      const double suspension = 2 * car.air_lateral_stiffness;  // per bogie
      if (car.lateral_stop_stiffness < suspension)
        keys.fail("vehicle.parameters.lateral_stop_stiffness",
                  fmt::format("{} N/m is below the secondary suspension's own lateral stiffness per bogie, {} N/m "
                              "(2 × air_lateral_stiffness): a stop must be stiffer than the springs it limits",
                              car.lateral_stop_stiffness, suspension));
    }
  });
  const BuiltInDefaults defaults = built_in_defaults(scenario.vehicle.type);
  if (reduction.modal.value_or(defaults.reduced_bridge && !scenario.rigid_bridge)) scenario.reduction = reduction.spec;
  stage("solver", [&] {
    scenario.solver.name = defaults.solver;
    scenario.solver.dt = defaults.dt;
    read_solver(keys, scenario.solver);
    scenario.error_estimate_runs = read_error_estimate(keys);
  });
  stage("output", [&] {
    read_output(keys, scenario.output, scenario.bridge);
    if (scenario.output.suspension.value_or(false) && scenario.vehicle.type != VehicleType::monorail)
      keys.fail("output.suspension", "the suspension's columns need a monorail train (vehicle.type = \"monorail\")");
  });
  stage("irregularity", [&] {
    read_irregularity(keys, scenario.irregularity, file);
    read_joints(keys, scenario.irregularity, scenario.bridge);
  });
  keys.reject_unknown();
  check_limits(keys, scenario, allow_large_output);
  return scenario;
}

}  // namespace monovbi
