#pragma once
// Sensitivities of a run's histories and peaks to the scenario's parameters (docs/theory.md,
// "Sensitivities"): forward sensitivities integrated by IDAS beside the run, or, for any
// integrator, central finite differences over reruns of the model.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/run/simulation.hpp"
#include "app/scenario/scenario.hpp"

namespace monovbi {

/// A scenario key a run can be differentiated by, with its value in the scenario.
struct DifferentiableParameter {
  std::string key;   ///< as in the scenario file: "bridge.damping.ratio", "vehicle.parameters.bogie_mass"
  std::string unit;  ///< SI
  double nominal = 0.0;
};

/// The name of the column of ∂(`column`)/∂(`key`) in sensitivities.csv: "d(COLUMN):d(KEY)"
/// (a ':' and not a '/', which results.h5 would read as a group's path).
inline std::string sensitivity_column(const std::string& column, const std::string& key) {
  return "d(" + column + "):d(" + key + ")";
}

/// The keys accepted, "vehicle.parameters.NAME" standing for every [vehicle.parameters] name.
const std::vector<std::string>& differentiable_keys();

/// The parameter `key` names in `scenario`; throws ScenarioError naming the file and the key
/// when it is not a differentiable key, does not apply to this scenario, differs between
/// the cars, or is zero (a sensitivity per relative change needs p ≠ 0); `option` names the
/// command-line option the key came from in that message.
DifferentiableParameter differentiable_parameter(const Scenario& scenario, const std::string& key,
                                                 std::string_view option = "--sensitivities");

/// The parameters `keys` name, each as differentiable_parameter() reads it; throws
/// ScenarioError for no key or a key named twice.
std::vector<DifferentiableParameter> differentiable_parameters(const Scenario& scenario,
                                                               const std::vector<std::string>& keys,
                                                               std::string_view option = "--sensitivities");

/// What the command says to do when forward sensitivities are asked of an integrator without them.
inline constexpr std::string_view kSensitivityRemedy =
    "use --solver ida, or add --finite-differences for central differences over reruns";

/// Throws ScenarioError "FILE: WHO: solver.name = "NAME" has no forward sensitivities (REMEDY)"
/// unless the scenario's integrator has forward sensitivities.
void require_forward_sensitivities(const Scenario& scenario, std::string_view who,
                                   std::string_view remedy = kSensitivityRemedy);

/// How the sensitivities are formed.
enum class SensitivityMethod {
  forward,             ///< IDAS' forward sensitivities, relative step kForwardStep (solver.name = "ida")
  finite_differences,  ///< central differences over reruns at p(1 ± h), p(1 ± 2h), h = kCentralStep, any integrator
};
/// The relative step of the neighbour models: forward sensitivities difference the residual
/// along the state's sensitivity (error O(h) relative, round-off ≈ 1e-16/h); reruns
/// difference whole histories, whose solver noise (an adaptive rerun's steps differ) grows as
/// 1/h, against a truncation O(h²) that a response's phase makes large (a mode at ω shifts by
/// ω·t·h/2): the reruns at 2h bound the error of both (SensitivityStudy::summary).
inline constexpr double kForwardStep = 1e-6;
inline constexpr double kCentralStep = 1e-3;

struct SensitivityStudy {
  std::vector<DifferentiableParameter> parameters;
  SensitivityMethod method = SensitivityMethod::forward;
  /// t, then per parameter and per history column "d(column):d(key)" (sensitivity_column), in the column's unit
  /// per the parameter's; units beside them.
  History table;
  /// summary.json's "sensitivities": per parameter its value and, per column, the peak's
  /// value, time, derivative and normalised derivative (p/peak)·∂peak/∂p (finite
  /// differences: with bounds on the peak derivative's error, "derivative_error", and on the
  /// column's derivative over the whole history, "history_error").
  nlohmann::ordered_json summary;
  int model_runs = 0;  ///< integrations of the whole model (1 for forward sensitivities)
};

/// The run of `simulation`, built from `file` with `overrides` (so that its neighbours can be
/// built from them with one key changed), with the sensitivities to `keys`. `force` as in
/// load_scenario. Throws ScenarioError for a key that cannot be differentiated or a model
/// whose neighbour cannot be differenced, std::invalid_argument when forward sensitivities
/// are asked of an integrator without them.
RunResult run_with_sensitivities(const Simulation& simulation, const std::filesystem::path& file,
                                 const std::vector<Override>& overrides, const std::vector<std::string>& keys,
                                 SensitivityMethod method, bool force, SensitivityStudy& study);

}  // namespace monovbi
