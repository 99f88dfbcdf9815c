// monovbi: coupled vibration of straddle-monorail trains and track-beam bridges.
//
// Exit codes: 0 success, 2 bad input (scenario, key, value or command line),
// 3 solver failure (with time, component and SUNDIALS flag), 1 anything else.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ostream.h>

#include "app/scenario/data_directory.hpp"
#include "app/validate/error_estimate.hpp"
#include "app/output/output.hpp"
#include "app/output/output_file.hpp"
#include "app/run/progress_line.hpp"
#include "app/output/provenance.hpp"
#include "app/run/range_checks.hpp"
#include "app/scenario/scenario.hpp"
#include "app/run/simulation.hpp"
#include "app/calibrate/calibrate.hpp"
#include "app/run/sensitivities.hpp"
#include "app/run/studies.hpp"
#include "app/sweep/sweep.hpp"
#include "app/sweep/sweep_processes.hpp"
#include "app/validate/validate.hpp"
#include "analysis/welch.hpp"
#include "app/output/vtk_writer.hpp"
#include "model/track/irregularity.hpp"
#include "model/bridge/modal_analysis.hpp"
#include "solvers/integrator.hpp"

namespace {

using namespace monovbi;

constexpr int kBadInput = 2;
constexpr int kSolverFailure = 3;
constexpr int kOutputFailure = 5;  // a result file that cannot be written

struct RunArguments {
  std::string scenario;
  std::string solver;
  std::vector<std::string> sets;
  std::string out;
  bool quiet = false;
  bool force = false;
  int error_estimate = 0;  ///< runs in all (2 or 3); 0: as the scenario's solver.error_estimate
  bool crawl = false;          ///< the quasi-static reference instead of the run
  bool amplification = false;  ///< the run and the crawl: dynamic amplification factors
  std::vector<std::string> sensitivities;  ///< keys to differentiate the run by (docs/output.md)
  bool finite_differences = false;         ///< by central differences over reruns, not IDAS
  // Pictures (docs/output.md): a quick-look PNG beside the results, a ParaView series.
  bool plot = false;
  std::string vtk;
  int vtk_every = 20;
  double vtk_scale = 100.0;
};

/// Where the plotting scripts shipped with monovbi are: the one place that knows.
std::filesystem::path script_path(std::string_view name) {
  return data_directory() / "scripts" / name;
}

/// Runs the plotting script `name` with /usr/bin/python3 on the results in `dir`; `instead`
/// tells the user how to do without the plot when it fails.
void run_plot_script(std::string_view name, const std::filesystem::path& dir, std::string_view instead) {
  const std::string command = fmt::format("/usr/bin/python3 '{}' '{}'", script_path(name).string(), dir.string());
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error(fmt::format("plotting failed (needs /usr/bin/python3 with matplotlib: scripts/setup.sh); {}",
                                         instead));
}

/// --out, or the command's own default folder: out/<name>/ for run, out/<name>/<command>/
/// for the others (modes, irregularity), so that no command overwrites another's files.
std::filesystem::path output_dir(const std::string& requested, const Scenario& scenario, std::string_view command = {}) {
  if (!requested.empty()) return requested;
  const std::filesystem::path run_dir = std::filesystem::path("out") / scenario.name;
  return command.empty() ? run_dir : run_dir / command;
}

struct ModesArguments {
  std::string scenario;
  int count = 12;
  std::string out;
  std::vector<std::string> sets;
  bool vehicle = false;
};

/// The vehicle's own modes on a rigid track: M ü + (K_suspension + Σ k BᵀB) u = 0, each
/// named by the DOF with the largest share of its modal mass.
int vehicle_modes_command(const ModesArguments& args, const Scenario& scenario) {
  // Named, not bound: the writers' lambdas capture them.
  const auto named = vehicle_modes_on_rigid_track(scenario);
  const auto& unknown_names = named.unknown_names;
  const auto& modes = named.modes;
  const auto dir = output_dir(args.out, scenario, "modes");
  const std::size_t shown = std::min<std::size_t>(static_cast<std::size_t>(args.count), modes.size());
  fmt::print("{:>5}{:>14}  {:<28}{:>8}\n", "mode", "frequency_hz", "dominant DOF", "share");
  for (std::size_t j = 0; j < shown; ++j)
    fmt::print("{:>5}{:>14.5f}  {:<28}{:>8.3f}\n", j + 1, modes[j].frequency_hz, unknown_names[modes[j].dominant],
               modes[j].share);
  make_output_directory(dir);
  write_atomically(dir / "vehicle_modes.csv", [&](std::ostream& table) {
    fmt::print(table, "mode,frequency_hz,dominant_dof,share\n");
    for (std::size_t j = 0; j < shown; ++j)
      fmt::print(table, "{},{:.10g},{},{:.6f}\n", j + 1, modes[j].frequency_hz, unknown_names[modes[j].dominant],
                 modes[j].share);
  });
  fmt::print("\nwrote {}/vehicle_modes.csv (the vehicle alone on a rigid track)\n", dir.string());
  return 0;
}

std::vector<Override> overrides_from(const std::vector<std::string>& sets, const std::string& solver) {
  std::vector<Override> overrides;
  for (const std::string& s : sets) overrides.push_back(parse_override(s));
  if (!solver.empty()) overrides.push_back({"solver.name", '"' + solver + '"'});
  return overrides;
}


int run_command(const RunArguments& args) {
  Scenario scenario = load_scenario(args.scenario, overrides_from(args.sets, args.solver), args.force);
  if (args.amplification) scenario.output.bridge_forces = true;  // the pier-base moments
  if (args.plot && scenario.output.history == HistoryFile::peaks)
    throw ScenarioError(fmt::format("{}: output.history = \"peaks\": --plot draws history.csv, which it leaves out",
                                    args.scenario));
  if (args.plot && scenario.output.format == OutputFormat::hdf5)
    throw ScenarioError(fmt::format("{}: output.format = \"hdf5\": --plot draws history.csv, which it leaves out",
                                    args.scenario));
  // Read now, so that the hash is of the file as it was run, not as it is after an edit.
  std::vector<std::string> overrides = args.sets;
  if (!args.solver.empty()) overrides.push_back(fmt::format("solver.name=\"{}\"", args.solver));
  nlohmann::ordered_json provenance = provenance_of(scenario, overrides);
  if (args.crawl) provenance["solver"] = {{"name", "quasi-static"}};  // no integrator runs
  const Simulation simulation(scenario);
  std::optional<VtkSeries> vtk;
  if (!args.vtk.empty()) vtk.emplace(simulation, VtkOptions{args.vtk, args.vtk_every, args.vtk_scale});
  ProgressLine progress(std::cerr, simulation.duration(), !args.quiet && ProgressLine::stderr_is_terminal());
  const Observer observe = [&](double t, const Vector& u, const Vector&, const Vector&) {
    progress.update(t);
    if (vtk) vtk->observe(t, u);
  };
  SensitivityStudy study;
  RunResult result;
  if (!args.sensitivities.empty()) {
    const SensitivityMethod method =
        args.finite_differences ? SensitivityMethod::finite_differences : SensitivityMethod::forward;
    if (method == SensitivityMethod::forward) require_forward_sensitivities(scenario, "--sensitivities");
    result = run_with_sensitivities(simulation, args.scenario, overrides_from(args.sets, args.solver),
                                    args.sensitivities, method, args.force, study);
    result.sensitivities = std::move(study.table);
  } else {
    result = args.crawl ? simulation.crawl(observe) : simulation.run(observe);
  }
  progress.finish();
  nlohmann::ordered_json summary = make_summary(simulation, result);
  if (!args.sensitivities.empty()) summary["sensitivities"] = std::move(study.summary);
  if (args.amplification) summary["dynamic_amplification"] = amplification_summary(simulation, result, simulation.crawl());
  if (const int runs = args.error_estimate ? args.error_estimate : scenario.error_estimate_runs; runs > 0)
    summary["error_estimate"] = estimate_errors(simulation, summary, runs, args.quiet ? nullptr : &std::cerr);
  summary["provenance"] = std::move(provenance);
  const auto dir = output_dir(args.out, scenario);
  write_results(dir, result, summary, scenario.output);
  const std::filesystem::path series = vtk ? vtk->write() : std::filesystem::path();
  if (args.plot) run_plot_script("quicklook.py", dir, "rerun without --plot for the results alone");
  if (!args.quiet) {
    print_summary(std::cout, summary);
    print_error_estimate(std::cout, summary);
    std::vector<std::string> files;
    for (const auto& [table, units] : summary["column_units"].items())  // "results.h5/history": results.h5
      if (const std::string file = table.substr(0, table.find('/')); std::find(files.begin(), files.end(), file) == files.end())
        files.push_back(file);
    files.push_back("summary.json");
    if (args.plot) files.push_back("quicklook.png");
    fmt::print("\nwrote {}/{}\n", dir.string(), fmt::join(files, ", "));
    if (vtk) fmt::print("wrote {} ({} frames, displacements drawn × {:g})\n", series.string(), vtk->frames(), args.vtk_scale);
    std::cout.flush();
  }
  print_warnings(std::cerr, summary["warnings"]);  // --quiet too: the results may be outside the model's range
  return 0;
}

struct CalibrateArguments {
  std::string scenario, measured, solver, out;
  std::vector<std::string> fit, sets, bounds;
  std::vector<double> band, window;
  int order = 4;
  std::string misfit = "history";
  bool finite_differences = false;
  int max_iterations = 30;
  bool plot = true;
  bool quiet = false;
};

/// "KEY=LOW:HIGH" as the key's bounds (SI), or a ScenarioError naming the argument.
std::pair<std::string, std::pair<double, double>> parse_bounds(const std::string& text) {
  const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  const auto number = [&](const std::string& part) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || part.empty() || !std::isfinite(x))
      throw ScenarioError(fmt::format("--bounds {}: expected KEY=LOW:HIGH with two numbers", text));
    return x;
  };
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
    throw ScenarioError(fmt::format("--bounds {}: expected KEY=LOW:HIGH", text));
  const double low = number(text.substr(eq + 1, colon - eq - 1)), high = number(text.substr(colon + 1));
  if (!(low < high)) throw ScenarioError(fmt::format("--bounds {}: LOW must be below HIGH", text));
  return {text.substr(0, eq), {low, high}};
}

