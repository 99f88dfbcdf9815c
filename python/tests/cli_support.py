"""What the Python tests share: the CLI they are compared with, and history.csv read as text."""

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(os.environ.get("MONOVBI_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = os.environ.get("MONOVBI", str(ROOT / "build" / "monovbi"))


def cli(*args, check=True):
    """Runs the monovbi command; returns the finished process (stdout and stderr as text)."""
    done = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=ROOT)
    if check and done.returncode != 0:
        sys.exit(f"monovbi {' '.join(map(str, args))} failed ({done.returncode}):\n{done.stderr}")
    return done


def cli_run(scenario, *sets):
    """`monovbi run` into a temporary folder: (history.csv's header and rows as text, tyres.csv's
    or None, summary.json)."""
    with tempfile.TemporaryDirectory() as out:
        args = ["run", scenario, "--out", out, "--quiet"]
        for s in sets:
            args += ["--set", s]
        cli(*args)
        tables = []
        for name in ("history.csv", "tyres.csv"):
            path = Path(out) / name
            if path.exists():
                lines = path.read_text().splitlines()
                tables.append((lines[0].split(","), [line.split(",") for line in lines[1:]]))
            else:
                tables.append(None)
        return tables[0], tables[1], json.loads((Path(out) / "summary.json").read_text())


def same_text(columns, table, spec):
    """Whether the arrays, each value printed as the CLI prints it (printf's `spec`, e.g. %.10g, a
    -0 as 0), are the CSV's text cell for cell; the first difference otherwise."""
    header, rows = table
    if list(columns) != header:
        return f"columns differ: {list(columns)[:5]}… vs {header[:5]}…"
    for j, name in enumerate(header):
        values = columns[name]
        if len(values) != len(rows):
            return f"{name}: {len(values)} rows vs {len(rows)}"
        for i, row in enumerate(rows):
            text = spec % (values[i] + 0.0)  # -0 + 0 = +0
            if text != row[j]:
                return f"{name} row {i}: {text} vs {row[j]}"
    return None


def without_wall_time(summary):
    """The summary without what differs between two equal runs: the wall times."""
    summary = json.loads(json.dumps(summary))
    summary["solver"].pop("wall_s", None)
    for run in summary.get("error_estimate", {}).get("runs", []):
        run.pop("wall_s", None)
    return summary
