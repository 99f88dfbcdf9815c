#include "app/calibrate/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "app/output/output_file.hpp"
#include "app/scenario/scenario_table.hpp"
#include "app/validate/validate.hpp"

namespace monovbi {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A history column as a record from its first row's time at the output rate.
analysis::Record column_record(const History& history, std::size_t k, double rate_hz) {
  analysis::Record record{{}, rate_hz, history.rows.front()[0]};
  record.x.reserve(history.rows.size());
  for (const auto& row : history.rows) record.x.push_back(row[k]);
  return record;
}

/// The measurement's channels, each filtered and windowed once, beside where the simulated
/// history holds it.
struct Channel {
  std::string column;
  std::string unit;
  analysis::Record measured;  ///< filtered, windowed
  double end = 0.0;           ///< s, the last time record and simulation share
  double scale = 1.0;         ///< the residual's unit: the measured RMS (history) or the RMS itself
};

/// What one model run gives the fit: the weighted residuals, their Jacobian in the scaled
/// parameters θ = p/p₀, and the filtered simulated records.
struct Evaluation {
  Eigen::VectorXd residual;
  Eigen::MatrixXd jacobian;
  std::vector<analysis::Record> simulated;
  [[nodiscard]] double cost() const { return 0.5 * residual.squaredNorm(); }
};

class Calibration {
 public:
  Calibration(const CalibrationOptions& options, std::ostream* progress)
      : options_(options), progress_(progress) {
    const MeasuredRecord record = read_measured(options.measured);
    const auto* history = std::get_if<MeasuredHistory>(&record);
    if (!history)
      throw ScenarioError(fmt::format("{}: calibrate needs a time history (a '# sampling_rate_hz = …' line), not a peak "
                                      "table", options.measured.string()));
    measured_ = *history;
    check_band_fits(options.processing, measured_.sample_rate_hz, measured_.file.string());
    base_overrides_ = options.overrides;
    if (measured_.speed_kmh) base_overrides_.push_back(speed_override(options.scenario, *measured_.speed_kmh));
    const Scenario scenario = load_scenario(options.scenario, base_overrides_);
    if (options.method == SensitivityMethod::forward) require_forward_sensitivities(scenario, "calibrate");
    rate_hz_ = scenario.output.rate;
    const std::vector<DifferentiableParameter> fitted = differentiable_parameters(scenario, options.keys, "--fit");
    for (std::size_t i = 0; i < fitted.size(); ++i) {
      FittedParameter parameter{fitted[i]};
      const double start = parameter.parameter.nominal;
      const auto bounds = i < options.bounds.size() ? options.bounds[i] : std::nullopt;
      parameter.lower = bounds ? bounds->first : std::min(start / 10, start * 10);
      parameter.upper = bounds ? bounds->second : std::max(start / 10, start * 10);
      if (!(parameter.lower <= start && start <= parameter.upper))
        throw ScenarioError(fmt::format("{}: --bounds {}={:g}:{:g}: the start {:g} (the scenario's value) is outside",
                                        options.scenario.string(), parameter.parameter.key, parameter.lower,
                                        parameter.upper, start));
      parameters_.push_back(parameter);
    }
    // The channels must be the scenario's history columns: known before the first run.
    const Simulation simulation(scenario);
    const std::vector<std::string> columns = simulation.history_columns();
    for (std::size_t j = 0; j < measured_.channels.size(); ++j) {
      const std::string& name = measured_.channels[j];
      const auto at = std::find(columns.begin(), columns.end(), name);
      if (at == columns.end() || name == "t")
        throw ScenarioError(fmt::format("{}:{}: channel '{}' is not a column of the simulated history.csv of {}",
                                        measured_.file.string(), measured_.header_line, name,
                                        options.scenario.string()));
      const analysis::Record raw = measured_.record(j);
      Channel channel{name, simulation.history_units()[static_cast<std::size_t>(at - columns.begin())]};
      channel.end = std::min(raw.t0 + raw.duration(), simulation.duration());
      if (!(channel.end > raw.t0))
        throw ScenarioError(fmt::format("{}: t0_s: the record ({:g}–{:g} s) and the simulation (0–{:g} s) share no time",
                                        measured_.file.string(), raw.t0, raw.t0 + raw.duration(), simulation.duration()));
      channel.measured = filter_and_window(analysis::window(raw, {raw.t0, channel.end}), options.processing,
                                           fmt::format("{}: {}", measured_.file.string(), name));
      channel.scale = analysis::rms(channel.measured.x);
      if (!(channel.scale > 0.0))
        throw ScenarioError(fmt::format("{}: {}: the record is zero in the band and window: nothing to fit",
                                        measured_.file.string(), name));
      channels_.push_back(std::move(channel));
    }
  }

