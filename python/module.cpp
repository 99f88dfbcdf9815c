// _monovbi: the compiled half of the Python module monovbi (docs/python.md). It calls the
// code behind the `monovbi` command (app/): the same loaders, runs, summaries and sweeps,
// with the results handed over in memory. The pure-Python package monovbi/ wraps it.

#include <array>
#include <cmath>
#include <optional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "analysis/comfort.hpp"
#include "analysis/filter.hpp"
#include "analysis/signal.hpp"
#include "app/calibrate/calibrate.hpp"
#include "app/run/sensitivities.hpp"
#include "app/validate/error_estimate.hpp"
#include "app/validate/validate.hpp"
#include "app/output/output.hpp"
#include "app/output/provenance.hpp"
#include "app/run/range_checks.hpp"
#include "app/scenario/scenario.hpp"
#include "app/scenario/scenario_table.hpp"
#include "app/run/simulation.hpp"
#include "app/run/studies.hpp"
#include "app/sweep/sweep.hpp"
#include "app/sweep/sweep_processes.hpp"

namespace py = pybind11;
using namespace monovbi;

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

DoubleArray to_array(const std::vector<double>& values) {
  DoubleArray array(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

std::vector<double> to_vector(const DoubleArray& array) {
  if (array.ndim() != 1) throw py::value_error("expected a 1-D array");
  return {array.data(), array.data() + array.size()};
}

// ---- Python values → TOML (a scenario given as a dict) --------------------------------

toml::table to_table(const py::dict& dict, const std::string& where);
toml::array to_toml_array(const py::handle& sequence, const std::string& key);

/// Passes one Python value, as the TOML node it stands for, to `put`; `key` names it in a
/// TypeError.
template <class Put>
void with_node(const py::handle& value, const std::string& key, Put&& put) {
  if (py::isinstance<py::bool_>(value)) return put(value.cast<bool>());
  if (py::isinstance<py::int_>(value)) return put(value.cast<std::int64_t>());
  if (py::isinstance<py::float_>(value)) return put(value.cast<double>());
  if (py::isinstance<py::str>(value)) return put(value.cast<std::string>());
  if (py::hasattr(value, "__fspath__")) return put(py::str(value.attr("__fspath__")()).cast<std::string>());  // a Path
  if (py::isinstance<py::dict>(value)) return put(to_table(value.cast<py::dict>(), key));
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) return put(to_toml_array(value, key));
  if (py::hasattr(value, "__index__")) return put(value.attr("__index__")().cast<std::int64_t>());  // numpy integers
  if (py::hasattr(value, "__float__")) return put(value.attr("__float__")().cast<double>());        // numpy floats
  throw py::type_error(fmt::format("{}: a {} has no TOML form (expected bool, int, float, str, list or dict)", key,
                                   py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
}

toml::array to_toml_array(const py::handle& sequence, const std::string& key) {
  toml::array array;
  for (const py::handle item : sequence)
    with_node(item, key + "[]", [&](auto&& node) { array.push_back(std::forward<decltype(node)>(node)); });
  return array;
}

toml::table to_table(const py::dict& dict, const std::string& where) {
  toml::table table;
  for (const auto& [key, value] : dict) {
    if (!py::isinstance<py::str>(key)) throw py::type_error(fmt::format("{}: keys must be strings", where));
    const std::string name = key.cast<std::string>();
    with_node(value, where.empty() ? name : where + "." + name,
              [&](auto&& node) { table.insert_or_assign(name, std::forward<decltype(node)>(node)); });
  }
  return table;
}

std::vector<Override> parse_overrides(const std::vector<std::string>& assignments) {
  std::vector<Override> overrides;
  for (const std::string& assignment : assignments) overrides.push_back(parse_override(assignment));
  return overrides;
}

// ---- Results → Python ----------------------------------------------------------------

/// summary.json as Python objects; non-finite numbers become None, as summary.json writes null.
py::object to_python(const nlohmann::ordered_json& json) {
  switch (json.type()) {
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, value] : json.items()) dict[py::str(key)] = to_python(value);
      return dict;
    }
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& value : json) list.append(to_python(value));
      return list;
    }
    case nlohmann::json::value_t::string: return py::str(json.get<std::string>());
    case nlohmann::json::value_t::boolean: return py::bool_(json.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(json.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(json.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      const double x = json.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::none();
    }
    default: return py::none();
  }
}

