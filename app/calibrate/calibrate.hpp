#pragma once
// Fitting scenario keys to a measured time history (docs/measured.md, "Calibration"): a
// weighted least-squares misfit between the band-filtered simulation and record, minimised by
// Levenberg–Marquardt within bounds, with the run's forward sensitivities (or finite
// differences of reruns) as its Jacobian; standard errors and correlations from JᵀJ.

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "app/run/sensitivities.hpp"
#include "app/validate/measured.hpp"

namespace monovbi {

/// What is fitted to the record, per channel (docs/measured.md): each sample of the filtered
/// history, or the filtered history's RMS over the window.
enum class Misfit { history, rms };
/// "history" or "rms" as a Misfit; throws ScenarioError naming `option` ("--misfit") otherwise.
Misfit misfit_named(const std::string& name, std::string_view option = "--misfit");

struct CalibrationOptions {
  std::filesystem::path scenario, measured;
  std::vector<Override> overrides;  ///< --set
  std::vector<std::string> keys;    ///< the parameters fitted
  /// Per key: its bounds in its SI unit (unset: the start's 1/10 and 10 times, in its sign).
  std::vector<std::optional<std::pair<double, double>>> bounds;
  Processing processing;  ///< band, filter order and window; its metric and tolerance unused
  Misfit misfit = Misfit::history;
  SensitivityMethod method = SensitivityMethod::forward;
  int max_iterations = 30;
};

/// |correlation| above which two fitted parameters are reported as not told apart.
inline constexpr double kInseparableCorrelation = 0.95;

struct FittedParameter {
  DifferentiableParameter parameter;  ///< its nominal is the start
  double value = 0.0;
  double standard_error = 0.0;  ///< from σ²(JᵀJ)⁻¹; NaN where JᵀJ is singular
  double lower = 0.0, upper = 0.0;
  bool at_bound = false;
};

struct CalibrationResult {
  std::vector<FittedParameter> parameters;
  Eigen::MatrixXd correlation;  ///< of the fitted values; NaN where not identifiable
  /// Pairs (i, j) with |correlation| > kInseparableCorrelation.
  std::vector<std::pair<std::size_t, std::size_t>> inseparable;
  bool identifiable = true;  ///< JᵀJ of full rank (its scaled condition number below 1e12)
  double condition_number = 0.0;
  double misfit_before = 0.0, misfit_after = 0.0;  ///< RMS of the weighted residuals (dimensionless)
  std::size_t residuals = 0;                        ///< how many (samples or channels)
  int iterations = 0, model_runs = 0;
  std::string stopped;  ///< why the iteration ended
  /// For the plot: per channel, the filtered record and the filtered simulation before and
  /// after, on the record's samples in the window.
  std::vector<std::string> channels;
  std::vector<std::string> units;
  std::vector<analysis::Record> measured, before, after;
  std::vector<Override> fitted_overrides;  ///< the calibrated scenario's overrides, speed included
};

/// Throws ScenarioError for bad input (a key that cannot be differentiated, a bound that
/// excludes the start, a channel that is not a history column, an integrator without
/// sensitivities unless finite differences are asked for) before anything runs, as far as
/// it can be known then. `progress` gets a line per iteration.
CalibrationResult calibrate(const CalibrationOptions& options, std::ostream* progress);

/// DIR/calibration.json (the result), DIR/calibration.csv (the records for the plot) and
/// DIR/calibrated.toml (the scenario with the fitted values, which `monovbi run` takes as it is).
void write_calibration(const std::filesystem::path& dir, const CalibrationOptions& options,
                       const CalibrationResult& result);
nlohmann::ordered_json calibration_summary(const CalibrationOptions& options, const CalibrationResult& result);
void print_calibration(std::ostream& out, const CalibrationResult& result);

}  // namespace monovbi