/// docs/measured.md, "Calibration": DIR/calibration.json, calibration.csv, calibrated.toml
/// (and calibration.png).
int calibrate_command(const CalibrateArguments& args) {
  CalibrationOptions options;
  options.scenario = args.scenario;
  options.measured = args.measured;
  options.overrides = overrides_from(args.sets, args.solver);
  options.keys = args.fit;
  const Scenario scenario = load_scenario(args.scenario, options.overrides);
  options.bounds.assign(options.keys.size(), std::nullopt);
  for (const std::string& text : args.bounds) {
    const auto [key, bounds] = parse_bounds(text);
    const auto at = std::find(options.keys.begin(), options.keys.end(), key);
    if (at == options.keys.end()) throw ScenarioError(fmt::format("--bounds {}: {} is not among --fit", text, key));
    options.bounds[static_cast<std::size_t>(at - options.keys.begin())] = bounds;
  }
  options.processing = processing_from(args.band, args.window, args.order);
  check_processing(options.processing, "calibrate");
  options.misfit = misfit_named(args.misfit);
  options.method = args.finite_differences ? SensitivityMethod::finite_differences : SensitivityMethod::forward;
  options.max_iterations = args.max_iterations;
  const CalibrationResult result = calibrate(options, args.quiet ? nullptr : &std::cerr);
  const auto dir = output_dir(args.out, scenario, "calibrate");
  write_calibration(dir, options, result);
  if (args.plot) run_plot_script("plot_calibration.py", dir, "rerun with --no-plot for the files alone");
  if (!args.quiet) {
    print_calibration(std::cout, result);
    fmt::print("\nwrote {}/calibration.json, calibration.csv, calibrated.toml{}\n", dir.string(),
               args.plot ? ", calibration.png" : "");
  }
  return 0;
}