/// One 1-D array per column, filled straight from the rows (the one copy: rows to columns).
py::dict columns_of(const History& history) {
  py::dict columns;
  const auto n = static_cast<py::ssize_t>(history.rows.size());
  for (std::size_t j = 0; j < history.columns.size(); ++j) {
    py::array_t<double> column(n);
    double* out = column.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) out[i] = history.rows[static_cast<std::size_t>(i)][j];
    columns[py::str(history.columns[j])] = std::move(column);
  }
  return columns;
}

py::dict counters_of(const SolverCounters& c, const std::string& name) {
  py::dict d;
  d["name"] = name, d["wall_s"] = c.wall_s, d["steps"] = c.steps, d["residual_evaluations"] = c.residual_evaluations;
  d["jacobian_evaluations"] = c.jacobian_evaluations, d["factorizations"] = c.factorizations;
  d["symbolic_analyses"] = c.symbolic_analyses, d["linear_solves"] = c.linear_solves;
  d["jacobian_reuses"] = c.jacobian_reuses, d["nonlinear_iterations"] = c.nonlinear_iterations;
  d["failures"] = c.failures, d["mode_switches"] = c.mode_switches;
  return d;
}

/// `monovbi run` without its files: the run, summary.json's content and (runs > 0) the
/// error estimate; `progress` prints what the command prints. `sets` are the overrides as
/// given and `tables` the dict the scenario was read from (None: its file), for the provenance.
py::dict run(const Scenario& scenario, int error_estimate_runs, bool progress, const std::vector<std::string>& sets,
             const std::optional<py::dict>& tables) {
  std::optional<RunResult> result;
  nlohmann::ordered_json summary;
  nlohmann::ordered_json provenance;
  if (tables) {
    std::ostringstream text;
    text << toml::toml_formatter(to_table(*tables, ""));
    provenance = provenance_of_tables(scenario, text.str(), sets);
  } else {
    provenance = provenance_of(scenario, sets);
  }
  {
    py::gil_scoped_release release;  // touches no Python object
    const Simulation simulation(scenario);
    result = simulation.run();
    summary = make_summary(simulation, *result);
    const int runs = error_estimate_runs ? error_estimate_runs : scenario.error_estimate_runs;
    if (runs > 0) summary["error_estimate"] = estimate_errors(simulation, summary, runs, progress ? &std::cerr : nullptr);
    if (progress) {
      print_summary(std::cout, summary);
      print_error_estimate(std::cout, summary);
      std::cout.flush();
      print_warnings(std::cerr, summary["warnings"]);
    }
  }
  summary["provenance"] = std::move(provenance);
  py::dict out;
  out["history"] = columns_of(result->history);
  out["tyres"] = columns_of(result->tyres);
  out["summary"] = to_python(summary);
  out["counters"] = counters_of(result->counters, result->solver_name);
  return out;
}

