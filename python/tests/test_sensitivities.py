"""monovbi.sensitivities() equals `monovbi run --sensitivities` bit for bit (sensitivities.csv
as the CLI prints it, and summary.json's sensitivities), and monovbi.calibrate() returns what
`monovbi calibrate` writes in calibration.json."""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

from cli_support import ROOT, same_text

import monovbi

SETS = ["bridge.elements_per_span=10", "bridge.damping.ratio=0.02", "bridge.section.I_lateral=5.0",
        "output.rate=500.0", 'solver.name="ida"', "solver.rtol=1e-7"]
BINARY = __import__("os").environ["MONOVBI"]

failures = []
with tempfile.TemporaryDirectory() as scratch:
    out = Path(scratch) / "run"
    subprocess.run([BINARY, "run", "scenarios/yang-yau.toml", "--quiet", "--out", str(out),
                    "--sensitivities", "bridge.section.E,vehicle.mass", *sum((["--set", s] for s in SETS), [])],
                   check=True, cwd=ROOT)
    result = monovbi.sensitivities(monovbi.load("scenarios/yang-yau.toml", overrides=SETS),
                                   ["bridge.section.E", "vehicle.mass"])
    lines = (out / "sensitivities.csv").read_text().splitlines()
    problem = same_text(result.sensitivities, (lines[0].split(","), [line.split(",") for line in lines[1:]]), "%.10g")
    if problem:
        failures.append(f"sensitivities.csv: {problem}")
    summary = json.loads((out / "summary.json").read_text())
    if result.summary["sensitivities"] != summary["sensitivities"]:
        failures.append("summary['sensitivities'] differs from summary.json's")

    # A synthetic record of the car's acceleration with the car 5 % heavier; the fit's values
    # are calibration.json's.
    truth = monovbi.run(monovbi.load("scenarios/yang-yau.toml", overrides=SETS + ["vehicle.mass=6037.5"]))
    record = Path(scratch) / "record.csv"
    with open(record, "w") as f:
        f.write("# synthetic\n# sampling_rate_hz = 500\n# t0_s = 0\n# unit = m/s^2\ncar1.az\n")
        f.writelines("%.10g\n" % x for x in truth.history["car1.az"])
    fit = monovbi.calibrate(monovbi.load("scenarios/yang-yau.toml", overrides=SETS), record, ["vehicle.mass"])
    folder = Path(scratch) / "fit"
    subprocess.run([BINARY, "calibrate", "scenarios/yang-yau.toml", "--measured", str(record), "--fit", "vehicle.mass",
                    "--out", str(folder), "--quiet", "--no-plot", *sum((["--set", s] for s in SETS), [])],
                   check=True, cwd=ROOT)
    written = json.loads((folder / "calibration.json").read_text())
    if fit["values"][0] != written["parameters"]["vehicle.mass"]["value"]:
        failures.append(f"calibrate: {fit['values'][0]!r} against calibration.json's "
                        f"{written['parameters']['vehicle.mass']['value']!r}")
    if abs(fit["values"][0] - 6037.5) > 1e-3 * 6037.5:  # a noise-free record: the truth itself
        failures.append(f"calibrate: vehicle.mass {fit['values'][0]} from a record made with 6037.5")
    if "vehicle.mass=" not in " ".join(fit["calibrated_overrides"]):
        failures.append("calibrate: no vehicle.mass among the calibrated overrides")

    try:
        monovbi.sensitivities(monovbi.load("scenarios/yang-yau.toml"), ["vehicle.mass"])
        failures.append("forward sensitivities of the staggered scheme were not refused")
    except monovbi.ScenarioError as error:
        if "has no forward sensitivities" not in str(error):
            failures.append(f"unexpected message: {error}")

if failures:
    sys.exit("FAILED: " + "; ".join(failures))
print("sensitivities and calibrate: the module equals the command")
