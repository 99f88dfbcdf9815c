#include "app/output/output.hpp"

#include "app/output/comfort_summary.hpp"
#include "app/output/output_file.hpp"
#include "app/output/provenance.hpp"
#include "app/run/range_checks.hpp"
#include "app/run/tyre_forces.hpp"

#include <fstream>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

#if MONOVBI_HDF5
#include "app/output/hdf5_file.hpp"
#endif

namespace monovbi {

namespace {

/// The row with each −0 made +0, so that a zero is written "0", never "-0" (−0 + 0 = +0).
std::vector<double> without_negative_zeros(std::vector<double> row) {
  for (double& x : row) x += 0.0;
  return row;
}

}  // namespace

nlohmann::ordered_json make_summary(const Simulation& simulation, const RunResult& result) {
  const History& h = result.history;
  nlohmann::ordered_json summary;
  summary["scenario"] = {{"name", simulation.scenario().name},
                         {"file", simulation.scenario().file.string()},
                         {"duration_s", simulation.duration()},
                         {"output_rate_hz", simulation.scenario().output.rate}};
  // Where the run left the model's range or the studied one (app/run/range_checks.hpp).
  summary["warnings"] = range_warnings(simulation, result);
  {
    nlohmann::ordered_json& model = summary["bridge_model"] = nlohmann::ordered_json::object();
    const ReducedBridge* reduced = simulation.system().reduced();
    model["reduction"] = reduced ? "modal" : "none";
    model["unknowns"] = simulation.system().bridge().unknowns();  // of the finite-element bridge
    model["spans"] = simulation.scenario().bridge.spans.size();
    model["spans_modelled"] = simulation.system().bridge().span_count();
    model["spans_reported"] = simulation.reported_spans();
    if (reduced) {
      model["modes_up_to_hz"] = simulation.scenario().reduction->modes_up_to;
      model["coordinates"] = reduced->unknowns();
      model["modes"] = reduced->kept_modes();
      model["correction_vectors"] = reduced->correction_vectors();
      model["highest_mode_hz"] = reduced->frequencies()[static_cast<std::size_t>(reduced->kept_modes() - 1)];
    }
  }
  nlohmann::ordered_json& bridge = summary["bridge"] = nlohmann::ordered_json::object();
  std::vector<std::string> probes;
  for (int i = 1; i <= simulation.reported_spans(); ++i) probes.push_back(fmt::format("span{}.mid", i));
  for (const ObservationPoint& point : simulation.scenario().output.points) probes.push_back(point.name);
  for (const SupportObservationPoint& point : simulation.scenario().output.support_points) probes.push_back(point.name);
  for (const std::string& probe : probes)
    bridge[probe] = {{"uz_max", h.max_abs(probe + ".uz")}, {"uy_max", h.max_abs(probe + ".uy")},
                     {"az_max", h.max_abs(probe + ".az")}, {"ay_max", h.max_abs(probe + ".ay")}};
  nlohmann::ordered_json& vehicles = summary["vehicles"] = nlohmann::ordered_json::object();
  for (const VehicleBody& body : simulation.system().vehicle().bodies) {
    vehicles[body.name] = {{"az_max", h.max_abs(body.name + ".az")}, {"ay_max", h.max_abs(body.name + ".ay")},
                           {"uz_max", h.max_abs(body.name + ".uz")}, {"uy_max", h.max_abs(body.name + ".uy")},
                           {"roll_max", h.max_abs(body.name + ".roll")}};
    for (const VehicleBody::Point& point : body.points) {
      const std::string name = body.name + "." + point.name;
      vehicles[name] = {{"az_max", h.max_abs(name + ".az")}, {"ay_max", h.max_abs(name + ".ay")}};
    }
  }
  if (!result.tyres.columns.empty()) {
    nlohmann::ordered_json& tyres = summary["tyres"] = nlohmann::ordered_json::object();
    for (std::size_t j = 1; j < result.tyres.columns.size(); ++j) {
      double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
      for (const auto& row : result.tyres.rows) lowest = std::min(lowest, row[j]), highest = std::max(highest, row[j]);
      tyres[result.tyres.columns[j]] = {{"min_N", lowest}, {"max_N", highest}};
    }
  }
  if (const BridgeForces* forces = simulation.bridge_forces()) {
    nlohmann::ordered_json& group = summary["bridge_forces"] = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < forces->columns().size(); ++k) {
      const std::size_t j = h.column(forces->columns()[k]);
      double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
      for (const auto& row : h.rows) lowest = std::min(lowest, row[j]), highest = std::max(highest, row[j]);
      group[forces->columns()[k]] = {{"min", lowest}, {"max", highest}, {"self_weight", forces->self_weight()[k]}};
    }
  }
  if (simulation.scenario().vehicle.motion_given) {
    // The train's motion, and what a speed change puts on the bearings (docs/output.md).
    const MotionLaw& motion = simulation.system().vehicle().motion;
    const double end = simulation.duration();
    nlohmann::ordered_json& group = summary["motion"] = nlohmann::ordered_json::object();
    group["law"] = motion.description();
    group["start_station_m"] = motion.start_station();
    group["end_station_m"] = motion.station(end);
    group["end_speed_m_per_s"] = motion.speed(end);
    group["max_abs_acceleration_m_per_s2"] = motion.max_abs_acceleration();
    if (motion.max_speed() > 0.0 && motion.knots().back().v == 0.0 && motion.knots().back().t <= end)
      group["stop_time_s"] = motion.knots().back().t;
    if (const BridgeForces* forces = simulation.bridge_forces()) {
      nlohmann::ordered_json& peaks = group["peak_longitudinal_reaction_N"] = nlohmann::ordered_json::object();
      for (const std::string& column : forces->columns())
        if (column.ends_with(".fx")) peaks[column] = h.max_abs(column);
    }
  }
  {
    std::vector<std::string> bodies;
    for (const VehicleBody& body : simulation.system().vehicle().bodies) bodies.push_back(body.name);
    summary["comfort"] = comfort_summary(h, bodies, simulation.scenario().output.rate);
  }
  const SolverCounters& c = result.counters;
  summary["solver"] = {{"name", result.solver_name},
                       {"wall_s", c.wall_s},
                       {"steps", c.steps},
                       {"residual_evaluations", c.residual_evaluations},
                       {"jacobian_evaluations", c.jacobian_evaluations},
                       {"factorizations", c.factorizations},
                       {"symbolic_analyses", c.symbolic_analyses},
                       {"linear_solves", c.linear_solves},
                       {"jacobian_reuses", c.jacobian_reuses},
                       {"nonlinear_iterations", c.nonlinear_iterations},
                       {"failures", c.failures},
                       {"mode_switches", c.mode_switches}};
  if (c.sensitivity_residuals > 0) summary["solver"]["sensitivity_residuals"] = c.sensitivity_residuals;
  {
    // Each column's unit, as the simulation defined it: the same names as the files' headers.
    const auto units_of = [](const History& file) {
      nlohmann::ordered_json units = nlohmann::ordered_json::object();
      for (std::size_t j = 0; j < file.columns.size(); ++j) units[file.columns[j]] = file.units.at(j);
      return units;
    };
    const OutputSpec& output = simulation.scenario().output;
    nlohmann::ordered_json& columns = summary["column_units"] = nlohmann::ordered_json::object();
    // With output.format = "hdf5" a table is a group of results.h5: "results.h5/history".
    const bool hdf5 = output.format == OutputFormat::hdf5;
    if (output.history == HistoryFile::csv) columns[hdf5 ? "results.h5/history" : "history.csv"] = units_of(h);
    if (!result.tyres.columns.empty() && output.tyres)
      columns[hdf5 ? "results.h5/tyres" : "tyres.csv"] = units_of(result.tyres);
    if (!result.sensitivities.columns.empty())
      columns[hdf5 ? "results.h5/sensitivities" : "sensitivities.csv"] = units_of(result.sensitivities);
  }
  summary["units"] = {{"uz_max", "m"}, {"uy_max", "m"}, {"az_max", "m/s^2"}, {"ay_max", "m/s^2"}, {"wall_s", "s"},
                      {"sperling_vertical", "-"}, {"sperling_lateral", "-"}, {"aw_vertical", "m/s^2"},
                      {"aw_lateral", "m/s^2"}, {"window_s", "s"}, {"roll_max", "rad"}, {"modes_up_to_hz", "Hz"},
                      {"highest_mode_hz", "Hz"}, {"bridge_forces", "N (fx, fy, fz, N, Vy, Vz), N*m (mx, my, mz, T, My, Mz)"}};
  return summary;
}