  CalibrationResult run() {
    const Index n = static_cast<Index>(parameters_.size());
    Eigen::VectorXd theta = Eigen::VectorXd::Ones(n), lower(n), upper(n);
    for (Index i = 0; i < n; ++i) {
      const FittedParameter& fitted = parameters_[static_cast<std::size_t>(i)];
      const double p = fitted.parameter.nominal;  // a negative start flips the bounds in θ
      lower[i] = std::min(fitted.lower / p, fitted.upper / p);
      upper[i] = std::max(fitted.lower / p, fitted.upper / p);
    }
    CalibrationResult result;
    Evaluation now = evaluate(theta);
    result.before = now.simulated;
    result.misfit_before = rms_of(now.residual);
    report(0, theta, now);

    // Levenberg–Marquardt in θ (Marquardt's scaling by diag(JᵀJ)), each trial projected on the
    // bounds; a trial that does not lower the cost raises λ tenfold and is tried again. It
    // ends where the residual is orthogonal enough to every free column of J that the next
    // Gauss–Newton step would move each value by less than kStepInErrors of its standard
    // error (a step along column i is cosᵢ·√m of its standard error, with σ = ‖r‖/√m), where
    // the cost stops falling, or where no trial lowers it.
    double lambda = 1e-3;
    result.stopped = fmt::format("{} iterations reached", options_.max_iterations);
    for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
      const double tolerance = kStepInErrors / std::sqrt(static_cast<double>(now.residual.size()));
      if (orthogonality(now, theta, lower, upper) < tolerance) {
        result.stopped = fmt::format("converged: a further step would move each value by less than {:g} of its "
                                     "standard error",
                                     kStepInErrors);
        break;
      }
      const Eigen::MatrixXd normal = now.jacobian.transpose() * now.jacobian;
      const Eigen::VectorXd gradient = now.jacobian.transpose() * now.residual;
      bool accepted = false;
      double decrease = 0.0;
      for (int attempt = 0; attempt < kMaxAttempts && !accepted; ++attempt) {
        Eigen::MatrixXd damped = normal;
        for (Index i = 0; i < n; ++i) damped(i, i) += lambda * std::max(normal(i, i), 1e-300);
        const Eigen::VectorXd trial = (theta + damped.ldlt().solve(-gradient)).cwiseMax(lower).cwiseMin(upper);
        if ((trial - theta).cwiseAbs().maxCoeff() == 0.0) break;  // every free direction is at a bound
        Evaluation next = evaluate(trial);
        if (next.cost() < now.cost()) {
          decrease = (now.cost() - next.cost()) / now.cost();
          theta = trial;
          now = std::move(next);
          lambda = std::max(lambda / 10, 1e-12);
          accepted = true;
          result.iterations = iteration;
          report(iteration, theta, now);
        } else {
          lambda *= 10;
        }
      }
      if (!accepted) {
        result.stopped = "no step lowers the misfit further (λ raised 6 times: the misfit is flat at the model's own noise)";
        break;
      }
      if (decrease < kRelativeDecrease) {
        result.stopped = fmt::format("converged: the misfit fell by less than {:g} of itself", kRelativeDecrease);
        break;
      }
    }

