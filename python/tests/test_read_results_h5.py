"""scripts/read_results_h5.py on a run with output.format = "hdf5": the tables are the CSV files'
(each value within half a unit of the CSV file's last digit and the file's rounding to its
`mantissa_bits`), in their column order, with summary.json's units and the run's provenance.
Skipped (exit 77) without h5py or in a build without HDF5."""

import importlib.util
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

from cli_support import ROOT, cli, cli_run

try:
    import h5py  # noqa: F401
except ImportError:
    print("skipped: no h5py (python3-h5py)")
    sys.exit(77)

spec = importlib.util.spec_from_file_location("read_results_h5", ROOT / "scripts" / "read_results_h5.py")
reader = importlib.util.module_from_spec(spec)
spec.loader.exec_module(reader)

SETS = ["vehicle.cars=1", "output.duration=0.2", "output.bridge_forces=true"]
failures = []

with tempfile.TemporaryDirectory() as out:
    args = ["run", "scenarios/jiaoxin.toml", "--quiet", "--out", out, "--set", "output.format=hdf5"]
    for s in SETS:
        args += ["--set", s]
    done = cli(*args, check=False)
    if done.returncode == 2 and "has no HDF5" in done.stderr:
        print("skipped: this build has no HDF5")
        sys.exit(77)
    if done.returncode != 0:
        sys.exit(f"monovbi {' '.join(args)} failed ({done.returncode}):\n{done.stderr}")
    tables, units, attributes = reader.read_results(out)
    import h5py
    with h5py.File(Path(out) / "results.h5", "r") as f:
        bits = {group: int(f[group].attrs["mantissa_bits"]) for group in f}
    summary = json.loads((Path(out) / "summary.json").read_text())

history, tyres, csv_summary = cli_run("scenarios/jiaoxin.toml", *SETS)
for group, table, digits in (("history", history, 10), ("tyres", tyres, 8)):
    header, rows = table
    if list(tables[group]) != header:
        failures.append(f"{group}: columns {list(tables[group])[:4]}… vs the CSV file's {header[:4]}…")
        continue
    printed = np.array(rows, dtype=float)
    stored = np.column_stack([tables[group][c] for c in header])
    unit = np.where(printed == 0, 0.0, 10.0 ** (np.floor(np.log10(np.abs(np.where(printed == 0, 1, printed)))) - digits + 1))
    bound = 0.5 * unit * (1 + 1e-6) + 2.0 ** -(bits[group] + 1) * np.abs(printed)
    if stored.shape != printed.shape or np.any(np.abs(stored - printed) > bound):
        failures.append(f"{group}: values differ from the CSV file's beyond its {digits} digits")
    if units[group] != summary["column_units"][f"results.h5/{group}"]:
        failures.append(f"{group}: units differ from summary.json's")
    if list(units[group].items()) != list(csv_summary["column_units"][f"{group}.csv"].items()):
        failures.append(f"{group}: units differ from the CSV run's")
provenance = summary["provenance"]
if json.loads(attributes["provenance"]) != provenance:
    failures.append("the provenance attribute is not summary.json's")
for key in ("program", "version", "commit", "scenario_file", "scenario_fnv1a64"):
    if attributes.get(key) != provenance[key]:
        failures.append(f"attribute {key}: {attributes.get(key)!r} vs {provenance[key]!r}")

if failures:
    sys.exit("\n".join(failures))
print("results.h5 read with h5py: the CSV files' tables, units and provenance")
