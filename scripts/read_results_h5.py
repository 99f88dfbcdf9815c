#!/usr/bin/env python3
"""Reads the results.h5 of `monovbi run` with `output.format = "hdf5"` (docs/output.md).

    /usr/bin/python3 scripts/read_results_h5.py out/jiaoxin            # or .../results.h5

prints the file's provenance and, per table (history, tyres), its rows, each column with its
unit and range. As a module:

    from read_results_h5 import read_results
    tables, units, attributes = read_results("out/jiaoxin/results.h5")
    tables["history"]["span1.mid.uz"]     # numpy array, m
    units["history"]["span1.mid.uz"]      # "m"

Needs h5py and numpy (Debian: python3-h5py, python3-numpy; scripts/setup.sh installs them).
"""

import json
import sys
from pathlib import Path

try:
    import h5py
except ImportError:  # pragma: no cover - a message rather than a traceback
    h5py = None


def read_results(path):
    """(tables, units, attributes) of a results.h5 (or of the run folder holding it):
    tables[group][column] the column as a numpy float64 array, in the CSV file's column order;
    units[group][column] its SI unit; attributes the file's provenance (str values, and
    `overrides` a list of str)."""
    if h5py is None:
        sys.exit("read_results_h5.py needs h5py: apt-get install python3-h5py (scripts/setup.sh)")
    path = Path(path)
    if path.is_dir():
        path = path / "results.h5"
    tables, units = {}, {}
    with h5py.File(path, "r") as f:
        attributes = {key: _text(value) for key, value in f.attrs.items()}
        for group_name, group in f.items():
            # The group's `columns` attribute keeps the CSV file's order.
            columns = [_text(c) for c in group.attrs["columns"]]
            tables[group_name] = {c: group[c][()] for c in columns}
            units[group_name] = {c: _text(group[c].attrs["units"]) for c in columns}
    return tables, units, attributes


def _text(value):
    """An attribute's value as str (h5py gives variable-length strings as str, older
    versions and fixed-length strings as bytes), lists of them as lists."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if hasattr(value, "tolist") and not isinstance(value, str):
        return [_text(v) for v in value.tolist()]
    return value


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.split("\n\n")[1])
    tables, units, attributes = read_results(sys.argv[1])
    provenance = json.loads(attributes.get("provenance", "{}"))
    print(f"{attributes.get('program', '?')} {attributes.get('version', '?')} (commit {attributes.get('commit', '?')}), "
          f"scenario {provenance.get('scenario_file', '?')} (FNV-1a {provenance.get('scenario_fnv1a64', '?')})")
    for group, columns in tables.items():
        rows = len(next(iter(columns.values()))) if columns else 0
        print(f"\n{group}: {len(columns)} columns, {rows} rows")
        for name, values in columns.items():
            low, high = (values.min(), values.max()) if len(values) else (float("nan"), float("nan"))
            print(f"  {name:<48} {units[group][name]:<6} {low:>14.6g} {high:>14.6g}")


if __name__ == "__main__":
    main()
