"""monovbi from Python: the engine of the `monovbi` command, results in memory (docs/python.md).

    import monovbi
    scenario = monovbi.load("scenarios/jiaoxin.toml", overrides={"vehicle.speed_kmh": 50})
    result = monovbi.run(scenario)
    result.time, result.history["span1.mid.az"], result.summary["bridge"]["span1.mid"]["az_max"]

Scenarios are read and checked by the command's own loader, runs are the command's runs and
summaries its summary.json; bad input raises ScenarioError with the command's one-line message.
"""

# Imported under private names: the package's namespace is its API alone (as __all__).
import csv as _csv
import json as _json
import math as _math
import os as _os
from pathlib import Path as _Path

from . import _monovbi
from ._monovbi import (ScenarioError, SolverError, SosFilter, butterworth_bandpass, butterworth_highpass,
                       butterworth_lowpass, comfort_weighting, iso2631_analog_response, iso2631_filter, peak_abs,
                       resample, rms, sperling_correction, sperling_index, weighted_rms)

__all__ = [
    "Scenario", "Result", "SweepResult", "ScenarioError", "SolverError", "load", "run", "sensitivities", "calibrate",
    "modes", "irregularity",
    "sweep", "SosFilter", "butterworth_lowpass", "butterworth_highpass", "butterworth_bandpass", "iso2631_filter",
    "iso2631_analog_response", "comfort_weighting", "weighted_rms", "sperling_index", "sperling_correction",
    "peak_abs", "rms", "resample",
]


