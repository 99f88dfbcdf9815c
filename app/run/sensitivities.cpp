#include "app/run/sensitivities.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "app/scenario/model_from_scenario.hpp"
#include "model/vehicle/monorail.hpp"

namespace monovbi {
namespace {

constexpr std::string_view kVehicleParameters = "vehicle.parameters.";

/// The value of a key that names one number of the scenario directly, with its unit.
struct DirectKey {
  const char* key;
  const char* unit;
  double (*read)(const Scenario&);
  bool (*applies)(const Scenario&);
};

bool always(const Scenario&) { return true; }
bool has_piers(const Scenario& s) { return s.bridge.supports.piers; }
bool is_sprung_mass(const Scenario& s) { return s.vehicle.type == VehicleType::sprung_mass; }
bool is_moving_force(const Scenario& s) { return s.vehicle.type == VehicleType::moving_force; }
bool is_monorail(const Scenario& s) { return s.vehicle.type == VehicleType::monorail; }

const std::vector<DirectKey>& direct_keys() {
  static const std::vector<DirectKey> keys{
      {"bridge.section.E", "Pa", [](const Scenario& s) { return s.bridge.section.E; }, always},
      {"bridge.section.G", "Pa", [](const Scenario& s) { return s.bridge.section.G; }, always},
      {"bridge.section.I_vertical", "m^4", [](const Scenario& s) { return s.bridge.section.I_vertical; }, always},
      {"bridge.section.I_lateral", "m^4", [](const Scenario& s) { return s.bridge.section.I_lateral; }, always},
      {"bridge.section.J", "m^4", [](const Scenario& s) { return s.bridge.section.J; }, always},
      {"bridge.section.mass_per_length", "kg/m", [](const Scenario& s) { return s.bridge.section.mass_per_length; },
       always},
      {"bridge.damping.ratio", "1", [](const Scenario& s) { return s.bridge.damping_ratio; }, always},
      {"bridge.piers.height", "m", [](const Scenario& s) { return s.bridge.supports.pier.height; }, has_piers},
      {"bridge.piers.section.E", "Pa", [](const Scenario& s) { return s.bridge.supports.pier.section.E; }, has_piers},
      {"irregularity.vertical_scale", "1", [](const Scenario& s) { return s.irregularity.vertical_scale; },
       [](const Scenario& s) { return !s.irregularity.smooth(); }},
      {"irregularity.lateral_scale", "1", [](const Scenario& s) { return s.irregularity.lateral_scale; },
       [](const Scenario& s) { return !s.irregularity.smooth(); }},
      {"vehicle.mass", "kg", [](const Scenario& s) { return s.vehicle.mass; }, is_sprung_mass},
      {"vehicle.stiffness", "N/m", [](const Scenario& s) { return s.vehicle.stiffness; }, is_sprung_mass},
      {"vehicle.damping", "N*s/m", [](const Scenario& s) { return s.vehicle.damping; }, is_sprung_mass},
      {"vehicle.force", "N", [](const Scenario& s) { return s.vehicle.force; }, is_moving_force},
      {"vehicle.passenger_density", "1/m^2", [](const Scenario& s) { return s.vehicle.passenger_density; },
       is_monorail},
      {"vehicle.passenger_mass", "kg", [](const Scenario& s) { return s.vehicle.passenger_mass; }, is_monorail},
  };
  return keys;
}

[[noreturn]] void refuse(const Scenario& scenario, const std::string& key, const std::string& why,
                         std::string_view option = "--sensitivities") {
  throw ScenarioError(fmt::format("{}: {} {}: {}", scenario.file.string(), option, key, why));
}

/// A [vehicle.parameters] estimate: its value, the same in every car.
DifferentiableParameter car_parameter(const Scenario& scenario, const std::string& key, std::string_view option) {
  const std::string name = key.substr(kVehicleParameters.size());
  if (!is_monorail(scenario)) refuse(scenario, key, "[vehicle.parameters] belongs to a monorail train", option);
  std::vector<MonorailCarParameters> cars = monorail_cars(scenario.vehicle);
  std::optional<double> value;
  for (MonorailCarParameters& car : cars) {
    const double* entry = monorail_parameter(car, name);
    if (!entry) refuse(scenario, key, "not a [vehicle.parameters] name (see docs/vehicle.md)", option);
    if (value && *value != *entry)
      refuse(scenario, key, fmt::format("differs between the cars ({:g} and {:g}): [vehicle.parameters] sets every car "
                                        "alike, so a change of it would change more than this parameter",
                                        *value, *entry),
             option);
    value = *entry;
  }
  return {key, "", *value};  // its unit is in docs/vehicle.md's table, not here
}

/// The history's columns a sensitivity is reported for: the motion law's own columns (set,
/// not computed) are not.
bool differentiated(const std::string& column) {
  return column != "t" && column != "station" && column != "speed" && column != "acceleration";
}

/// A neighbour of the scenario: the same file and overrides with `key` set to `value`.
Scenario neighbour_scenario(const std::filesystem::path& file, std::vector<Override> overrides, const std::string& key,
                            double value, bool force) {
  overrides.push_back({key, fmt::format("{:.17g}", value)});
  return load_scenario(file, overrides, force);
}

/// How many times |D(h) − D(2h)| the finite differences' error bound is: that difference is
/// three times D(h)'s truncation c·h² but only about one standard deviation of its noise (the
/// reruns' solver noise in D grows as 1/h, so D(2h) carries half of it).
constexpr double kErrorBoundFactor = 3.0;

/// study.table's columns and summary for one parameter from its column derivatives
/// ∂(column)/∂ε (derivative, rows as the history's) and, for finite differences, the same at
/// twice the step (coarse), whose difference from them bounds their error. A peak's
/// derivative is its reading's, signed, at the run's peak time, by either method: the
/// magnitude's derivative where the peak does not move to another sample.
void add_parameter(const History& history, const DifferentiableParameter& parameter, const History& derivative,
                   const History* coarse, SensitivityStudy& study) {
  const double p = parameter.nominal;
  nlohmann::ordered_json peaks = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < history.columns.size(); ++k) {
    const std::string& column = history.columns[k];
    if (!differentiated(column)) continue;
    const std::string unit = parameter.unit.empty() ? history.units[k] + "/(parameter unit)"
                                                    : history.units[k] + "/" + parameter.unit;
    study.table.columns.push_back(sensitivity_column(column, parameter.key));
    study.table.units.push_back(unit);
    double history_error = 0.0;
    for (std::size_t row = 0; row < derivative.rows.size(); ++row) {
      study.table.rows[row].push_back(derivative.rows[row][k] / p);
      if (coarse) history_error = std::max(history_error, std::abs(derivative.rows[row][k] - coarse->rows[row][k]));
    }
    // The peak: the reading of largest |value| (its first, on a tie).
    std::size_t at = 0;
    for (std::size_t row = 1; row < history.rows.size(); ++row)
      if (std::abs(history.rows[row][k]) > std::abs(history.rows[at][k])) at = row;
    const double peak = std::abs(history.rows[at][k]);
    const double sign = history.rows[at][k] < 0.0 ? -1.0 : 1.0;
    const double by_epsilon = sign * derivative.rows[at][k];
    nlohmann::ordered_json entry{{"peak", peak}, {"time", history.rows[at][0]}, {"derivative", by_epsilon / p}};
    entry["normalised"] = peak > 0.0 ? nlohmann::ordered_json(by_epsilon / peak) : nlohmann::ordered_json(nullptr);
    if (coarse) {
      entry["derivative_error"] =
          kErrorBoundFactor * std::abs(derivative.rows[at][k] - coarse->rows[at][k]) / std::abs(p);
      entry["history_error"] = kErrorBoundFactor * history_error / std::abs(p);
    }
    peaks[column] = std::move(entry);
  }
  study.summary["parameters"][parameter.key] = {
      {"value", p}, {"unit", parameter.unit.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(parameter.unit)},
      {"peaks", std::move(peaks)}};
}

}  // namespace