nlohmann::ordered_json amplification_summary(const Simulation& simulation, const RunResult& run, const RunResult& crawl) {
  std::vector<std::pair<std::string, double>> effects;  // column, its value under the weight alone
  for (int i = 1; i <= simulation.reported_spans(); ++i) effects.push_back({fmt::format("span{}.mid.uz", i), 0.0});
  if (const BridgeForces* forces = simulation.bridge_forces())
    for (std::size_t k = 0; k < forces->columns().size(); ++k)
      if (const std::string& c = forces->columns()[k];
          (c.starts_with("pier") && (c.ends_with(".mx") || c.ends_with(".my"))) ||
          (c.starts_with("span") && c.ends_with(".mid.My")))
        effects.push_back({c, forces->self_weight()[k]});
  const auto peak = [](const History& h, const std::string& column, double base) {
    const std::size_t j = h.column(column);
    double largest = 0.0;
    for (const auto& row : h.rows) largest = std::max(largest, std::abs(row[j] - base));
    return largest;
  };
  nlohmann::ordered_json result = nlohmann::ordered_json::object();
  for (const auto& [column, base] : effects) {
    const double dynamic = peak(run.history, column, base), quasi_static = peak(crawl.history, column, base);
    result[column] = {{"run", dynamic}, {"crawl", quasi_static},
                      {"factor", quasi_static > 0.0 ? nlohmann::ordered_json(dynamic / quasi_static) : nullptr}};
  }
  return result;
}