    result.misfit_after = rms_of(now.residual);
    result.after = now.simulated;
    result.residuals = static_cast<std::size_t>(now.residual.size());
    statistics(theta, now, lower, upper, result);
    result.model_runs = model_runs_;
    for (const Channel& c : channels_) {
      result.channels.push_back(c.column);
      result.units.push_back(c.unit);
      result.measured.push_back(c.measured);
    }
    result.fitted_overrides = overrides_at(theta);
    return result;
  }

 private:
  static constexpr double kStepInErrors = 0.01, kRelativeDecrease = 1e-12;
  static constexpr int kMaxAttempts = 6;

  /// The largest |cosine| between the residual and a column of J whose parameter may still
  /// move toward lowering the cost (one at a bound, pushed against it, is left out).
  static double orthogonality(const Evaluation& at, const Eigen::VectorXd& theta, const Eigen::VectorXd& lower,
                              const Eigen::VectorXd& upper) {
    const double r = at.residual.norm();
    if (r == 0.0) return 0.0;
    double worst = 0.0;
    for (Index i = 0; i < theta.size(); ++i) {
      const double g = at.jacobian.col(i).dot(at.residual), column = at.jacobian.col(i).norm();
      const bool held = (theta[i] <= lower[i] && g > 0.0) || (theta[i] >= upper[i] && g < 0.0);
      if (column > 0.0 && !held) worst = std::max(worst, std::abs(g) / (column * r));
    }
    return worst;
  }

  static double rms_of(const Eigen::VectorXd& r) { return r.size() ? std::sqrt(r.squaredNorm() / r.size()) : 0.0; }

  std::vector<Override> overrides_at(const Eigen::VectorXd& theta) const {
    std::vector<Override> overrides = base_overrides_;
    for (std::size_t i = 0; i < parameters_.size(); ++i)
      overrides.push_back({parameters_[i].parameter.key,
                           fmt::format("{:.17g}", parameters_[i].parameter.nominal * theta[static_cast<Index>(i)])});
    return overrides;
  }

  /// The record of a simulated column processed as the measurement's channel was.
  analysis::Record processed(const analysis::Record& simulated, const Channel& channel) const {
    const analysis::Record on_grid =
        analysis::resample(simulated, measured_.sample_rate_hz, measured_.t0, channel.end);
    return filter_and_window(on_grid, options_.processing, fmt::format("{}: {}", measured_.file.string(), channel.column));
  }