const std::vector<std::string>& differentiable_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> names;
    for (const DirectKey& key : direct_keys()) names.emplace_back(key.key);
    names.push_back(std::string(kVehicleParameters) + "NAME");
    return names;
  }();
  return keys;
}

DifferentiableParameter differentiable_parameter(const Scenario& scenario, const std::string& key,
                                                 std::string_view option) {
  DifferentiableParameter parameter;
  if (key.starts_with(kVehicleParameters)) {
    parameter = car_parameter(scenario, key, option);
  } else {
    const auto direct = std::find_if(direct_keys().begin(), direct_keys().end(),
                                     [&](const DirectKey& k) { return key == k.key; });
    if (direct == direct_keys().end())
      refuse(scenario, key, fmt::format("not a key a run can be differentiated by (one of {})",
                                        fmt::join(differentiable_keys(), ", ")),
             option);
    if (!direct->applies(scenario)) refuse(scenario, key, "does not apply to this scenario's bridge or vehicle", option);
    parameter = {key, direct->unit, direct->read(scenario)};
  }
  if (!(parameter.nominal != 0.0) || !std::isfinite(parameter.nominal))
    refuse(scenario, key, fmt::format("its value is {:g}: a sensitivity per relative change needs a nonzero value",
                                      parameter.nominal),
           option);
  return parameter;
}