def _toml(value):
    """A Python value as TOML text, for an override (the command's --set VALUE)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value) if _math.isfinite(value) else ("nan" if _math.isnan(value) else
                                                          ("inf" if value > 0 else "-inf"))
    if isinstance(value, (str, _os.PathLike)):
        return _json.dumps(_os.fspath(value), ensure_ascii=False)  # a TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_json.dumps(str(k))} = {_toml(v)}" for k, v in value.items()) + "}"
    if hasattr(value, "__index__"):
        return str(value.__index__())
    if hasattr(value, "__float__"):
        return _toml(float(value))
    raise TypeError(f"a {type(value).__name__} has no TOML form (expected bool, int, float, str, list or dict)")


def _assignments(overrides):
    """{key: value} (Python values) or ["key=value", …] (the command's --set text) as --set text."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={_toml(value)}" for key, value in overrides.items()]
    if isinstance(overrides, str):
        return [overrides]
    return [str(o) for o in overrides]


class Scenario:
    """A validated scenario; what it was read from, so that run(solver=…) can reread it as
    `monovbi run --solver` does."""

    def __init__(self, source, sets, force, native):
        self._source, self._sets, self._force, self._native = source, sets, force, native

    name = property(lambda self: self._native.name)
    file = property(lambda self: self._native.file)
    solver = property(lambda self: self._native.solver)
    output_rate_hz = property(lambda self: self._native.output_rate_hz)
    spans = property(lambda self: self._native.spans)
    speed = property(lambda self: self._native.speed, doc="m/s")

    def with_overrides(self, overrides):
        """The same source with more overrides (applied after this one's)."""
        return _load(self._source, self._sets + _assignments(overrides), self._force)

    def __repr__(self):
        return f"<monovbi.Scenario {self.name!r} from {str(self.file)!r}>"


def _load(source, sets, force):
    if isinstance(source, dict):
        name = source.get("name", "scenario")
        native = _monovbi.load_table(source, _Path(f"{name}.toml"), sets, force)
    else:
        native = _monovbi.load_file(_Path(source), sets, force)
    return Scenario(source, sets, force, native)


def load(path_or_dict, overrides=None, force=False):
    """Reads, overrides and validates a scenario, as `monovbi run FILE --set …` does.

    path_or_dict: a scenario file (TOML), or its tables as a dict ({"bridge": {"spans": […]}, …};
    relative paths in it are read from the working folder, and errors name "NAME.toml").
    overrides: {"vehicle.speed_kmh": 50, "irregularity.vertical": "none"} (Python values) or
    ["vehicle.speed_kmh=50", …] (the command's --set text). force: allow more than 10^7 history
    rows (run --force). Raises ScenarioError with the command's message."""
    return _load(path_or_dict, _assignments(overrides), force)


class Result:
    """A run: `history` (column → 1-D float64 array, "t" among them; `time` is history["t"]),
    `tyres` (the same for tyres.csv; empty for the validation vehicles), `summary` (summary.json
    as Python objects) and `counters` (the solver's counters, its name among them)."""

    def __init__(self, native):
        self.history = native["history"]
        self.tyres = native["tyres"]
        self.summary = native["summary"]
        self.counters = native["counters"]
        self.time = self.history["t"]

    @property
    def columns(self):
        """history.csv's columns, in order."""
        return list(self.history)

    def to_pandas(self, tyres=False):
        """The history (or the tyre forces) as a pandas DataFrame indexed by t; needs pandas."""
        try:
            import pandas
        except ImportError as error:
            raise ImportError("Result.to_pandas needs pandas (Debian: python3-pandas); "
                              "result.history is a dict of numpy arrays without it") from error
        table = self.tyres if tyres else self.history
        return pandas.DataFrame({k: v for k, v in table.items() if k != "t"}, index=pandas.Index(table["t"], name="t"))

    def __repr__(self):
        return f"<monovbi.Result {len(self.time)} rows × {len(self.history)} columns, solver {self.counters['name']}>"


def run(scenario, solver=None, progress=False, error_estimate=0):
    """Runs a scenario (a Scenario, or what load() takes) as `monovbi run` does, without
    writing files. solver: another integrator (as --solver). progress: print the command's
    summary table (and the error estimate's reruns). error_estimate: 2 or 3 runs in all (as
    --error-estimate; 0: the scenario's solver.error_estimate). The GIL is released while
    it runs. Raises ScenarioError, or SolverError (time, component, flag) when the solver fails."""
    if not isinstance(scenario, Scenario):
        scenario = load(scenario)
    if solver:
        scenario = scenario.with_overrides([f"solver.name={_toml(str(solver))}"])
    if error_estimate not in (0, 2, 3):
        raise ScenarioError(f"error_estimate {error_estimate}: expected 2 or 3 (0: as the scenario)")
    tables = scenario._source if isinstance(scenario._source, dict) else None
    return Result(_monovbi.run(scenario._native, error_estimate, bool(progress), scenario._sets, tables))


def _from_file(scenario, what):
    """The file and overrides of a scenario given by its path or loaded from one."""
    if not isinstance(scenario, Scenario):
        scenario = load(scenario)
    if isinstance(scenario._source, dict):
        raise ScenarioError(f"{what}: the scenario must come from a file (its neighbours are rebuilt from it), not a dict")
    return scenario


def sensitivities(scenario, keys, solver=None, finite_differences=False):
    """A run with the sensitivities of its history and peaks to scenario keys, as `monovbi run
    --sensitivities` (docs/output.md, "Sensitivities"). keys: a list ("bridge.section.E", …) or
    one comma-separated string. solver: another integrator (forward sensitivities need "ida").
    finite_differences: central differences over reruns instead, for any integrator. Returns a
    Result whose `sensitivities` maps "d(COLUMN):d(KEY)" (and "t") to 1-D arrays, in the
    column's unit per the key's; summary["sensitivities"] holds the peaks' derivatives."""
    scenario = _from_file(scenario, "sensitivities")
    sets = list(scenario._sets) + ([f"solver.name={_toml(str(solver))}"] if solver else [])
    if isinstance(keys, str):
        keys = [k for k in keys.split(",") if k]
    native = _monovbi.sensitivities(_Path(scenario._source), sets, [str(k) for k in keys], bool(finite_differences))
    result = Result(native)
    result.sensitivities = native["sensitivities"]
    return result


def calibrate(scenario, measured, fit, solver=None, bounds=None, band=None, order=4, window=None, misfit="history",
              finite_differences=False, max_iterations=30, progress=False):
    """Fits scenario keys to a measured time history, as `monovbi calibrate` (docs/measured.md,
    "Calibration"), without writing files. fit: the keys (list or comma-separated string).
    bounds: {key: (low, high)} in the keys' SI units (default: a tenth to ten times the start).
    band: (low_hz, high_hz); window: (start_s, end_s); misfit: "history" or "rms". Returns a dict:
    keys, values, standard_errors (numpy arrays), correlation (2-D array), summary
    (calibration.json's content), records (per channel: t, measured, before, after, filtered as
    fitted) and calibrated_overrides (["key=value", …] that make the calibrated scenario)."""
    scenario = _from_file(scenario, "calibrate")
    sets = list(scenario._sets) + ([f"solver.name={_toml(str(solver))}"] if solver else [])
    if isinstance(fit, str):
        fit = [k for k in fit.split(",") if k]
    fit = [str(k) for k in fit]
    bounds = dict(bounds or {})
    unknown = [k for k in bounds if k not in fit]
    if unknown:
        raise ScenarioError(f"bounds: {unknown[0]} is not among fit")
    per_key = [tuple(float(x) for x in bounds[k]) if k in bounds else None for k in fit]
    return _monovbi.calibrate(_Path(scenario._source), sets, _Path(measured), fit, per_key,
                              [float(x) for x in (band or [])], int(order), [float(x) for x in (window or [])],
                              str(misfit), bool(finite_differences), int(max_iterations), bool(progress))


def modes(scenario, count=12, vehicle=False):
    """The bridge's lowest `count` modes (undamped), as `monovbi modes`: a dict of arrays
    frequency_hz, vertical_share … pier_share, the list kind, shapes (unknowns × modes,
    mass-normalised) and the unknowns' names. vehicle=True: the vehicle alone on a rigid track
    (frequency_hz, dominant_dof, share, shapes, unknowns), as `monovbi modes --vehicle`."""
    if not isinstance(scenario, Scenario):
        scenario = load(scenario, force=True)
    return _monovbi.modes(scenario._native, int(count), bool(vehicle))


def irregularity(scenario, spacing=0.0):
    """The track irregularity sampled as `monovbi irregularity` does (spacing 0: λ_min/8): a dict
    with x, vertical, lateral (m), psd (omega, vertical_welch, vertical_target, lateral_welch,
    lateral_target: psd.csv's columns), length, spacing and the sample's and target's RMS."""
    if not isinstance(scenario, Scenario):
        scenario = load(scenario, force=True)
    return _monovbi.irregularity(scenario._native, float(spacing))


class SweepResult:
    """A finished sweep: its folder `out`, `exit_code` (0, or 3 when a case's solver failed) and
    `table`, sweep.csv's columns (numbers as floats where every cell is one)."""

    def __init__(self, out, exit_code):
        self.out, self.exit_code = _Path(out), exit_code
        self.table = _read_table(self.out / "sweep.csv")

    def __repr__(self):
        return f"<monovbi.SweepResult {self.out} exit {self.exit_code}>"


def _read_table(path):
    with open(path, newline="") as f:
        rows = list(_csv.reader(f))
    if not rows:
        return {}
    columns = {name: [row[j] if j < len(row) else "" for row in rows[1:]] for j, name in enumerate(rows[0])}
    for name, cells in columns.items():
        try:
            columns[name] = [float(c) for c in cells]
        except ValueError:
            pass
    return columns


def sweep(sweep_file, out, jobs=0, resume=False, progress=False):
    """Runs a sweep file as `monovbi sweep FILE --out OUT` does (it writes OUT/cases/ and
    OUT/sweep.csv; resume continues an interrupted sweep there). jobs: cases at once (0: all
    cores). progress: the command's log on stderr. Raises ScenarioError for bad input."""
    return SweepResult(out, _monovbi.sweep(_Path(sweep_file), _Path(out), int(jobs), bool(resume), bool(progress)))