namespace {

/// results.h5 (output.format = "hdf5") with the tables that the CSV files would hold, through
/// a temporary file renamed into place; no file when there is no table (an earlier run's removed).
void write_hdf5_file(const std::filesystem::path& dir, const RunResult& result, const nlohmann::ordered_json& summary,
                     const OutputSpec& output) {
  const std::filesystem::path path = dir / "results.h5";
#if MONOVBI_HDF5
  const std::filesystem::path temporary = path.string() + ".partial";
  std::vector<Hdf5Table> tables;
  // The values keep the significant digits the CSV files print (10 and 8, below): the same
  // information, whose zeroed low mantissa bits compress away.
  if (output.history == HistoryFile::csv) tables.push_back({"history", &result.history, 10});
  if (!result.tyres.columns.empty() && output.tyres) tables.push_back({"tyres", &result.tyres, 8});
  if (!result.sensitivities.columns.empty()) tables.push_back({"sensitivities", &result.sensitivities, 10});
  if (tables.empty()) {
    remove_output_file(path);  // an earlier run's
    return;
  }
  nlohmann::ordered_json provenance = summary.contains("provenance") ? summary["provenance"] : nlohmann::ordered_json();
  if (!provenance.is_object())
    provenance = {{"program", "monovbi"}, {"version", program_version()}, {"commit", source_commit()}};
  try {
    write_hdf5_results(temporary, tables, provenance);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw OutputError(e.what());  // names the file and the HDF5 call that failed
  }
  std::error_code renamed;
  std::filesystem::rename(temporary, path, renamed);
  if (renamed) throw OutputError(fmt::format("cannot write {}: {}", path.string(), renamed.message()));
#else
  (void)result, (void)summary, (void)output;
  throw std::runtime_error(fmt::format("cannot write {}: this build of monovbi has no HDF5 (libhdf5-dev was not found "
                                       "when it was configured)", path.string()));
#endif
}

}  // namespace

