#include "app/validate/history_check.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "app/scenario/input_keys.hpp"
#include "app/scenario/scenario.hpp"
#include "app/run/simulation.hpp"
#include "model/track/csv.hpp"
#include "solvers/integrator_traits.hpp"

namespace monovbi {

namespace {

/// "# key = value" → (key, value); other comments → nullopt.
std::optional<std::pair<std::string, std::string>> meta_line(const std::string& line) {
  const auto eq = line.find('=');
  if (eq == std::string::npos) return std::nullopt;
  return std::pair{csv::trimmed(line.substr(1, eq - 1)), csv::trimmed(line.substr(eq + 1))};
}

/// A sample time may sit this far (a fraction of the step) off the uniform grid: codes that
/// print t with six significant digits stay on it.
constexpr double kGridSlack = 0.01;

}  // namespace

ForeignHistory read_foreign_history(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the history file", file.string()));
  check_file_size(file, "history file");
  ForeignHistory h;
  h.file = file;
  std::map<std::string, std::pair<int, std::string>> renamed;  // theirs → (line, ours)
  std::optional<std::pair<int, double>> rate, t0;
  std::vector<std::string> header;
  std::optional<std::size_t> time_column;
  std::vector<double> times;
  std::vector<int> lines;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    const std::string line = csv::trimmed(text);
    if (line.empty()) continue;
    if (line.front() == '#') {
      const auto meta = meta_line(line);
      if (!meta) continue;
      auto [key, value] = *meta;
      if (key.starts_with("column ")) {
        const std::string theirs = csv::trimmed(key.substr(7));
        if (theirs.empty() || value.empty()) fail_at(file, number, "expected '# column THEIRS = OURS'");
        if (!header.empty()) fail_at(file, number, fmt::format("'# column {} = {}' comes after the header (line {})",
                                                               theirs, value, h.header_line));
        if (!renamed.emplace(theirs, std::pair{number, value}).second)
          fail_at(file, number, fmt::format("column '{}' renamed twice", theirs));
      } else if (key == "sampling_rate_hz" || key == "t0_s") {
        const auto x = csv::finite_number(value);
        if (!x) fail_at(file, number, fmt::format("{}: '{}' is not a finite number", key, value));
        if (key == "sampling_rate_hz" && !(*x > 0)) fail_at(file, number, fmt::format("sampling_rate_hz: {} must be positive", value));
        (key == "t0_s" ? t0 : rate) = std::pair{number, *x};
      } else if (const std::string meant = nearest_name(key, {"sampling_rate_hz", "t0_s", "column"}, true); !meant.empty()) {
        fail_at(file, number, fmt::format("# {} = {}: unknown key (did you mean {}?)", key, value, meant));
      }
      continue;
    }
    if (header.empty()) {
      h.header_line = number;
      header = csv::split(line);
      std::set<std::string> seen;
      for (std::size_t j = 0; j < header.size(); ++j) {
        if (const auto it = renamed.find(header[j]); it != renamed.end()) header[j] = it->second.second;
        if (header[j].empty()) fail_at(file, number, fmt::format("column {} has no name", j + 1));
        if (!seen.insert(header[j]).second) fail_at(file, number, fmt::format("column '{}' given twice", header[j]));
        if (header[j] == "t") time_column = j;
        else h.channels.push_back(header[j]);
      }
      for (const auto& [theirs, where] : renamed)
        if (std::find(header.begin(), header.end(), where.second) == header.end() ||
            std::find(header.begin(), header.end(), theirs) != header.end())
          fail_at(file, where.first, fmt::format("column '{}' of '# column {} = {}' is missing from the header (line {})",
                                                 theirs, theirs, where.second, number));
      if (h.channels.empty()) fail_at(file, number, "no column to check besides t");
      h.values.assign(h.channels.size(), {});
      continue;
    }
    const std::vector<std::string> f = csv::split(line);
    if (f.size() != header.size())
      fail_at(file, number, fmt::format("{} fields, expected {} ({})", f.size(), header.size(), fmt::join(header, ",")));
    for (std::size_t j = 0, c = 0; j < f.size(); ++j) {
      const auto x = csv::finite_number(f[j]);
      if (!x) fail_at(file, number, fmt::format("column '{}': '{}' is not a finite number", header[j], f[j]));
      if (time_column && j == *time_column) {
        if (!times.empty() && !(*x > times.back()))
          fail_at(file, number, fmt::format("t = {} s does not come after the previous sample's {} s (times must rise)",
                                            f[j], times.back()));
        times.push_back(*x);
      } else {
        h.values[c++].push_back(*x);
      }
    }
    lines.push_back(number);
  }
  if (header.empty()) fail_at(file, 1, "no header line of column names");
  if (lines.size() < 2) fail_at(file, h.header_line, "a history needs at least two samples");
  if (time_column) {
    if (t0) fail_at(file, t0->first, "'t0_s' belongs to a history without a t column");
    const double step = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
    for (std::size_t i = 1; i < times.size(); ++i)
      if (std::abs(times[i] - times.front() - static_cast<double>(i) * step) > kGridSlack * step)
        fail_at(file, lines[i],
                fmt::format("t = {:.9g} s is off the uniform grid of {:.9g} s steps (a {:.6g} Hz sampling rate is "
                            "not in the file: resample it uniformly first)",
                            times[i], step, 1.0 / step));
    h.sample_rate_hz = 1.0 / step, h.t0 = times.front();
    if (rate && std::abs(rate->second - h.sample_rate_hz) > 1e-6 * h.sample_rate_hz)
      fail_at(file, rate->first, fmt::format("sampling_rate_hz = {:g} disagrees with the t column's {:.9g} Hz",
                                             rate->second, h.sample_rate_hz));
  } else {
    if (!rate)
      fail_at(file, h.header_line,
              "no 't' column and no '# sampling_rate_hz = …' line: the sampling rate is not in the file");
    h.sample_rate_hz = rate->second, h.t0 = t0 ? t0->second : 0.0;
  }
  return h;
}