/// `monovbi run --sensitivities` without its files: run() with `sensitivities` (sensitivities.csv's
/// columns) and summary["sensitivities"]. The scenario must come from a file: its neighbours
/// are built from the file and the overrides.
py::dict run_sensitivities(const std::filesystem::path& file, const std::vector<std::string>& sets,
                           const std::vector<std::string>& keys, bool finite_differences) {
  const std::vector<Override> overrides = parse_overrides(sets);
  RunResult result;
  nlohmann::ordered_json summary;
  {
    py::gil_scoped_release release;
    const Scenario scenario = load_scenario(file, overrides);
    const SensitivityMethod method =
        finite_differences ? SensitivityMethod::finite_differences : SensitivityMethod::forward;
    if (method == SensitivityMethod::forward)
      require_forward_sensitivities(scenario, "sensitivities", "use solver=\"ida\", or finite_differences=True");
    const Simulation simulation(scenario);
    SensitivityStudy study;
    result = run_with_sensitivities(simulation, file, overrides, keys, method, false, study);
    result.sensitivities = std::move(study.table);
    summary = make_summary(simulation, result);
    summary["sensitivities"] = std::move(study.summary);
    summary["provenance"] = provenance_of(scenario, sets);
  }
  py::dict out;
  out["history"] = columns_of(result.history);
  out["tyres"] = columns_of(result.tyres);
  out["sensitivities"] = columns_of(result.sensitivities);
  out["summary"] = to_python(summary);
  out["counters"] = counters_of(result.counters, result.solver_name);
  return out;
}

/// `monovbi calibrate` without its files: calibration.json's content, the fitted values, their
/// standard errors and correlations as arrays, the records before and after, and the
/// calibrated scenario's overrides.
py::dict calibrate_record(const std::filesystem::path& file, const std::vector<std::string>& sets,
                          const std::filesystem::path& measured, const std::vector<std::string>& keys,
                          const std::vector<std::optional<std::pair<double, double>>>& bounds,
                          const std::vector<double>& band, int order, const std::vector<double>& window,
                          const std::string& misfit, bool finite_differences, int max_iterations, bool progress) {
  CalibrationOptions options;
  options.scenario = file;
  options.measured = measured;
  options.overrides = parse_overrides(sets);
  options.keys = keys;
  options.bounds = bounds;
  options.processing = processing_from(band, window, order, "");
  check_processing(options.processing, "calibrate");
  options.misfit = misfit_named(misfit, "misfit");
  options.method = finite_differences ? SensitivityMethod::finite_differences : SensitivityMethod::forward;
  options.max_iterations = max_iterations;
  CalibrationResult result;
  {
    py::gil_scoped_release release;
    result = monovbi::calibrate(options, progress ? &std::cerr : nullptr);
  }
  py::dict out;
  out["summary"] = to_python(calibration_summary(options, result));
  std::vector<double> values, errors;
  for (const FittedParameter& p : result.parameters) values.push_back(p.value), errors.push_back(p.standard_error);
  out["keys"] = keys;
  out["values"] = to_array(values);
  out["standard_errors"] = to_array(errors);
  const auto n = static_cast<py::ssize_t>(result.parameters.size());
  py::array_t<double> correlation({n, n});
  auto c = correlation.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < n; ++j) c(i, j) = result.correlation(i, j);
  out["correlation"] = std::move(correlation);
  py::dict records;
  for (std::size_t k = 0; k < result.channels.size(); ++k) {
    py::dict channel;
    channel["t"] = to_array([&] {
      std::vector<double> t;
      for (std::size_t i = 0; i < result.measured[k].x.size(); ++i) t.push_back(result.measured[k].time(i));
      return t;
    }());
    channel["measured"] = to_array(result.measured[k].x);
    channel["before"] = to_array(result.before[k].x);
    channel["after"] = to_array(result.after[k].x);
    records[py::str(result.channels[k])] = std::move(channel);
  }
  out["records"] = std::move(records);
  std::vector<std::string> overrides;
  for (const Override& o : result.fitted_overrides) overrides.push_back(o.key + "=" + o.value);
  out["calibrated_overrides"] = overrides;
  return out;
}