struct SweepArguments {
  std::string sweep;
  std::string out;
  int jobs = 0;
  bool resume = false;
};

/// docs/sweep.md. Under mpirun every rank reads the sweep file; only rank 0 reports its errors.
int sweep_command(const SweepArguments& args) {
  const auto processes = join_sweep_processes();
  SweepDefinition sweep;
  try {
    sweep = load_sweep(args.sweep);
  } catch (const ScenarioError&) {
    if (processes->rank() != 0) return kBadInput;
    throw;
  }
  return run_sweep(sweep, {args.out, args.jobs, args.resume}, *processes, std::cerr);
}

struct IrregularityArguments {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  double spacing = 0.0;
  bool plot = true;
};

/// DIR/profile.csv (x, vertical, lateral in m), DIR/psd.csv (Welch estimate of each sample
/// beside its target) and DIR/irregularity.png.
int irregularity_command(const IrregularityArguments& args) {
  const Scenario scenario = load_scenario(args.scenario, overrides_from(args.sets, ""), /*allow_large_output=*/true);
  const IrregularitySpec& spec = scenario.irregularity;
  const IrregularitySample sample = sample_irregularity(scenario, args.spacing);
  const std::vector<double>&x = sample.x, &vertical = sample.vertical, &lateral = sample.lateral;
  const std::size_t samples = x.size();
  const auto dir = output_dir(args.out, scenario, "irregularity");
  make_output_directory(dir);
  write_atomically(dir / "profile.csv", [&](std::ostream& out) {
    fmt::print(out, "x,vertical,lateral\n");
    for (std::size_t i = 0; i < samples; ++i) fmt::print(out, "{:.6f},{:.9e},{:.9e}\n", x[i], vertical[i], lateral[i]);
  });
  const PsdEstimate &v = sample.vertical_psd, &l = sample.lateral_psd;
  write_atomically(dir / "psd.csv", [&](std::ostream& out) {
    fmt::print(out, "omega,vertical_welch,vertical_target,lateral_welch,lateral_target\n");
    for (std::size_t m = 1; m < v.omega.size(); ++m)
      fmt::print(out, "{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n", v.omega[m], v.density[m], sample.vertical_target[m],
                 l.density[m], sample.lateral_target[m]);
  });
  fmt::print("irregularity of {}: vertical \"{}\", lateral \"{}\", seed {}, wavelengths {}–{} m\n", scenario.name,
             spec.measured ? "measured" : spec.vertical, spec.measured ? "measured" : spec.lateral, spec.seed,
             spec.wavelength_min, spec.wavelength_max);
  fmt::print("sample RMS over {:.0f} m: vertical {:.3f} mm, lateral {:.3f} mm\n", sample.length,
             1e3 * sample.rms_vertical, 1e3 * sample.rms_lateral);
  if (!spec.measured)
    fmt::print("target RMS in the band: vertical {:.3f} mm, lateral {:.3f} mm\n", 1e3 * sample.target_rms_vertical,
               1e3 * sample.target_rms_lateral);
  if (args.plot) run_plot_script("plot_irregularity.py", dir, "rerun with --no-plot for the CSV files alone");
  fmt::print("wrote {}/profile.csv, psd.csv{}\n", dir.string(), args.plot ? " and irregularity.png" : "");
  return 0;
}