double cross_correlation_shift(const std::vector<double>& reference, const std::vector<double>& theirs,
                               double sample_rate_hz, std::size_t max_lag) {
  const auto n = static_cast<long>(std::min(reference.size(), theirs.size()));
  const long lags = std::min<long>(static_cast<long>(max_lag), n - 1);
  // Over the samples both cover at this lag, normalised by their energies there: a plain
  // sum would favour the lags that overlap most (a bias towards 0 for a one-signed signal).
  auto correlation = [&](long lag) {
    double product = 0.0, ours = 0.0, them = 0.0;
    for (long i = std::max(0L, -lag); i < std::min(n, n - lag); ++i) {
      product += reference[i] * theirs[i + lag];
      ours += reference[i] * reference[i], them += theirs[i + lag] * theirs[i + lag];
    }
    return ours > 0 && them > 0 ? product / std::sqrt(ours * them) : 0.0;
  };
  long best = 0;
  double best_value = correlation(0);
  for (long lag = -lags; lag <= lags; ++lag)
    if (const double c = correlation(lag); c > best_value) best = lag, best_value = c;
  double offset = 0.0;
  if (best > -lags && best < lags) {
    const double left = correlation(best - 1), right = correlation(best + 1);
    const double curvature = left - 2 * best_value + right;
    if (curvature < 0) offset = 0.5 * (left - right) / curvature;
  }
  return (static_cast<double>(best) + offset) / sample_rate_hz;
}

HistoryDifference compare_histories(const analysis::Record& reference, const analysis::Record& theirs,
                                    const Processing& p, double max_lag_s, const std::string& where) {
  const double rate = reference.sample_rate_hz;
  // Theirs at our sample times within the time both cover, linearly interpolated and not
  // low-passed: both are solutions of the same equations, not a measurement with noise.
  const double slack = 1e-9 / rate, start = theirs.t0 - slack, end = theirs.t0 + theirs.duration() + slack;
  analysis::Record ours{{}, rate, 0.0}, them{{}, rate, 0.0};
  const std::size_t last = theirs.x.size() - 1;
  for (std::size_t k = 0; k < reference.x.size(); ++k) {
    const double t = reference.time(k);
    if (t < start || t > end) continue;
    if (ours.x.empty()) ours.t0 = them.t0 = t;
    const double position = std::clamp((t - theirs.t0) * theirs.sample_rate_hz, 0.0, static_cast<double>(last));
    const std::size_t i = std::min(static_cast<std::size_t>(position), last - 1);
    const double f = position - static_cast<double>(i);
    ours.x.push_back(reference.x[k]);
    them.x.push_back((1 - f) * theirs.x[i] + f * theirs.x[i + 1]);
  }
  if (ours.x.size() < 2)
    throw ScenarioError(fmt::format("{}: the history ({:g}–{:g} s) and the reference ({:g}–{:g} s) share no time", where,
                                    theirs.t0, theirs.t0 + theirs.duration(), reference.t0,
                                    reference.t0 + reference.duration()));
  check_band_fits(p, std::min(rate, theirs.sample_rate_hz), where);
  ours = filter_and_window(ours, p, where);
  them = filter_and_window(them, p, where);
  HistoryDifference d;
  d.peak_reference = analysis::peak_abs(ours.x);
  d.peak_theirs = analysis::peak_abs(them.x);
  std::vector<double> difference(ours.x.size());
  for (std::size_t i = 0; i < difference.size(); ++i) difference[i] = them.x[i] - ours.x[i];
  const double scale = analysis::rms(ours.x);
  d.normalised_rms = scale > 0 ? analysis::rms(difference) / scale : analysis::rms(difference);
  d.shift_s = cross_correlation_shift(ours.x, them.x, rate, static_cast<std::size_t>(std::floor(max_lag_s * rate)));
  return d;
}