  Evaluation evaluate(const Eigen::VectorXd& theta) {
    const std::vector<Override> overrides = overrides_at(theta);
    const Simulation simulation(load_scenario(options_.scenario, overrides));
    SensitivityStudy study;
    const RunResult run =
        run_with_sensitivities(simulation, options_.scenario, overrides, options_.keys, options_.method, false, study);
    model_runs_ += study.model_runs;
    const History& history = run.history;
    const Index n = static_cast<Index>(parameters_.size());
    std::vector<Eigen::VectorXd> rows;  // per residual: its gradient in θ
    std::vector<double> residuals;
    Evaluation evaluation;
    for (const Channel& channel : channels_) {
      const analysis::Record simulated = processed(column_record(history, history.column(channel.column), rate_hz_), channel);
      const std::size_t count = std::min(simulated.x.size(), channel.measured.x.size());
      // Per parameter, the column's derivative per θ (p₀·∂/∂p), processed alike: the band
      // filter, the resampling and the window are linear.
      std::vector<std::vector<double>> derivatives;
      for (std::size_t i = 0; i < parameters_.size(); ++i) {
        const std::size_t k = study.table.column(sensitivity_column(channel.column, parameters_[i].parameter.key));
        analysis::Record d = processed(column_record(study.table, k, rate_hz_), channel);
        for (double& x : d.x) x *= parameters_[i].parameter.nominal;
        derivatives.push_back(std::move(d.x));
      }
      if (options_.misfit == Misfit::history) {
        for (std::size_t s = 0; s < count; ++s) {
          residuals.push_back((simulated.x[s] - channel.measured.x[s]) / channel.scale);
          Eigen::VectorXd gradient(n);
          for (Index i = 0; i < n; ++i) gradient[i] = derivatives[static_cast<std::size_t>(i)][s] / channel.scale;
          rows.push_back(std::move(gradient));
        }
      } else {
        const std::vector<double> x(simulated.x.begin(), simulated.x.begin() + static_cast<std::ptrdiff_t>(count));
        const double level = analysis::rms(x);
        residuals.push_back((level - channel.scale) / channel.scale);
        Eigen::VectorXd gradient = Eigen::VectorXd::Zero(n);
        for (Index i = 0; i < n; ++i) {
          double sum = 0.0;
          for (std::size_t s = 0; s < count; ++s) sum += x[s] * derivatives[static_cast<std::size_t>(i)][s];
          gradient[i] = level > 0.0 ? sum / static_cast<double>(count) / level / channel.scale : 0.0;
        }
        rows.push_back(std::move(gradient));
      }
      evaluation.simulated.push_back(simulated);
    }
    evaluation.residual = Eigen::Map<const Eigen::VectorXd>(residuals.data(), static_cast<Index>(residuals.size()));
    evaluation.jacobian.resize(static_cast<Index>(rows.size()), n);
    for (std::size_t r = 0; r < rows.size(); ++r) evaluation.jacobian.row(static_cast<Index>(r)) = rows[r].transpose();
    return evaluation;
  }

  /// Standard errors σ·√diag((JᵀJ)⁻¹) with σ² = rᵀr/(m − n), the correlations, and whether
  /// JᵀJ has full rank, judged on its Marquardt-scaled form (unit diagonal).
  void statistics(const Eigen::VectorXd& theta, const Evaluation& at, const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper, CalibrationResult& result) const {
    const Index n = theta.size(), m = at.residual.size();
    const Eigen::MatrixXd normal = at.jacobian.transpose() * at.jacobian;
    const Eigen::VectorXd diagonal = normal.diagonal();
    result.correlation = Eigen::MatrixXd::Constant(n, n, kNaN);
    result.identifiable = diagonal.minCoeff() > 0.0;
    Eigen::MatrixXd covariance = Eigen::MatrixXd::Constant(n, n, kNaN);
    if (result.identifiable) {
      const Eigen::VectorXd inv_sqrt = diagonal.cwiseSqrt().cwiseInverse();
      const Eigen::MatrixXd scaled = inv_sqrt.asDiagonal() * normal * inv_sqrt.asDiagonal();
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
      const double smallest = eigen.eigenvalues().minCoeff(), largest = eigen.eigenvalues().maxCoeff();
      result.condition_number = smallest > 0.0 ? largest / smallest : std::numeric_limits<double>::infinity();
      result.identifiable = result.condition_number < 1e12;
      const double variance = m > n ? at.residual.squaredNorm() / static_cast<double>(m - n) : kNaN;
      const Eigen::MatrixXd inverse = inv_sqrt.asDiagonal() * eigen.eigenvectors() *
                                      eigen.eigenvalues().cwiseInverse().asDiagonal() *
                                      eigen.eigenvectors().transpose() * inv_sqrt.asDiagonal();
      covariance = variance * inverse;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j < n; ++j)
          result.correlation(i, j) = inverse(i, j) / std::sqrt(inverse(i, i) * inverse(j, j));
    } else {
      result.condition_number = std::numeric_limits<double>::infinity();
    }
    for (Index i = 0; i < n; ++i) {
      FittedParameter fitted = parameters_[static_cast<std::size_t>(i)];
      const double p0 = fitted.parameter.nominal;
      fitted.value = p0 * theta[i];
      fitted.standard_error = result.identifiable ? std::abs(p0) * std::sqrt(covariance(i, i)) : kNaN;
      fitted.at_bound = theta[i] <= lower[i] * (1 + 1e-12) || theta[i] >= upper[i] * (1 - 1e-12);
      result.parameters.push_back(fitted);
      for (Index j = 0; j < i; ++j)
        if (!(std::abs(result.correlation(i, j)) <= kInseparableCorrelation))
          result.inseparable.emplace_back(static_cast<std::size_t>(j), static_cast<std::size_t>(i));
    }
  }

  void report(int iteration, const Eigen::VectorXd& theta, const Evaluation& at) const {
    if (!progress_) return;
    std::vector<std::string> values;
    for (std::size_t i = 0; i < parameters_.size(); ++i)
      values.push_back(fmt::format("{} = {:.6g}", parameters_[i].parameter.key,
                                   parameters_[i].parameter.nominal * theta[static_cast<Index>(i)]));
    fmt::print(*progress_, "calibrate: iteration {}: misfit {:.6g} ({})\n", iteration, rms_of(at.residual),
               fmt::join(values, ", "));
  }

  const CalibrationOptions& options_;
  std::ostream* progress_;
  MeasuredHistory measured_;
  std::vector<Override> base_overrides_;
  double rate_hz_ = 1000.0;
  std::vector<FittedParameter> parameters_;
  std::vector<Channel> channels_;
  int model_runs_ = 0;
};

