"""The plot scripts draw what the command reports: validation.png's count and axis against
`monovbi validate`'s stdout, and quicklook.png's lowest tyre force against `monovbi run`'s."""

import csv
import importlib.util
import re
import sys
import tempfile
from pathlib import Path

from cli_support import ROOT, cli

failures = []


def script(name):
    """scripts/NAME.py as a module; its main() leaves its figure as matplotlib's current one."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def figure_of(module, folder):
    sys.argv = [f"{module.__name__}.py", str(folder)]
    module.main()
    return module.plt.gcf()


with tempfile.TemporaryDirectory() as tmp:
    tmp = Path(tmp)

    # A history check: 2 quantities of 3 comparisons each. stdout and the PNG count the same.
    out = tmp / "validate"
    done = cli("validate", "--history", "validation/history/newmark_dt2ms.csv", "--scenario", "scenarios/yang-yau.toml",
               "--reference-rtol", "1e-6", "--no-plot", "--out", out)
    with open(out / "validation.csv") as f:
        rows = list(csv.DictReader(f))
    axes = figure_of(script("plot_validation"), out).axes[0]
    counted = re.search(r"(\d+) of (\d+)", axes.get_title())
    if not counted or f"{counted[1]} of {counted[2]} comparisons pass" not in done.stdout:
        said = [line for line in done.stdout.splitlines() if " pass" in line]
        failures.append(f"validation.png's title {axes.get_title()!r} is not stdout's count {said}")
    if len(rows) != 6 or counted and int(counted[2]) != len(rows):
        failures.append(f"{len(rows)} rows in validation.csv, title {axes.get_title()!r}")
    if "simulated" in axes.get_xlabel() or "their" not in axes.get_xlabel():
        failures.append(f"a history check's x label: {axes.get_xlabel()!r}")
    for r in rows:  # a relative error against a reference of 0 is undefined: empty, not nan
        if "nan" in r.values() or (float(r["reference"]) == 0) != (r["relative_error"] == ""):
            failures.append(f"validation.csv row {r}")

    # A braking car on the R = 150 m curve: its braking and cornering forces (signed) go below
    # its lowest radial force, which is what the quick look marks.
    out = tmp / "braking"
    done = cli("run", "scenarios/jiaoxin-braking.toml", "--set", "vehicle.cars=2", "--set",
               "vehicle.motion.start_station=-12.0", "--set", "output.duration=0.05", "--set",
               "irregularity.vertical=none", "--set", "irregularity.lateral=none", "--out", out)
    with open(out / "tyres.csv") as f:
        tyres = list(csv.DictReader(f))
    radial = [name for name in tyres[0] if name.count(".") == 3]  # car1.bogie1.running.front_left
    lowest = min((float(row[name]), name) for row in tyres for name in radial)
    expected = f"minimum {1e-3 * lowest[0]:.2f} kN, {lowest[1]}"
    legends = [text.get_text() for ax in figure_of(script("quicklook"), out).axes if ax.get_legend()
               for text in ax.get_legend().get_texts()]
    if expected not in legends:
        failures.append(f"quicklook.png marks {[t for t in legends if t.startswith('minimum')]}, expected {expected!r}")
    if f"({lowest[1]})" not in done.stdout:
        failures.append(f"stdout does not name {lowest[1]}")

for failure in failures:
    print("FAILED:", failure)
sys.exit(1 if failures else 0)
