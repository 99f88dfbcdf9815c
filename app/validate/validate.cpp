#include "app/validate/validate.hpp"
#include "app/output/output_file.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <numbers>

#include "analysis/filter.hpp"
#include "app/output/comfort_summary.hpp"
#include "app/validate/history_check.hpp"
#include "model/bridge/modal_analysis.hpp"
#include "validation/closed_forms/curved_beam.hpp"
#include "validation/closed_forms/fryba.hpp"

namespace monovbi {

namespace {

constexpr double pi = std::numbers::pi;

struct CaseRun {
  RunResult result;
  double rate_hz;
};

CaseRun run_scenario(const std::filesystem::path& scenario, std::vector<Override> overrides,
                     std::optional<double> speed_kmh) {
  if (speed_kmh) overrides.push_back(speed_override(scenario, *speed_kmh));
  const Simulation simulation(load_scenario(scenario, overrides));
  return {simulation.run(), simulation.scenario().output.rate};
}

bool has_column(const History& h, const std::string& name) {
  return std::find(h.columns.begin(), h.columns.end(), name) != h.columns.end();
}

[[noreturn]] void unknown_channel(const std::filesystem::path& file, int line, const std::string& channel,
                                  const History& h) {
  std::vector<std::string> examples;
  for (std::size_t j = 1; j < h.columns.size() && examples.size() < 4; ++j) examples.push_back(h.columns[j]);
  throw ScenarioError(fmt::format("{}:{}: channel '{}' is not a column of the simulated history.csv (e.g. {})",
                                  file.string(), line, channel, fmt::join(examples, ", ")));
}

/// Largest |column| while t ≤ t_max.
double max_abs_until(const History& h, const std::string& column, double t_max) {
  const std::size_t j = h.column(column);
  double m = 0.0;
  for (const auto& row : h.rows)
    if (row[0] <= t_max + 1e-12) m = std::max(m, std::abs(row[j]));
  return m;
}

std::vector<double> family(const std::vector<Mode>& modes, const std::function<bool(const Mode&)>& in_family,
                           std::size_t count) {
  std::vector<double> f;
  for (const Mode& m : modes)
    if (in_family(m) && f.size() < count) f.push_back(m.frequency_hz);
  return f;
}

}  // namespace

Processing processing_from(const std::vector<double>& band, const std::vector<double>& window, int order,
                           std::string_view prefix) {
  Processing p;
  if (!band.empty()) {
    if (band.size() != 2)
      throw ScenarioError(fmt::format("{}band: expected two numbers, LOW HIGH (Hz; 0 for no edge)", prefix));
    p.band_low_hz = band[0], p.band_high_hz = band[1];
  }
  if (!window.empty()) {
    if (window.size() != 2) throw ScenarioError(fmt::format("{}window: expected two numbers, START END (s)", prefix));
    p.window = {window[0], window[1]};
  }
  p.filter_order = order;
  return p;
}

Override speed_override(const std::filesystem::path& scenario, double speed_kmh) {
  bool in_metres_per_second = false;
  try {
    in_metres_per_second = static_cast<bool>(toml::parse_file(scenario.string()).at_path("vehicle.speed"));
  } catch (const toml::parse_error&) {
    // load_scenario reports it with its line
  }
  if (in_metres_per_second) return {"vehicle.speed", fmt::format("{:.17g}", speed_kmh / 3.6)};
  return {"vehicle.speed_kmh", fmt::format("{:.17g}", speed_kmh)};
}

void check_band_fits(const Processing& p, double fs, const std::string& where) {
  const double top = std::max(p.band_low_hz, p.band_high_hz);
  if (p.filtered() && !(top < fs / 2))
    throw ScenarioError(
        fmt::format("{}: band edge {:g} Hz is not below the Nyquist frequency {:g} Hz of the "
                    "{:g} Hz record",
                    where, top, fs / 2, fs));
}

double process(const analysis::Record& record, const Processing& p, const std::string& where) {
  const analysis::Record windowed = filter_and_window(record, p, where);
  return p.metric == Processing::Metric::peak ? analysis::peak_abs(windowed.x) : analysis::rms(windowed.x);
}

analysis::Record filter_and_window(const analysis::Record& record, const Processing& p, const std::string& where) {
  const double fs = record.sample_rate_hz;
  std::vector<double> x = record.x;
  check_band_fits(p, fs, where);
  if (p.filtered()) {
    const analysis::SosFilter filter =
        p.band_low_hz > 0 && p.band_high_hz > 0
            ? analysis::butterworth_bandpass(p.filter_order, p.band_low_hz, p.band_high_hz, fs)
        : p.band_low_hz > 0 ? analysis::butterworth_highpass(p.filter_order, p.band_low_hz, fs)
                            : analysis::butterworth_lowpass(p.filter_order, p.band_high_hz, fs);
    x = filter.apply_zero_phase(x);
  }
  const analysis::Record windowed = analysis::window({x, fs, record.t0}, p.window);
  if (windowed.x.empty())
    throw ScenarioError(fmt::format("{}: window [{:g}, {}] s holds no sample of the record ({:g}–{:g} s)", where,
                                    p.window.start, p.window.end ? fmt::format("{:g}", *p.window.end) : "end",
                                    record.t0, record.t0 + record.duration()));
  return windowed;
}

std::vector<Comparison> compare_history(const std::string& case_name, const MeasuredHistory& measured,
                                        const History& simulated, double simulated_rate_hz, const Processing& p) {
  std::vector<Comparison> rows;
  for (std::size_t j = 0; j < measured.channels.size(); ++j) {
    const std::string& channel = measured.channels[j];
    if (!has_column(simulated, channel)) unknown_channel(measured.file, measured.header_line, channel, simulated);
    const analysis::Record sim = history_record(simulated, channel, simulated_rate_hz);
    const analysis::Record meas = measured.record(j);
    const double start = std::max(meas.t0, sim.t0), end = std::min(meas.t0 + meas.duration(), sim.t0 + sim.duration());
    if (!(end > start))
      throw ScenarioError(
          fmt::format("{}: t0_s: the record ({:g}–{:g} s) and the simulation ({:g}–{:g} s) share no time",
                      measured.file.string(), meas.t0, meas.t0 + meas.duration(), sim.t0, sim.t0 + sim.duration()));
    // The simulation on the measurement's own sample times, over the shared time.
    const analysis::Record sim_on_grid = analysis::resample(sim, meas.sample_rate_hz, meas.t0, end);
    analysis::Record meas_shared = analysis::window(meas, {start, end});
    meas_shared.x.resize(std::min(meas_shared.x.size(), sim_on_grid.x.size()));
    const std::string where = fmt::format("{}: {}", measured.file.string(), channel);
    const double reference = process(meas_shared, p, where), value = process(sim_on_grid, p, where);
    rows.push_back({case_name, measured.speed_kmh, fmt::format("{} {}", channel, to_string(p.metric)),
                    si_unit(quantity_of(channel)), reference, value, p.tolerance * std::abs(reference)});
  }
  return rows;
}

std::vector<Comparison> compare_peaks(const std::string& case_name, const PeakTable& table, double speed_kmh,
                                      const History& simulated, double simulated_rate_hz, const Processing& p) {
  std::vector<Comparison> rows;
  for (const PeakRow& row : table.rows) {
    if (row.speed_kmh != speed_kmh) continue;
    if (!has_column(simulated, row.channel)) unknown_channel(table.file, row.line, row.channel, simulated);
    const std::string where = fmt::format("{}:{}", table.file.string(), row.line);
    const double value = process(history_record(simulated, row.channel, simulated_rate_hz), p, where);
    rows.push_back({case_name, speed_kmh, fmt::format("{} {}", row.channel, to_string(p.metric)),
                    si_unit(quantity_of(row.channel)), row.value, value,
                    row.tolerance.value_or(p.tolerance * std::abs(row.value))});
  }
  return rows;
}

std::vector<Comparison> run_case(const ValidationCase& c) {
  const MeasuredRecord measured = read_measured(c.measured);
  // The band is checked before anything runs: against the record's rate (both sides of a
  // history are filtered at it), or the scenario's output rate (the simulated side of a
  // peak table).
  const Scenario scenario = load_scenario(c.scenario, c.overrides);
  if (const auto* history = std::get_if<MeasuredHistory>(&measured)) {
    check_band_fits(c.processing, history->sample_rate_hz, history->file.string());
    fmt::print(std::cerr, "validate {}: running {}\n", c.name, c.scenario.string());
    const CaseRun run = run_scenario(c.scenario, c.overrides, history->speed_kmh);
    return compare_history(c.name, *history, run.result.history, run.rate_hz, c.processing);
  }
  const auto& table = std::get<PeakTable>(measured);
  std::vector<double> speeds;
  for (const PeakRow& row : table.rows)
    if (std::find(speeds.begin(), speeds.end(), row.speed_kmh) == speeds.end()) speeds.push_back(row.speed_kmh);
  check_band_fits(c.processing, scenario.output.rate, c.scenario.string() + ": output.rate");
  std::vector<Comparison> rows;
  for (double speed : speeds) {
    fmt::print(std::cerr, "validate {}: running {} at {:g} km/h\n", c.name, c.scenario.string(), speed);
    const CaseRun run = run_scenario(c.scenario, c.overrides, speed);
    for (const Comparison& r : compare_peaks(c.name, table, speed, run.result.history, run.rate_hz, c.processing))
      rows.push_back(r);
  }
  return rows;
}

std::vector<Comparison> analytical_cases(const std::filesystem::path& scenarios_dir) {
  namespace fr = closed_forms::fryba;
  namespace cb = closed_forms::curved_beam;
  std::vector<Comparison> rows;
  // Frýba: a constant force crossing at α = v/(2 f₁ L); DAF within 0.5 % (docs/validation.md).
  for (double alpha : {0.5, 1.0}) {
    const double v = alpha * 2 * fr::f1 * fr::L;
    const CaseRun run =
        run_scenario(scenarios_dir / "fryba.toml",
                     {{"solver.name", "\"newmark\""}, {"vehicle.speed", fmt::format("{:.17g}", v)}}, std::nullopt);
    const Scenario s = load_scenario(scenarios_dir / "fryba.toml");
    const double static_deflection = s.vehicle.force * std::pow(fr::L, 3) / (48 * fr::EI);
    const double daf = max_abs_until(run.result.history, "span1.mid.uz", fr::L / v) / static_deflection;
    const double exact = fr::fryba_daf(alpha);
    rows.push_back(
        {"fryba", v * 3.6, fmt::format("mid-span DAF, alpha = {:g}", alpha), "-", exact, daf, 0.005 * exact});
  }
  // Yang & Yau (1997): peaks while the mass is on the span (docs/validation.md).
  {
    const Scenario s = load_scenario(scenarios_dir / "yang-yau.toml");
    const CaseRun run = run_scenario(scenarios_dir / "yang-yau.toml", {}, std::nullopt);
    const double on_span = s.bridge.spans.front() / s.vehicle.speed;
    const double kmh = s.vehicle.speed * 3.6;
    rows.push_back({"yang-yau", kmh, "max mid-span deflection", "m", 2.408e-3,
                    max_abs_until(run.result.history, "span1.mid.uz", on_span), 0.01 * 2.408e-3});
    rows.push_back({"yang-yau", kmh, "max vehicle acceleration", "m/s^2", 0.148,
                    max_abs_until(run.result.history, "car1.az", on_span), 0.03 * 0.148});
  }
  // Bare span (pc-span.toml): Euler–Bernoulli and St Venant closed forms, 1 %
  // (docs/validation.md), and the fork-supported arc at R = 150 m (curved_beam.hpp).
  {
    BridgeSpec spec = load_scenario(scenarios_dir / "pc-span.toml").bridge;
    const SectionProperties& q = spec.section;
    const double L = spec.spans.front(), m = q.mass_per_length, rho_ip = q.polar_mass_moment_per_length();
    const auto modes = modal_analysis(Bridge(spec), 40);
    auto kind = [](ModeKind k) { return [k](const Mode& mode) { return mode.kind == k; }; };
    const auto vertical = family(modes, kind(ModeKind::vertical), 3),
               lateral = family(modes, kind(ModeKind::lateral), 3),
               torsional = family(modes, kind(ModeKind::torsional), 3);
    for (std::size_t n = 1; n <= 3; ++n) {
      const double nn = static_cast<double>(n * n), bending = nn * pi / (2 * L * L);
      const double fv = bending * std::sqrt(q.E * q.I_vertical / m), fl = bending * std::sqrt(q.E * q.I_lateral / m);
      const double ft = static_cast<double>(n) / (2 * L) * std::sqrt(q.G * q.J / rho_ip);
      auto add = [&](const char* what, const std::vector<double>& fe, double exact) {
        rows.push_back({"bare span", std::nullopt, fmt::format("{} mode {}", what, n), "Hz", exact,
                        fe.size() >= n ? fe[n - 1] : std::nan(""), 0.01 * exact});
      };
      add("vertical", vertical, fv);
      add("lateral", lateral, fl);
      add("torsional", torsional, ft);
    }
    const double R = 150.0;
    spec.alignment = std::make_shared<const Alignment>(Alignment::circular_arc(L, R, CurveDirection::right, 0.0));
    const auto curved = family(
        modal_analysis(Bridge(spec), 60),
        [](const Mode& mode) { return mode.vertical_share + mode.torsional_share > 0.5; }, 3);
    const auto exact = cb::lowest_out_of_plane_frequencies(3, L, R, q.E * q.I_vertical, q.G * q.J, m, rho_ip);
    for (std::size_t j = 0; j < 3; ++j)
      rows.push_back({"curved span R = 150 m", std::nullopt, fmt::format("out-of-plane mode {}", j + 1), "Hz", exact[j],
                      curved.size() > j ? curved[j] : std::nan(""), 0.01 * exact[j]});
  }
  return rows;
}

void write_validation_csv(const std::filesystem::path& dir, const std::vector<Comparison>& rows) {
  make_output_directory(dir);
  write_atomically(dir / "validation.csv", [&](std::ostream& out) {
    fmt::print(out, "case,speed_kmh,quantity,unit,reference,simulated,error,relative_error,tolerance,pass,"
               "reference_error\n");
    for (const Comparison& r : rows) {
      const double error = r.simulated - r.reference;
      // No relative error against a reference of 0 (a history check's RMS error and shift): empty.
      fmt::print(out, "\"{}\",{},\"{}\",{},{:.10g},{:.10g},{:.6g},{},{:.6g},{},{}\n", r.case_name,
                 r.speed_kmh ? fmt::format("{:.6g}", *r.speed_kmh) : "", r.quantity, r.unit, r.reference, r.simulated,
                 error, r.reference != 0 ? fmt::format("{:.6g}", error / std::abs(r.reference)) : "", r.tolerance,
                 r.pass() ? "PASS" : "FAIL", r.reference_error ? fmt::format("{:.6g}", *r.reference_error) : "");
    }
  });
}

void print_validation(std::ostream& out, const std::vector<Comparison>& rows) {
  fmt::print(out, "{:<24}{:>9}  {:<34}{:>13}{:>13}{:>10}{:>9}  {}\n", "case", "km/h", "quantity", "reference",
             "simulated", "error", "tol.", "result");
  std::size_t passed = 0;
  for (const Comparison& r : rows) {
    const double relative = r.reference != 0 ? (r.simulated - r.reference) / std::abs(r.reference) : std::nan("");
    const double tolerance = r.reference != 0 ? r.tolerance / std::abs(r.reference) : std::nan("");
    fmt::print(out, "{:<24}{:>9}  {:<34}{:>13.5g}{:>13.5g}{:>+9.2f}%{:>8.2f}%  {}\n", r.case_name,
               r.speed_kmh ? fmt::format("{:.1f}", *r.speed_kmh) : "", r.quantity + " [" + r.unit + "]", r.reference,
               r.simulated, 100 * relative, 100 * tolerance, r.pass() ? "PASS" : "FAIL");
    passed += r.pass() ? 1 : 0;
  }
  fmt::print(out, "\n{} of {} comparisons pass\n", passed, rows.size());
}

void write_validation_results(const std::filesystem::path& dir, const std::vector<Comparison>& rows, bool plot,
                              const std::filesystem::path& data_dir) {
  write_validation_csv(dir, rows);
  if (plot) {
    const std::string command =
        fmt::format("/usr/bin/python3 '{}/scripts/plot_validation.py' '{}'", data_dir.string(), dir.string());
    if (std::system(command.c_str()) != 0)
      throw std::runtime_error(
          "plotting failed (needs /usr/bin/python3 with matplotlib: scripts/setup.sh); "
          "validation.csv is complete; rerun with --no-plot for the CSV alone");
  }
  fmt::print("wrote {}/validation.csv{}\n", dir.string(), plot ? " and validation.png" : "");
}

std::filesystem::path default_validation_dir(const ValidateArguments& args) {
  const std::filesystem::path root = "out/validate";
  for (const std::string& compared : {args.history, args.measured, args.cases})
    if (!compared.empty()) return root / std::filesystem::path(compared).stem();
  return root / "analytical";
}

int validate_command(const ValidateArguments& given, const std::filesystem::path& data_dir) {
  ValidateArguments args = given;
  if (args.out.empty()) args.out = default_validation_dir(args).string();
  if (!args.history.empty()) return check_history_command(args, data_dir);
  const bool single = !args.measured.empty() || !args.scenario.empty();
  if (!args.cases.empty() && single)
    throw ScenarioError("validate: give either a validation file or --measured with --scenario, not both");
  if (single && (args.measured.empty() || args.scenario.empty()))
    throw ScenarioError("validate: --measured and --scenario go together");
  std::vector<ValidationCase> cases;
  if (!args.cases.empty()) {
    cases = read_validation_file(args.cases);
  } else if (single) {
    ValidationCase c;
    c.name = std::filesystem::path(args.measured).stem().string();
    c.scenario = args.scenario;
    c.measured = args.measured;
    for (const std::string& s : args.sets) c.overrides.push_back(parse_override(s));
    Processing& p = c.processing;
    p = processing_from(args.band, args.window, args.order);
    if (args.metric != "peak" && args.metric != "rms")
      throw ScenarioError(fmt::format("--metric {}: expected peak or rms", args.metric));
    p.metric = args.metric == "peak" ? Processing::Metric::peak : Processing::Metric::rms;
    p.tolerance = args.tolerance;
    check_processing(p, "validate");
    cases.push_back(std::move(c));
  }
  // Every file is read before the first (long) run, so bad input fails at once.
  for (const ValidationCase& c : cases) {
    (void)read_measured(c.measured);
    (void)load_scenario(c.scenario, c.overrides);
  }
  std::vector<Comparison> rows;
  if (cases.empty()) {
    rows = analytical_cases(data_dir / "scenarios");
  } else {
    for (const ValidationCase& c : cases)
      for (const Comparison& r : run_case(c)) rows.push_back(r);
  }
  print_validation(std::cout, rows);
  write_validation_results(args.out, rows, args.plot, data_dir);
  const bool all_pass = std::all_of(rows.begin(), rows.end(), [](const Comparison& r) { return r.pass(); });
  return all_pass ? 0 : kValidationFailed;
}

}  // namespace monovbi