nlohmann::ordered_json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

}  // namespace

Misfit misfit_named(const std::string& name, std::string_view option) {
  if (name == "history") return Misfit::history;
  if (name == "rms") return Misfit::rms;
  throw ScenarioError(fmt::format("{} {}: expected history or rms", option, name));
}

CalibrationResult calibrate(const CalibrationOptions& options, std::ostream* progress) {
  Calibration calibration(options, progress);
  return calibration.run();
}

nlohmann::ordered_json calibration_summary(const CalibrationOptions& options, const CalibrationResult& result) {
  nlohmann::ordered_json parameters = nlohmann::ordered_json::object();
  for (const FittedParameter& p : result.parameters)
    parameters[p.parameter.key] = {{"start", p.parameter.nominal},
                                   {"value", p.value},
                                   {"standard_error", number_or_null(p.standard_error)},
                                   {"unit", p.parameter.unit.empty() ? nlohmann::ordered_json(nullptr)
                                                                     : nlohmann::ordered_json(p.parameter.unit)},
                                   {"lower", p.lower},
                                   {"upper", p.upper},
                                   {"at_bound", p.at_bound}};
  nlohmann::ordered_json correlation = nlohmann::ordered_json::array();
  for (Index i = 0; i < result.correlation.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Index j = 0; j < result.correlation.cols(); ++j) row.push_back(number_or_null(result.correlation(i, j)));
    correlation.push_back(std::move(row));
  }
  nlohmann::ordered_json inseparable = nlohmann::ordered_json::array();
  for (auto [i, j] : result.inseparable)
    inseparable.push_back({result.parameters[i].parameter.key, result.parameters[j].parameter.key});
  return {{"scenario", options.scenario.string()},
          {"measured", options.measured.string()},
          {"misfit", options.misfit == Misfit::history ? "history" : "rms"},
          {"jacobian", options.method == SensitivityMethod::forward ? "forward sensitivities (IDAS)"
                                                                    : "central finite differences"},
          {"channels", result.channels},
          {"parameters", std::move(parameters)},
          {"correlation", std::move(correlation)},
          {"inseparable", std::move(inseparable)},
          {"identifiable", result.identifiable},
          {"condition_number", number_or_null(result.condition_number)},
          {"misfit_before", result.misfit_before},
          {"misfit_after", result.misfit_after},
          {"residuals", result.residuals},
          {"iterations", result.iterations},
          {"model_runs", result.model_runs},
          {"stopped", result.stopped},
          {"units", {{"misfit_before", "1 (RMS of residuals per measured RMS)"},
                     {"misfit_after", "1 (RMS of residuals per measured RMS)"}}}};
}

