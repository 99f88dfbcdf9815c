#!/usr/bin/python3
"""What would the source paper's measured 1.40 m/s² lateral beam acceleration require of the model?

    /usr/bin/python3 validation/what_140_requires.py [--binary build/monovbi] [--out out/what-140]

The paper reports lateral accelerations of the track beam above 1.40 m/s² at 40-65 km/h on
its R = 150 m test span; the model gives about 0.13 m/s² at 50 km/h (docs/validation.md,
"Which estimates matter"). No record of the paper's is public, so this builds a TARGET record
from the model's own run of scenarios/jiaoxin.toml at 50 km/h (IDA): span 2's mid-span lateral
acceleration scaled so that its peak is 1.40 m/s², the other channels (span 2's vertical, car
1's vertical and lateral) as they are. `monovbi calibrate --misfit rms` then fits the lateral
irregularity's amplitude factor and the bridge's damping ratio (second in the ranking) to the
channels' RMS values: what the two would have to be for the beam to sway that much while the
rest stays as modelled. It prints calibration.json's values and writes the folder given.
"""
import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHANNELS = ["span2.mid.ay", "span2.mid.az", "car1.ay", "car1.az"]
TARGET = 1.40  # m/s², the paper's lateral beam acceleration


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", default=str(ROOT / "build" / "monovbi"))
    parser.add_argument("--out", default=str(ROOT / "out" / "what-140"))
    args = parser.parse_args()
    out = Path(args.out)
    scenario = str(ROOT / "scenarios" / "jiaoxin.toml")
    subprocess.run([args.binary, "run", scenario, "--solver", "ida", "--quiet", "--out", str(out / "model")], check=True)
    with open(out / "model" / "history.csv") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(x) for x in row] for row in rows[1:]]
    peak = max(abs(row[header.index("span2.mid.ay")]) for row in data)
    factor = TARGET / peak
    record = out / "target.csv"
    with open(record, "w") as f:
        f.write("# TARGET RECORD - NOT A MEASUREMENT: monovbi's own run of scenarios/jiaoxin.toml at 50 km/h (IDA)\n")
        f.write(f"# with span2.mid.ay scaled by {factor:.4f} to a peak of {TARGET} m/s^2; the other channels as run.\n")
        f.write("# sampling_rate_hz = 1000\n# t0_s = 0\n# unit = m/s^2\n" + ",".join(CHANNELS) + "\n")
        for row in data:
            values = [row[header.index(c)] * (factor if c == "span2.mid.ay" else 1.0) for c in CHANNELS]
            f.write(",".join(f"{v:.8g}" for v in values) + "\n")
    # (a) Every channel's RMS: the beam sways 8.8 times more while the rest stays as modelled.
    # (b) The beam's lateral history alone: what the beam needs, whatever the car does.
    report = {"model_peak_span2_mid_ay": peak, "scale_to_1.40": factor}
    for name, extra in (("all channels, RMS", ["--misfit", "rms"]),
                        ("the beam's lateral history alone", ["--misfit", "history"])):
        folder = out / ("fit-rms" if "RMS" in name else "fit-beam")
        measured = record
        if "alone" in name:
            measured = out / "target-beam.csv"
            with open(record) as f, open(measured, "w") as g:
                for line in f:
                    g.write(line if line.startswith("#") else line.split(",")[0].strip() + "\n")
        subprocess.run([args.binary, "calibrate", scenario, "--solver", "ida", "--measured", str(measured), *extra,
                        "--fit", "irregularity.lateral_scale,bridge.damping.ratio", "--out", str(folder), "--quiet"],
                       check=True)
        fit = json.loads((folder / "calibration.json").read_text())
        report[name] = {"fitted": {k: {"value": v["value"], "standard_error": v["standard_error"],
                                       "at_bound": v["at_bound"]} for k, v in fit["parameters"].items()},
                        "misfit_before": fit["misfit_before"], "misfit_after": fit["misfit_after"],
                        "correlation": fit["correlation"][0][1], "model_runs": fit["model_runs"]}
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    sys.exit(main())