namespace {

/// The reference's settings: `solver` at rtol, with the absolute tolerances that follow it.
std::vector<Override> reference_overrides(const ValidateArguments& args, double rtol) {
  std::vector<Override> o;
  for (const std::string& s : args.sets) o.push_back(parse_override(s));
  o.push_back({"solver.name", '"' + args.reference_solver + '"'});
  o.push_back({"solver.rtol", fmt::format("{:.17g}", rtol)});
  o.push_back({"solver.atol", fmt::format("{:.17g}", std::max(kAtolPerRtol * rtol, kAtolFloor))});
  o.push_back({"solver.atol_velocity", fmt::format("{:.17g}", std::max(kAtolVelocityPerRtol * rtol, kAtolVelocityFloor))});
  return o;
}

struct QuantityCheck {
  std::string channel;
  std::vector<Comparison> rows;  // peak, normalised RMS error, time shift
  [[nodiscard]] bool pass() const {
    return std::all_of(rows.begin(), rows.end(), [](const Comparison& r) { return r.pass(); });
  }
};

void print_checks(std::ostream& out, const std::vector<QuantityCheck>& checks, const ForeignHistory& theirs,
                  const std::string& reference) {
  fmt::print(out, "history {} ({:g} Hz from t = {:g} s) against {}\n", theirs.file.string(), theirs.sample_rate_hz,
             theirs.t0, reference);
  for (const QuantityCheck& q : checks) {
    fmt::print(out, "\n{} [{}]\n", q.channel, q.rows.front().unit);
    fmt::print(out, "  {:<22}{:>14}{:>14}{:>14}{:>14}{:>12}  {}\n", "metric", "reference", "theirs", "error",
               "ref. error", "tolerance", "verdict");
    for (const Comparison& r : q.rows) {
      const bool peak = r.quantity.ends_with("peak");
      const std::string metric = r.quantity.substr(q.channel.size() + 1);
      const std::string error = peak ? fmt::format("{:+.3f} %", 100 * (r.simulated - r.reference) / std::abs(r.reference))
                                     : fmt::format("{:.4g}", r.simulated - r.reference);
      const std::string tolerance =
          peak ? fmt::format("{:.3g} %", 100 * r.tolerance / std::abs(r.reference)) : fmt::format("{:.3g}", r.tolerance);
      fmt::print(out, "  {:<22}{:>14.6g}{:>14.6g}{:>14}{:>14.2e}{:>12}  {}\n", metric, r.reference, r.simulated, error,
                 r.reference_error.value_or(std::nan("")), tolerance, r.pass() ? "PASS" : "FAIL");
    }
    fmt::print(out, "  verdict: {}\n", q.pass() ? "PASS" : "FAIL");
  }
  // Counted as validation.png counts them, by comparison (its rows), then by quantity.
  std::size_t comparisons = 0, passed = 0;
  for (const QuantityCheck& q : checks)
    for (const Comparison& r : q.rows) comparisons += 1, passed += r.pass() ? 1 : 0;
  const auto quantities = std::count_if(checks.begin(), checks.end(), [](const QuantityCheck& q) { return q.pass(); });
  fmt::print(out, "\n{} of {} comparisons pass ({} of {} quantities pass all three)\n", passed, comparisons, quantities,
             checks.size());
}

/// The integrators that adapt their step at their defaults: a reference converges as its
/// tolerance is tightened, whatever the history's own step was.
std::vector<std::string> adaptive_integrators() {
  std::vector<std::string> adaptive;
  for (const std::string& name : integrator_names()) {
    IntegratorOptions options;
    options.name = name;
    if (integrator_traits(options).family == IntegratorFamily::adaptive) adaptive.push_back(name);
  }
  return adaptive;
}

}  // namespace