py::dict modes(const Scenario& scenario, int count, bool vehicle) {
  if (count < 1) throw ScenarioError(fmt::format("count {}: must be at least 1", count));
  py::dict out;
  auto shapes_of = [](const auto& modes, std::size_t rows) {
    py::array_t<double> shapes({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(modes.size())});
    auto s = shapes.template mutable_unchecked<2>();
    for (std::size_t j = 0; j < modes.size(); ++j)
      for (std::size_t i = 0; i < rows; ++i)
        s(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = modes[j].shape[static_cast<Index>(i)];
    return shapes;
  };
  if (vehicle) {
    NamedModes<VehicleMode> found;
    {
      py::gil_scoped_release release;
      found = vehicle_modes_on_rigid_track(scenario);
    }
    found.modes.resize(std::min(found.modes.size(), static_cast<std::size_t>(count)));  // as the command lists
    std::vector<double> frequency, share;
    std::vector<std::string> dominant;
    for (const VehicleMode& m : found.modes)
      frequency.push_back(m.frequency_hz), share.push_back(m.share), dominant.push_back(found.unknown_names[m.dominant]);
    out["frequency_hz"] = to_array(frequency), out["dominant_dof"] = dominant, out["share"] = to_array(share);
    out["unknowns"] = found.unknown_names, out["shapes"] = shapes_of(found.modes, found.unknown_names.size());
    return out;
  }
  NamedModes<Mode> found;
  {
    py::gil_scoped_release release;
    found = bridge_modes(scenario, count);
  }
  std::vector<double> frequency, vertical, lateral, torsional, axial, pier;
  std::vector<std::string> kind;
  for (const Mode& m : found.modes) {
    frequency.push_back(m.frequency_hz), kind.emplace_back(to_string(m.kind));
    vertical.push_back(m.vertical_share), lateral.push_back(m.lateral_share), torsional.push_back(m.torsional_share);
    axial.push_back(m.axial_share), pier.push_back(m.pier_share);
  }
  out["frequency_hz"] = to_array(frequency), out["kind"] = kind, out["vertical_share"] = to_array(vertical);
  out["lateral_share"] = to_array(lateral), out["torsional_share"] = to_array(torsional);
  out["axial_share"] = to_array(axial), out["pier_share"] = to_array(pier);
  out["unknowns"] = found.unknown_names, out["shapes"] = shapes_of(found.modes, found.unknown_names.size());
  return out;
}

py::dict irregularity(const Scenario& scenario, double spacing) {
  std::optional<IrregularitySample> sample;
  {
    py::gil_scoped_release release;
    sample = sample_irregularity(scenario, spacing);
  }
  // psd.csv's rows: the bins from the first above zero.
  auto from_first = [](const std::vector<double>& v) {
    return to_array(v.size() > 1 ? std::vector<double>(v.begin() + 1, v.end()) : std::vector<double>{});
  };
  py::dict psd;
  psd["omega"] = from_first(sample->vertical_psd.omega);
  psd["vertical_welch"] = from_first(sample->vertical_psd.density);
  psd["vertical_target"] = from_first(sample->vertical_target);
  psd["lateral_welch"] = from_first(sample->lateral_psd.density);
  psd["lateral_target"] = from_first(sample->lateral_target);
  py::dict out;
  out["x"] = to_array(sample->x), out["vertical"] = to_array(sample->vertical), out["lateral"] = to_array(sample->lateral);
  out["psd"] = psd, out["length"] = sample->length, out["spacing"] = sample->spacing;
  out["rms_vertical"] = sample->rms_vertical, out["rms_lateral"] = sample->rms_lateral;
  out["target_rms_vertical"] = sample->target_rms_vertical, out["target_rms_lateral"] = sample->target_rms_lateral;
  return out;
}

/// `monovbi sweep`: the exit code (0, or 3 when a case's solver failed).
int sweep(const std::filesystem::path& file, const std::filesystem::path& out, int jobs, bool resume, bool progress) {
  if (jobs < 0) throw ScenarioError(fmt::format("jobs {}: must be at least 1 (0: all cores)", jobs));
  py::gil_scoped_release release;
  const SweepDefinition definition = load_sweep(file);
  const auto processes = join_sweep_processes();
  std::ostringstream quiet;
  return run_sweep(definition, {out, jobs, resume}, *processes, progress ? std::cerr : quiet);
}

analysis::Axis axis_of(const std::string& name) {
  if (name == "vertical") return analysis::Axis::vertical;
  if (name == "lateral") return analysis::Axis::lateral;
  throw py::value_error(fmt::format("axis '{}': expected 'vertical' or 'lateral'", name));
}

analysis::Iso2631Weighting weighting_of(const std::string& name) {
  if (name == "Wk") return analysis::Iso2631Weighting::Wk;
  if (name == "Wd") return analysis::Iso2631Weighting::Wd;
  throw py::value_error(fmt::format("weighting '{}': expected 'Wk' (vertical) or 'Wd' (horizontal)", name));
}

void bind_analysis(py::module_& m) {
  using namespace analysis;
  py::class_<SosFilter>(m, "SosFilter", "A cascade of biquads (second-order sections) at a fixed sampling rate.")
      .def(py::init([](const std::vector<std::array<double, 5>>& sections, double rate) {
             std::vector<Biquad> biquads;
             for (const auto& s : sections) biquads.push_back({s[0], s[1], s[2], s[3], s[4]});
             return SosFilter(std::move(biquads), rate);
           }),
           py::arg("sections"), py::arg("sample_rate_hz"), "sections: (b0, b1, b2, a1, a2) each, a0 = 1")
      .def_property_readonly("sections",
                             [](const SosFilter& f) {
                               std::vector<std::array<double, 5>> s;
                               for (const Biquad& b : f.sections()) s.push_back({b.b0, b.b1, b.b2, b.a1, b.a2});
                               return s;
                             })
      .def_property_readonly("sample_rate_hz", &SosFilter::sample_rate_hz)
      .def("response", &SosFilter::response, py::arg("frequency_hz"), "Complex gain at frequency_hz.")
      .def("apply", [](const SosFilter& f, const DoubleArray& x) { return to_array(f.apply(to_vector(x))); },
           py::arg("x"), "Causal filtering from rest.")
      .def("apply_zero_phase",
           [](const SosFilter& f, const DoubleArray& x) { return to_array(f.apply_zero_phase(to_vector(x))); },
           py::arg("x"), "Zero-phase forward-backward filtering (gain |H|^2), odd-reflection padding.");
  m.def("butterworth_lowpass", &butterworth_lowpass, py::arg("order"), py::arg("cutoff_hz"), py::arg("sample_rate_hz"));
  m.def("butterworth_highpass", &butterworth_highpass, py::arg("order"), py::arg("cutoff_hz"), py::arg("sample_rate_hz"));
  m.def("butterworth_bandpass", &butterworth_bandpass, py::arg("order"), py::arg("low_hz"), py::arg("high_hz"),
        py::arg("sample_rate_hz"));
  m.def("iso2631_filter", [](const std::string& w, double rate) { return iso2631_filter(weighting_of(w), rate); },
        py::arg("weighting"), py::arg("sample_rate_hz"));
  m.def("iso2631_analog_response",
        [](const std::string& w, double f) { return iso2631_analog_response(weighting_of(w), f); },
        py::arg("weighting"), py::arg("frequency_hz"));
  m.def("comfort_weighting", [](const std::string& axis) {
    return comfort_weighting(axis_of(axis)) == Iso2631Weighting::Wk ? "Wk" : "Wd";
  }, py::arg("axis"));
  m.def("weighted_rms",
        [](const DoubleArray& x, double rate, const std::string& w) {
          return weighted_rms(Record{to_vector(x), rate, 0.0}, weighting_of(w));
        },
        py::arg("acceleration"), py::arg("sample_rate_hz"), py::arg("weighting"));
  m.def("sperling_index",
        [](const DoubleArray& x, double rate, const std::string& axis) {
          return sperling_index(Record{to_vector(x), rate, 0.0}, axis_of(axis));
        },
        py::arg("acceleration"), py::arg("sample_rate_hz"), py::arg("axis"));
  m.def("sperling_correction", [](const std::string& axis, double f) { return sperling_correction(axis_of(axis), f); },
        py::arg("axis"), py::arg("frequency_hz"));
  m.def("peak_abs", [](const DoubleArray& x) { return peak_abs(to_vector(x)); }, py::arg("x"));
  m.def("rms", [](const DoubleArray& x) { return analysis::rms(to_vector(x)); }, py::arg("x"));
  m.def("resample",
        [](const DoubleArray& x, double rate, double new_rate, double t0, std::optional<double> start,
           std::optional<double> end) {
          const Record record{to_vector(x), rate, t0};
          const Record r = start || end ? resample(record, new_rate, start.value_or(t0), end.value_or(t0 + record.duration()))
                                        : resample(record, new_rate);
          return py::make_tuple(r.t0, to_array(r.x));
        },
        py::arg("x"), py::arg("sample_rate_hz"), py::arg("new_rate_hz"), py::arg("t0") = 0.0,
        py::arg("start_s") = py::none(), py::arg("end_s") = py::none());
}

}  // namespace