std::vector<DifferentiableParameter> differentiable_parameters(const Scenario& scenario,
                                                               const std::vector<std::string>& keys,
                                                               std::string_view option) {
  if (keys.empty()) throw ScenarioError(fmt::format("{}: {}: no key given", scenario.file.string(), option));
  std::vector<DifferentiableParameter> parameters;
  for (const std::string& key : keys) {
    if (std::any_of(parameters.begin(), parameters.end(), [&](const DifferentiableParameter& p) { return p.key == key; }))
      refuse(scenario, key, "named twice", option);
    parameters.push_back(differentiable_parameter(scenario, key, option));
  }
  return parameters;
}

void require_forward_sensitivities(const Scenario& scenario, std::string_view who, std::string_view remedy) {
  if (!make_integrator(scenario.solver)->has_sensitivities())
    throw ScenarioError(fmt::format("{}: {}: solver.name = \"{}\" has no forward sensitivities ({})",
                                    scenario.file.string(), who, scenario.solver.name, remedy));
}

RunResult run_with_sensitivities(const Simulation& simulation, const std::filesystem::path& file,
                                 const std::vector<Override>& overrides, const std::vector<std::string>& keys,
                                 SensitivityMethod method, bool force, SensitivityStudy& study) {
  const Scenario& scenario = simulation.scenario();
  study = SensitivityStudy{};
  study.method = method;
  study.parameters = differentiable_parameters(scenario, keys);
  const bool forward = method == SensitivityMethod::forward;
  const double h = forward ? kForwardStep : kCentralStep;
  const auto neighbour = [&](const DifferentiableParameter& p, double relative) {
    try {
      return std::make_unique<const Simulation>(
          neighbour_scenario(file, overrides, p.key, p.nominal * (1.0 + relative), force), simulation);
    } catch (const ScenarioError& e) {
      refuse(scenario, p.key, fmt::format("its neighbouring model cannot be built: {}", e.what()));
    }
  };

  RunResult result;
  std::vector<History> derivatives;  // per parameter: ∂(column)/∂ε
  std::vector<History> coarse;       // finite differences: the same at 2h
  if (forward) {
    std::vector<std::unique_ptr<const Simulation>> models;
    std::vector<const Simulation*> neighbours;
    for (const DifferentiableParameter& p : study.parameters) {
      models.push_back(neighbour(p, h));
      neighbours.push_back(models.back().get());
    }
    result = simulation.run_with_sensitivities(neighbours, h, derivatives);
    study.model_runs = 1;
  } else {
    result = simulation.run();
    study.model_runs = 1;
    for (const DifferentiableParameter& p : study.parameters) {
      std::vector<RunResult> runs;  // p(1 + h), p(1 − h), p(1 + 2h), p(1 − 2h)
      for (double relative : {h, -h, 2 * h, -2 * h}) runs.push_back(neighbour(p, relative)->run());
      study.model_runs += 4;
      History at_h{result.history.columns, result.history.units, {}}, at_2h = at_h;
      for (std::size_t row = 0; row < result.history.rows.size(); ++row) {
        std::vector<double> d(result.history.columns.size()), d2(d.size());
        d[0] = d2[0] = result.history.rows[row][0];
        for (std::size_t k = 1; k < d.size(); ++k) {
          d[k] = (runs[0].history.rows[row][k] - runs[1].history.rows[row][k]) / (2.0 * h);
          d2[k] = (runs[2].history.rows[row][k] - runs[3].history.rows[row][k]) / (4.0 * h);
        }
        at_h.rows.push_back(std::move(d));
        at_2h.rows.push_back(std::move(d2));
      }
      derivatives.push_back(std::move(at_h));
      coarse.push_back(std::move(at_2h));
    }
  }

  study.table.columns = {"t"};
  study.table.units = {"s"};
  for (const auto& row : result.history.rows) study.table.rows.push_back({row[0]});
  study.summary = {{"method", forward ? "forward (IDAS)" : "central finite differences"},
                   {"relative_step", h},
                   {"model_runs", study.model_runs}};
  if (forward) {
    study.summary["corrector"] = scenario.solver.sensitivity_corrector;
    study.summary["error_control"] = scenario.solver.sensitivity_error_control;
  }
  for (std::size_t i = 0; i < study.parameters.size(); ++i)
    add_parameter(result.history, study.parameters[i], derivatives[i], forward ? nullptr : &coarse[i], study);
  return result;
}

}  // namespace monovbi