int check_history_command(const ValidateArguments& args, const std::filesystem::path& data_dir) {
  if (args.scenario.empty()) throw ScenarioError("validate: --history needs --scenario, the scenario it was computed for");
  if (!args.measured.empty() || !args.cases.empty())
    throw ScenarioError("validate: --history checks one history; give no --measured or validation file with it");
  const std::vector<std::string> references = adaptive_integrators();
  if (std::find(references.begin(), references.end(), args.reference_solver) == references.end())
    throw ScenarioError(fmt::format("--reference-solver {}: expected {}", args.reference_solver, fmt::join(references, " or ")));
  if (!(args.reference_rtol > 0) || !(args.reference_rtol < 1))
    throw ScenarioError(fmt::format("--reference-rtol {:g}: must be in (0, 1)", args.reference_rtol));
  Processing p;
  if (!args.band.empty()) p.band_low_hz = args.band[0], p.band_high_hz = args.band[1];
  if (!args.window.empty()) p.window = {args.window[0], args.window[1]};
  p.filter_order = args.order;
  p.tolerance = args.tolerance_given ? args.tolerance : kHistoryTolerance;
  check_processing(p, "validate");
  if (args.shift_tolerance && !(*args.shift_tolerance >= 0))
    throw ScenarioError(fmt::format("--shift-tolerance {:g}: must not be negative (s)", *args.shift_tolerance));

  // Everything is read and checked before the reference runs.
  const ForeignHistory theirs = read_foreign_history(args.history);
  const Scenario scenario = load_scenario(args.scenario, reference_overrides(args, args.reference_rtol));
  const double rate = scenario.output.rate;
  check_band_fits(p, std::min(rate, theirs.sample_rate_hz), args.history);
  const Simulation simulation(scenario);
  fmt::print(std::cerr, "validate: reference {} at rtol {:g} of {}\n", args.reference_solver, args.reference_rtol,
             args.scenario);
  const RunResult reference = simulation.run();
  for (const std::string& channel : theirs.channels)
    if (std::find(reference.history.columns.begin(), reference.history.columns.end(), channel) ==
        reference.history.columns.end())
      throw ScenarioError(fmt::format("{}:{}: column '{}' is not a column of history.csv (e.g. {}; rename with "
                                      "'# column {} = OURS')",
                                      theirs.file.string(), theirs.header_line, channel,
                                      fmt::join(reference.history.columns.begin() + 1,
                                                reference.history.columns.begin() +
                                                    std::min<long>(5, static_cast<long>(reference.history.columns.size())),
                                                ", "),
                                      channel));
  // The reference's own error: the same run at 10× the tolerance, the difference / 9
  // (error ∝ rtol; docs/output.md "Error estimate" says where that holds).
  fmt::print(std::cerr, "validate: reference at rtol {:g} for its own error\n", 10 * args.reference_rtol);
  IntegratorOptions looser = scenario.solver;
  looser.rtol *= 10, looser.atol *= 10, looser.atol_velocity *= 10;
  const RunResult coarse_reference = simulation.run(looser);

  const double duration = simulation.duration();
  const double max_lag_s = 0.25 * duration;
  const double shift_tolerance = args.shift_tolerance.value_or(1.0 / rate);
  const std::string case_name = theirs.file.stem().string();
  std::vector<QuantityCheck> checks;
  std::vector<Comparison> rows;
  for (std::size_t j = 0; j < theirs.channels.size(); ++j) {
    const std::string& channel = theirs.channels[j];
    const std::string where = fmt::format("{}: {}", theirs.file.string(), channel);
    const analysis::Record ours = history_record(reference.history, channel, rate);
    const HistoryDifference d = compare_histories(ours, theirs.record(j), p, max_lag_s, where);
    const HistoryDifference own = compare_histories(ours, history_record(coarse_reference.history, channel, rate),
                                                    p, max_lag_s, where);
    const std::string unit = si_unit(quantity_of(channel));
    QuantityCheck q{channel, {}};
    q.rows.push_back({case_name, std::nullopt, channel + " peak", unit, d.peak_reference, d.peak_theirs,
                      p.tolerance * d.peak_reference, std::abs(own.peak_theirs - own.peak_reference) / 9});
    q.rows.push_back({case_name, std::nullopt, channel + " normalised RMS error", "-", 0.0, d.normalised_rms,
                      p.tolerance, own.normalised_rms / 9});
    q.rows.push_back({case_name, std::nullopt, channel + " time shift", "s", 0.0, d.shift_s, shift_tolerance,
                      std::abs(own.shift_s) / 9});
    rows.insert(rows.end(), q.rows.begin(), q.rows.end());
    checks.push_back(std::move(q));
  }
  print_checks(std::cout, checks, theirs,
               fmt::format("{} {} at rtol {:g}", args.scenario, args.reference_solver, args.reference_rtol));
  write_validation_results(args.out, rows, args.plot, data_dir);
  return std::all_of(checks.begin(), checks.end(), [](const QuantityCheck& q) { return q.pass(); }) ? 0
                                                                                                     : kValidationFailed;
}

}  // namespace monovbi