PYBIND11_MODULE(_monovbi, m) {
  m.doc() = "monovbi's compiled core; use the package monovbi";
  // Handles, not objects: the module keeps the types alive, and nothing is released at exit.
  static const py::handle scenario_error = py::exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError).release();
  static const py::handle solver_error = py::exception<SolverError>(m, "SolverError", PyExc_RuntimeError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      PyErr_SetString(scenario_error.ptr(), e.what());
    } catch (const ModeLimitError& e) {  // bad input to the command too (exit 2)
      PyErr_SetString(scenario_error.ptr(), e.what());
    } catch (const SolverError& e) {  // the command's line, and its parts as attributes
      const std::string line = e.report();
      py::object error = py::reinterpret_borrow<py::object>(solver_error)(line);
      error.attr("time") = e.time, error.attr("component") = e.component, error.attr("flag") = e.flag;
      PyErr_SetObject(solver_error.ptr(), error.ptr());
    }
  });

  py::class_<Scenario>(m, "Scenario")
      .def_property_readonly("name", [](const Scenario& s) { return s.name; })
      .def_property_readonly("file", [](const Scenario& s) { return s.file; })
      .def_property_readonly("solver", [](const Scenario& s) { return s.solver.name; })
      .def_property_readonly("output_rate_hz", [](const Scenario& s) { return s.output.rate; })
      .def_property_readonly("spans", [](const Scenario& s) { return s.bridge.spans; })
      .def_property_readonly("speed", [](const Scenario& s) { return s.vehicle.speed; });

  m.def("load_file",
        [](const std::filesystem::path& file, const std::vector<std::string>& sets, bool force) {
          const std::vector<Override> overrides = parse_overrides(sets);
          py::gil_scoped_release release;
          return load_scenario(file, overrides, force);
        },
        py::arg("file"), py::arg("sets"), py::arg("force"));
  m.def("load_table",
        [](const py::dict& dict, const std::filesystem::path& file, const std::vector<std::string>& sets, bool force) {
          return load_scenario(to_table(dict, ""), file, parse_overrides(sets), force);
        },
        py::arg("table"), py::arg("file"), py::arg("sets"), py::arg("force"));
  m.def("run", &run, py::arg("scenario"), py::arg("error_estimate"), py::arg("progress"), py::arg("sets"),
        py::arg("tables"));
  m.def("modes", &modes, py::arg("scenario"), py::arg("count"), py::arg("vehicle"));
  m.def("sensitivities", &run_sensitivities, py::arg("file"), py::arg("sets"), py::arg("keys"),
        py::arg("finite_differences"));
  m.def("calibrate", &calibrate_record, py::arg("file"), py::arg("sets"), py::arg("measured"), py::arg("keys"),
        py::arg("bounds"), py::arg("band"), py::arg("order"), py::arg("window"), py::arg("misfit"),
        py::arg("finite_differences"), py::arg("max_iterations"), py::arg("progress"));
  m.def("irregularity", &irregularity, py::arg("scenario"), py::arg("spacing"));
  m.def("sweep", &sweep, py::arg("file"), py::arg("out"), py::arg("jobs"), py::arg("resume"), py::arg("progress"));
  bind_analysis(m);
}