void write_calibration(const std::filesystem::path& dir, const CalibrationOptions& options,
                       const CalibrationResult& result) {
  make_output_directory(dir);
  // calibration.json last: a folder without one holds no complete calibration.
  std::error_code ignored;
  std::filesystem::remove(dir / "calibration.json", ignored);
  write_atomically(dir / "calibration.csv", [&](std::ostream& out) {
    std::vector<std::string> header{"t"};
    for (std::size_t c = 0; c < result.channels.size(); ++c)
      for (const char* what : {"measured", "before", "after"}) header.push_back(result.channels[c] + "." + what);
    fmt::print(out, "{}\n", fmt::join(header, ","));
    std::size_t rows = std::numeric_limits<std::size_t>::max();
    for (std::size_t c = 0; c < result.channels.size(); ++c)
      rows = std::min({rows, result.measured[c].x.size(), result.before[c].x.size(), result.after[c].x.size()});
    if (result.channels.empty()) rows = 0;
    for (std::size_t s = 0; s < rows; ++s) {
      std::vector<double> row{result.measured.front().time(s)};
      for (std::size_t c = 0; c < result.channels.size(); ++c)
        row.insert(row.end(), {result.measured[c].x[s], result.before[c].x[s], result.after[c].x[s]});
      fmt::print(out, "{:.10g}\n", fmt::join(row, ","));
    }
  });
  write_atomically(dir / "calibrated.toml", [&](std::ostream& out) {
    std::vector<std::string> fitted;
    for (const FittedParameter& p : result.parameters)
      fitted.push_back(fmt::format("{} = {:.10g} ± {:.3g}", p.parameter.key, p.value, p.standard_error));
    fmt::print(out, "# {} calibrated against {} by monovbi calibrate: {}\n", options.scenario.string(),
               options.measured.string(), fmt::join(fitted, ", "));
    out << overridden_table(options.scenario, result.fitted_overrides) << '\n';
  });
  write_atomically(dir / "calibration.json",
                   [&](std::ostream& out) { out << calibration_summary(options, result).dump(2) << '\n'; });
}

void print_calibration(std::ostream& out, const CalibrationResult& result) {
  fmt::print(out, "{:<36}{:>16}{:>16}{:>14}{:>10}\n", "parameter", "start", "fitted", "std. error", "");
  for (const FittedParameter& p : result.parameters)
    fmt::print(out, "{:<36}{:>16.6g}{:>16.6g}{:>14.3g}{:>10}\n", p.parameter.key, p.parameter.nominal, p.value,
               p.standard_error, p.at_bound ? "at bound" : "");
  fmt::print(out, "misfit (RMS per measured RMS): {:.4g} before, {:.4g} after; {} iterations, {} model runs; {}\n",
             result.misfit_before, result.misfit_after, result.iterations, result.model_runs, result.stopped);
  if (result.parameters.size() > 1) {
    fmt::print(out, "correlation:\n");
    for (Index i = 0; i < result.correlation.rows(); ++i) {
      std::vector<std::string> cells;
      for (Index j = 0; j < result.correlation.cols(); ++j) cells.push_back(fmt::format("{:>8.3f}", result.correlation(i, j)));
      fmt::print(out, "  {:<34}{}\n", result.parameters[static_cast<std::size_t>(i)].parameter.key, fmt::join(cells, ""));
    }
  }
  if (!result.identifiable)
    fmt::print(out, "NOT IDENTIFIABLE: the record does not determine these parameters together (JᵀJ is singular, "
                    "condition number {:.3g}); fit fewer of them\n", result.condition_number);
  for (auto [i, j] : result.inseparable)
    fmt::print(out, "CANNOT BE TOLD APART: {} and {} (correlation {:.3f}): the record determines a combination of "
                    "them only; fix one and fit the other\n",
               result.parameters[i].parameter.key, result.parameters[j].parameter.key, result.correlation(static_cast<Index>(j), static_cast<Index>(i)));
}

}  // namespace monovbi