void write_results(const std::filesystem::path& dir, const RunResult& result, const nlohmann::ordered_json& summary,
                   const OutputSpec& output) {
  make_output_directory(dir);
  // summary.json goes first and comes back last: a folder without one holds no complete run,
  // whatever of this run's files a full disk let through.
  remove_output_file(dir / "summary.json");
  const auto write_summary = [&] {
    write_atomically(dir / "summary.json", [&](std::ostream& out) { out << summary.dump(2) << '\n'; });
  };
  if (output.format == OutputFormat::hdf5) {
    write_hdf5_file(dir, result, summary, output);
    // An earlier run's CSV files, which this run's results would seem to include.
    remove_output_file(dir / "history.csv");
    remove_output_file(dir / "tyres.csv");
    remove_output_file(dir / "sensitivities.csv");
    write_summary();
    return;
  }
  remove_output_file(dir / "results.h5");  // an earlier run's, in the other format
  if (output.history == HistoryFile::csv)
    write_atomically(dir / "history.csv", [&](std::ostream& out) {
      const History& h = result.history;
      fmt::print(out, "{}\n", fmt::join(h.columns, ","));
      for (const auto& row : h.rows) fmt::print(out, "{:.10g}\n", fmt::join(without_negative_zeros(row), ","));
    });
  else
    remove_output_file(dir / "history.csv");  // an earlier run's
  if (!result.tyres.columns.empty() && output.tyres)
    write_atomically(dir / "tyres.csv", [&](std::ostream& out) {
      fmt::print(out, "{}\n", fmt::join(result.tyres.columns, ","));
      for (const auto& row : result.tyres.rows) fmt::print(out, "{:.8g}\n", fmt::join(without_negative_zeros(row), ","));
    });
  else
    remove_output_file(dir / "tyres.csv");  // an earlier run's, which this one's results would seem to include
  if (!result.sensitivities.columns.empty())
    write_atomically(dir / "sensitivities.csv", [&](std::ostream& out) {
      fmt::print(out, "{}\n", fmt::join(result.sensitivities.columns, ","));
      for (const auto& row : result.sensitivities.rows)
        fmt::print(out, "{:.10g}\n", fmt::join(without_negative_zeros(row), ","));
    });
  else
    remove_output_file(dir / "sensitivities.csv");  // an earlier run's
  write_summary();
}

void print_amplification(std::ostream& out, const nlohmann::ordered_json& amplification) {
  fmt::print(out, "\ndynamic amplification: the train's peak effect in the run over the crawl's\n");
  fmt::print(out, "{:<22}{:>6}{:>14}{:>14}{:>14}\n", "effect", "unit", "run", "crawl", "factor");
  for (const auto& [effect, values] : amplification.items())
    fmt::print(out, "{:<22}{:>6}{:>14.6g}{:>14.6g}{:>14}\n", effect, effect.ends_with(".uz") ? "m" : "N*m",
               values["run"].get<double>(), values["crawl"].get<double>(),
               values["factor"].is_null() ? "-" : fmt::format("{:.5g}", values["factor"].get<double>()));
}

