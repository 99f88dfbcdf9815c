"""The plot scripts draw what the command reports: quicklook.png's lowest tyre force against
`monovbi run`'s."""

import csv
import importlib.util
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

    # A braking car on the R = 150 m curve: its braking and cornering forces (signed) go below
    # its lowest radial force, which is what the quick look marks.
    out = tmp / "braking"
    done = cli("run", "scenarios/jiaoxin-braking.toml", "--set", "vehicle.cars=1", "--set",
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