int modes_command(const ModesArguments& args) {
  const Scenario scenario = load_scenario(args.scenario, overrides_from(args.sets, ""), /*allow_large_output=*/true);
  if (args.count < 1) throw ScenarioError(fmt::format("--count {}: must be at least 1", args.count));
  if (args.vehicle) return vehicle_modes_command(args, scenario);
  const auto named = bridge_modes(scenario, args.count);
  const auto& unknown_names = named.unknown_names;  // captured below
  const auto& modes = named.modes;

  fmt::print("{:>5}{:>14}  {:<10}{:>10}{:>10}{:>10}{:>10}{:>10}\n", "mode", "frequency_hz", "kind", "vertical",
             "lateral", "torsional", "axial", "pier");
  for (std::size_t j = 0; j < modes.size(); ++j) {
    const Mode& m = modes[j];
    fmt::print("{:>5}{:>14.5f}  {:<10}{:>10.3f}{:>10.3f}{:>10.3f}{:>10.3f}{:>10.3f}\n", j + 1, m.frequency_hz,
               to_string(m.kind), m.vertical_share, m.lateral_share, m.torsional_share, m.axial_share, m.pier_share);
  }
  const auto dir = output_dir(args.out, scenario, "modes");
  make_output_directory(dir);
  write_atomically(dir / "modes.csv", [&](std::ostream& table) {
    fmt::print(table, "mode,frequency_hz,kind,vertical_share,lateral_share,torsional_share,axial_share,pier_share\n");
    for (std::size_t j = 0; j < modes.size(); ++j)
      fmt::print(table, "{},{:.10g},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", j + 1, modes[j].frequency_hz,
                 to_string(modes[j].kind), modes[j].vertical_share, modes[j].lateral_share, modes[j].torsional_share,
                 modes[j].axial_share, modes[j].pier_share);
  });
  write_atomically(dir / "mode_shapes.csv", [&](std::ostream& shapes) {
    fmt::print(shapes, "unknown");
    for (std::size_t j = 0; j < modes.size(); ++j) fmt::print(shapes, ",mode{}", j + 1);
    fmt::print(shapes, "\n");
    for (std::size_t i = 0; i < unknown_names.size(); ++i) {
      fmt::print(shapes, "{}", unknown_names[i]);
      for (const Mode& m : modes) fmt::print(shapes, ",{:.8g}", m.shape[static_cast<Index>(i)]);
      fmt::print(shapes, "\n");
    }
  });
  fmt::print("\nwrote {}/modes.csv and mode_shapes.csv (shapes mass-normalised, per unknown)\n", dir.string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"monovbi: straddle-monorail train / curved track-beam bridge coupled vibration"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_line(), "Print the version and source commit, then exit");

  RunArguments run_args;
  CLI::App* run = app.add_subcommand("run", "Run a scenario; writes DIR/history.csv and DIR/summary.json");
  run->add_option("scenario", run_args.scenario, "Scenario file (TOML)")->required();
  run->add_option("--solver", run_args.solver, fmt::format("Integrator: {}", fmt::join(integrator_names(), ", ")));
  run->add_option("--set", run_args.sets, "Override a key: section.key=value (value read as TOML)");
  run->add_option("--out", run_args.out, "Output folder (default out/<name>/)");
  run->add_flag("--quiet", run_args.quiet, "Print nothing on success but the warnings (on stderr)");
  run->add_flag("--force", run_args.force, "Allow more than 10^7 history rows (docs/reliability.md)");
  run->add_flag("--error-estimate{2}", run_args.error_estimate,
                "Rerun at Δt/2 (=3: and Δt/4), or rtol/10 (=3: and rtol/100), and estimate each peak's error "
                "(docs/output.md)")
      ->check(CLI::IsMember({2, 3}));
  CLI::Option* crawl = run->add_flag("--crawl", run_args.crawl,
                                     "Run the quasi-static reference instead: the train crawling through the same "
                                     "stations, every speed term zero (docs/output.md)");
  run->add_flag("--amplification", run_args.amplification,
                "Also run the crawl; summary.json gives each mid-span deflection's and pier-base moment's dynamic "
                "amplification (turns output.bridge_forces on)")
      ->excludes(crawl);
  crawl->excludes("--error-estimate");
  CLI::Option* sensitivities =
      run->add_option("--sensitivities", run_args.sensitivities,
                      "Also write DIR/sensitivities.csv and the peaks' sensitivities to these keys, comma-separated "
                      "(forward sensitivities: --solver ida; docs/output.md)")
          ->delimiter(',')
          ->excludes(crawl);
  run->add_flag("--finite-differences", run_args.finite_differences,
                "--sensitivities by central differences over reruns at p(1 ± 1e-3) and p(1 ± 2e-3), for any integrator")
      ->needs(sensitivities);
  run->add_flag("--plot", run_args.plot, "Also write DIR/quicklook.png: accelerations and the lowest tyre force");
  CLI::Option* vtk_option =
      run->add_option("--vtk", run_args.vtk, "Write a ParaView time series into this folder: VTK_DIR/series.pvd");
  run->add_option("--vtk-every", run_args.vtk_every, "--vtk: keep every Nth output row (default 20)")
      ->check(CLI::Range(1, 1000000))
      ->needs(vtk_option);
  run->add_option("--vtk-scale", run_args.vtk_scale, "--vtk: draw displacements this many times larger (default 100)")
      ->check(CLI::Range(0.0, 1e9))
      ->needs(vtk_option);

  ModesArguments modes_args;
  CLI::App* modes = app.add_subcommand("modes", "Natural frequencies and mode shapes of the bridge");
  modes->add_option("scenario", modes_args.scenario, "Scenario file (TOML)")->required();
  modes->add_option("--count", modes_args.count, "Number of modes (default 12)");
  modes->add_option("--set", modes_args.sets, "Override a key: section.key=value");
  modes->add_option("--out", modes_args.out, "Output folder (default out/<name>/modes/)");
  modes->add_flag("--vehicle", modes_args.vehicle, "Modes of the vehicle alone on a rigid track");

  SweepArguments sweep_args;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a scenario over a grid or list of cases: DIR/cases/<id>/, DIR/sweep.csv (docs/sweep.md)");
  sweep->add_option("sweep", sweep_args.sweep, "Sweep file (TOML)")->required();
  sweep->add_option("--out", sweep_args.out, "Output folder (empty or new, or this sweep's with --resume)")->required();
  sweep->add_option("--jobs", sweep_args.jobs, "Cases run at once per process (default: all cores)")
      ->check(CLI::Range(1, 4096));
  sweep->add_flag("--resume", sweep_args.resume, "Continue an interrupted sweep in --out, skipping complete cases");

  CalibrateArguments calibrate_args;
  CLI::App* calibrate_app = app.add_subcommand(
      "calibrate", "Fit scenario keys to a measured time history: values, standard errors, correlations and a "
                   "calibrated scenario (docs/measured.md)");
  calibrate_app->add_option("scenario", calibrate_args.scenario, "Scenario file (TOML)")->required();
  calibrate_app->add_option("--measured", calibrate_args.measured, "Measured time history (CSV, docs/measured.md)")
      ->required();
  calibrate_app->add_option("--fit", calibrate_args.fit, "The keys to fit, comma-separated (those of --sensitivities)")
      ->delimiter(',')
      ->required();
  calibrate_app->add_option("--bounds", calibrate_args.bounds,
                            "KEY=LOW:HIGH in the key's SI unit (default: a tenth to ten times the start)");
  calibrate_app->add_option("--solver", calibrate_args.solver, "Integrator (ida for forward sensitivities)");
  calibrate_app->add_option("--set", calibrate_args.sets, "Override a key of the scenario: section.key=value");
  calibrate_app->add_option("--band", calibrate_args.band, "Band-pass edges LOW HIGH in Hz (0: no edge), zero phase")
      ->expected(2);
  calibrate_app->add_option("--order", calibrate_args.order, "Butterworth order of the band-pass (default 4)");
  calibrate_app->add_option("--window", calibrate_args.window, "Time window START END in s (default: all)")->expected(2);
  calibrate_app->add_option("--misfit", calibrate_args.misfit,
                            "history (each filtered sample, default) or rms (each channel's RMS)");
  calibrate_app->add_flag("--finite-differences", calibrate_args.finite_differences,
                          "The Jacobian by central differences over reruns, for any integrator");
  calibrate_app->add_option("--max-iterations", calibrate_args.max_iterations, "Levenberg–Marquardt iterations (30)")
      ->check(CLI::Range(1, 1000));
  calibrate_app->add_option("--out", calibrate_args.out, "Output folder (default out/<name>/calibrate/)");
  calibrate_app->add_flag("!--no-plot", calibrate_args.plot, "Write the files without calibration.png");
  calibrate_app->add_flag("--quiet", calibrate_args.quiet, "Print nothing on success");

  ValidateArguments validate_args;
  CLI::App* validate = app.add_subcommand(
      "validate", "Compare with measured records, or (no file) run the analytical cases: DIR/validation.csv and "
                  "validation.png; exit 4 when a comparison fails (docs/measured.md)");
  validate->add_option("cases", validate_args.cases, "Validation file (TOML) listing cases");
  validate->add_option("--measured", validate_args.measured, "Measured record: peak table or time history (CSV)");
  validate->add_option("--scenario", validate_args.scenario, "Scenario file (TOML) the record is compared with");
  validate->add_option("--set", validate_args.sets, "Override a key of the scenario: section.key=value");
  validate->add_option("--band", validate_args.band, "Band-pass edges LOW HIGH in Hz (0: no edge), zero phase")
      ->expected(2);
  validate->add_option("--order", validate_args.order, "Butterworth order of the band-pass (default 4)");
  validate->add_option("--window", validate_args.window, "Time window START END in s (default: all)")->expected(2);
  validate->add_option("--metric", validate_args.metric, "peak (default) or rms");
  validate->add_option("--tolerance", validate_args.tolerance, "Relative tolerance where the file gives none (0.1)");
  validate->add_option("--out", validate_args.out, "Output folder (default out/validate/<stem of the file compared>/, or out/validate/analytical/)");
  validate->add_flag("!--no-plot", validate_args.plot, "Write validation.csv only");
  validate->add_option("--history", validate_args.history,
                       "Another code's time history (CSV) to check against a monovbi reference of --scenario");
  validate->add_option("--reference-solver", validate_args.reference_solver, "--history: ida (default) or arkode");
  validate->add_option("--reference-rtol", validate_args.reference_rtol, "--history: the reference's rtol (1e-8)");
  validate->add_option("--shift-tolerance", validate_args.shift_tolerance,
                       "--history: largest time shift that passes, s (default: one output sample)");

  IrregularityArguments irregularity_args;
  CLI::App* irregularity = app.add_subcommand(
      "irregularity", "Sample the scenario's track irregularity: DIR/profile.csv, psd.csv and irregularity.png");
  irregularity->add_option("scenario", irregularity_args.scenario, "Scenario file (TOML)")->required();
  irregularity->add_option("--set", irregularity_args.sets, "Override a key: section.key=value");
  irregularity->add_option("--out", irregularity_args.out, "Output folder (default out/<name>/irregularity/)");
  irregularity->add_option("--spacing", irregularity_args.spacing, "Sample spacing in m (default λ_min/8)");
  irregularity->add_flag("!--no-plot", irregularity_args.plot, "Write the CSV files only");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }

  try {
    if (*run) return run_command(run_args);
    if (*modes) return modes_command(modes_args);
    if (*irregularity) return irregularity_command(irregularity_args);
    if (*sweep) return sweep_command(sweep_args);
    if (*calibrate_app) return calibrate_command(calibrate_args);
    if (*validate) {
      validate_args.tolerance_given = validate->count("--tolerance") > 0;
      return validate_command(validate_args, data_directory());
    }
  } catch (const ScenarioError& e) {
    fmt::print(std::cerr, "error: {}\n", e.what());
    return kBadInput;
  } catch (const ModeLimitError& e) {  // a limit of the modal analysis: the input asks too much
    fmt::print(std::cerr, "error: {}\n", e.what());
    return kBadInput;
  } catch (const OutputError& e) {  // a full disk, an unwritable folder: nothing partial is left
    fmt::print(std::cerr, "error: {}\n", e.what());
    return kOutputFailure;
  } catch (const SolverError& e) {
    fmt::print(std::cerr, "{}\n", e.report());
    return kSolverFailure;
  } catch (const std::exception& e) {
    fmt::print(std::cerr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