void print_summary(std::ostream& out, const nlohmann::ordered_json& summary) {
  fmt::print(out, "scenario {}  ({:.3f} s simulated, output {} Hz)\n", summary["scenario"]["name"].get<std::string>(),
             summary["scenario"]["duration_s"].get<double>(), summary["scenario"]["output_rate_hz"].get<double>());
  if (const auto& model = summary["bridge_model"]; model["spans_modelled"] != model["spans"])
    fmt::print(out, "bridge modelled: spans 1–{} of {} (the train and the output points reach 1–{}; "
               "bridge.spans_beyond_reach = {} more)\n", model["spans_modelled"].get<int>(), model["spans"].get<int>(),
               model["spans_reported"].get<int>(), model["spans_modelled"].get<int>() - model["spans_reported"].get<int>());
  if (const auto& model = summary["bridge_model"]; model["reduction"] == "modal")
    fmt::print(out, "bridge reduced: {} modes up to {:g} Hz and {} static corrections, {} coordinates for {} unknowns\n",
               model["modes"].get<int>(), model["modes_up_to_hz"].get<double>(), model["correction_vectors"].get<int>(),
               model["coordinates"].get<long>(), model["unknowns"].get<long>());
  fmt::print(out, "\n{:<14}{:>14}{:>14}{:>14}{:>14}\n", "bridge", "uz_max (mm)", "uy_max (mm)", "az_max (m/s2)",
             "ay_max (m/s2)");
  for (const auto& [probe, values] : summary["bridge"].items())
    fmt::print(out, "{:<14}{:>14.4f}{:>14.4f}{:>14.4f}{:>14.4f}\n", probe, 1e3 * values["uz_max"].get<double>(),
               1e3 * values["uy_max"].get<double>(), values["az_max"].get<double>(), values["ay_max"].get<double>());
  if (summary.contains("tyres")) {
    double lowest = std::numeric_limits<double>::infinity();
    std::string which;
    for (const auto& [tyre, values] : summary["tyres"].items())
      if (tyre_force_of(tyre) == TyreForce::radial && values["min_N"].get<double>() < lowest)
        lowest = values["min_N"].get<double>(), which = tyre;
    fmt::print(out, "\nlowest radial tyre force {:.1f} kN ({}); {}\n", lowest / 1e3, which,
               summary["column_units"].contains("tyres.csv")          ? "all tyres in tyres.csv, minima in summary.json"
               : summary["column_units"].contains("results.h5/tyres") ? "all tyres in results.h5, minima in summary.json"
                                                                      : "every tyre's extremes in summary.json");
  }
  if (!summary["vehicles"].empty()) {
    fmt::print(out, "\n{:<14}{:>14}{:>14}{:>14}{:>14}{:>17}\n", "vehicle", "az_max (m/s2)", "ay_max (m/s2)",
               "uz_max (mm)", "uy_max (mm)", "roll_max (mrad)");
    for (const auto& [body, values] : summary["vehicles"].items()) {
      fmt::print(out, "{:<14}{:>14.4f}{:>14.4f}", body, values["az_max"].get<double>(), values["ay_max"].get<double>());
      if (values.contains("uz_max"))  // a body, not one of its points (accelerations only)
        fmt::print(out, "{:>14.4f}{:>14.4f}{:>17.4f}", 1e3 * values["uz_max"].get<double>(),
                   1e3 * values["uy_max"].get<double>(), 1e3 * values["roll_max"].get<double>());
      fmt::print(out, "\n");
    }
  }
  if (summary.contains("comfort")) print_comfort(out, summary["comfort"]);
  if (summary.contains("dynamic_amplification")) print_amplification(out, summary["dynamic_amplification"]);
  const auto& s = summary["solver"];
  fmt::print(out, "\nsolver {}: {:.3f} s wall, {} steps, {} residual evals, {} Jacobians, {} factorizations, "
             "{} symbolic, {} iterations, {} failures\n",
             s["name"].get<std::string>(), s["wall_s"].get<double>(), s["steps"].get<long>(),
             s["residual_evaluations"].get<long>(), s["jacobian_evaluations"].get<long>(),
             s["factorizations"].get<long>(), s["symbolic_analyses"].get<long>(),
             s["nonlinear_iterations"].get<long>(), s["failures"].get<long>());
  if (const long switches = s["mode_switches"].get<long>(); switches > 0)
    fmt::print(out, "{} mode switches (unilateral tyres lifting off or landing)\n", switches);
}

}  // namespace monovbi
