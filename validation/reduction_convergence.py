#!/usr/bin/python3
"""Reduced bridge against the finite-element bridge: convergence with the cutoff frequency
and the number of static correction stations, on a scenario (default scenarios/jiaoxin.toml).

    /usr/bin/python3 validation/reduction_convergence.py                  # the table of docs/validation.md
    /usr/bin/python3 validation/reduction_convergence.py --cutoffs 20,60 --points 0,3 --set vehicle.unilateral_tyres=true

Every run is `monovbi run` with the same integrator settings (IDA, rtol --rtol, the
scenario's irregularity and seed), so that the time-integration error is far below the
reduction's. Each case's peaks over the run — mid-span (span 2) vertical and lateral
accelerations, the middle car's body accelerations, mid-span vertical and lateral
deflections — are compared with the full model's: relative error. Prints a Markdown table
and writes CSV to --csv. Folders under --work are reused when they exist with the same
settings (the full reference takes about a minute).
"""
import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
PEAKS = [("span2.mid.az", "mid-span VVA"), ("span2.mid.ay", "mid-span LVA"), ("car2.az", "car-body VVA"),
         ("car2.ay", "car-body LVA"), ("span2.mid.uz", "mid-span VD"), ("span2.mid.uy", "mid-span LD")]


def run(args, name, sets):
    out = Path(args.work) / name
    command = [args.binary, "run", args.scenario, "--quiet", "--out", str(out)]
    for s in sets:
        command += ["--set", s]
    stamp = out / "command.json"
    if (out / "history.csv").exists() and stamp.exists() and json.loads(stamp.read_text()) == command:
        return out
    subprocess.run(command, check=True)
    stamp.write_text(json.dumps(command))
    return out


def peaks(out, columns):
    with open(out / "history.csv") as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(out / "history.csv", delimiter=",", skiprows=1, ndmin=2)
    found = {}
    for column in columns:
        if column in header:
            found[column] = float(np.max(np.abs(data[:, header.index(column)])))
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default=str(ROOT / "build" / "monovbi"))
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "jiaoxin.toml"))
    parser.add_argument("--work", default=str(ROOT / "out" / "reduction_convergence"))
    parser.add_argument("--csv", default=str(ROOT / "validation" / "results" / "reduction_convergence.csv"))
    parser.add_argument("--cutoffs", default="10,20,40,60,100,150", help="bridge.modes_up_to values, Hz")
    parser.add_argument("--points", default="0,1,3,5", help="bridge.correction_points values")
    parser.add_argument("--rtol", type=float, default=1e-8)
    parser.add_argument("--set", action="append", default=[], help="a further --set KEY=VALUE for every run")
    args = parser.parse_args()
    Path(args.work).mkdir(parents=True, exist_ok=True)
    solver = ["solver.name=ida", f"solver.rtol={args.rtol:g}", f"solver.atol={max(1e-6 * args.rtol, 1e-12):g}",
              f"solver.atol_velocity={max(1e-4 * args.rtol, 1e-10):g}"]
    columns = [c for c, _ in PEAKS]
    print(f"full model (IDA rtol {args.rtol:g}) ...", file=sys.stderr, flush=True)
    reference = peaks(run(args, "full", solver + args.set + ["bridge.reduction=none"]), columns)
    columns = [c for c in columns if c in reference]
    rows = []
    for cutoff in [float(x) for x in args.cutoffs.split(",")]:
        for points in [int(x) for x in args.points.split(",")]:
            name = f"modal-{cutoff:g}Hz-{points}"
            print(f"{name} ...", file=sys.stderr, flush=True)
            out = run(args, name, solver + args.set + ["bridge.reduction=modal", f"bridge.modes_up_to={cutoff:g}",
                                                        f"bridge.correction_points={points}"])
            found = peaks(out, columns)
            summary = json.loads((out / "summary.json").read_text())
            row = dict(modes_up_to_hz=cutoff, correction_points=points,
                       coordinates=summary["bridge_model"]["coordinates"],
                       modes=summary["bridge_model"]["modes"], wall_s=summary["solver"]["wall_s"],
                       steps=summary["solver"]["steps"])
            for c in columns:
                row[c] = found[c] / reference[c] - 1.0
            row["worst"] = max(abs(row[c]) for c in columns[:4])
            rows.append(row)
    Path(args.csv).parent.mkdir(parents=True, exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    labels = dict(PEAKS)
    print("| modes up to (Hz) | correction points | coordinates (modes) | " +
          " | ".join(labels[c] for c in columns) + " | worst of the 4 accelerations |")
    print("|---:|---:|---:|" + "---:|" * len(columns) + "---:|")
    for r in rows:
        print(f"| {r['modes_up_to_hz']:g} | {r['correction_points']} | {r['coordinates']} ({r['modes']}) | " +
              " | ".join(f"{100 * r[c]:+.2f} %" for c in columns) + f" | {100 * r['worst']:.2f} % |")
    print("\nfull model peaks: " + ", ".join(f"{labels[c]} {reference[c]:.4g}" for c in columns))


if __name__ == "__main__":
    main()
