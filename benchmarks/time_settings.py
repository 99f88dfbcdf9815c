#!/usr/bin/python3
"""Interleaved timing of several settings of one binary, with their accuracy.

    /usr/bin/python3 benchmarks/time_settings.py --repeats 5 \\
        --setting "full, staggered 1 ms" solver.name=newmark-staggered solver.dt=1e-3 \\
        --setting "modal, ida 1e-3" bridge.reduction=modal solver.name=ida solver.rtol=1e-3 \\
        --reference "full=out/ref-full" --reference "modal=out/ref-modal"

Each repeat runs every setting once, in order (round robin), so that a drift of the
machine's speed shows in all of them. Work is the solve phase (summary.json solver.wall_s)
and the whole process (start to exit); the counters come from the first run. With
--reference LABEL=DIR, a setting whose name starts with LABEL is compared with DIR's
history.csv (a tight-tolerance run of the same discrete model): the worst relative peak
error of the four accelerations of the train study (mid-span span 2 and car 2 body, vertical
and lateral) while the train is on the bridge (t ≤ --t-exit). Prints a Markdown table.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compare_binaries import parse_settings  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
COUNTERS = ["steps", "jacobian_evaluations", "factorizations", "residual_evaluations"]
QUANTITIES = ["span2.mid.az", "span2.mid.ay", "car2.az", "car2.ay"]


def history(folder):
    with open(Path(folder) / "history.csv") as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(Path(folder) / "history.csv", delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def worst_peak_error(run, reference, t_exit):
    on, on_ref = run["t"] <= t_exit, reference["t"] <= t_exit
    return max(abs(np.max(np.abs(run[q][on])) / np.max(np.abs(reference[q][on_ref])) - 1.0) for q in QUANTITIES)


def main():
    settings, rest = parse_settings(sys.argv[1:])
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default=str(ROOT / "build" / "monovbi"))
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "jiaoxin.toml"))
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--reference", action="append", default=[], help="LABEL=DIR")
    parser.add_argument("--t-exit", type=float, default=8.4096, help="s: the last tyre leaves the bridge")
    args = parser.parse_args(rest)
    if not settings:
        sys.exit("give at least one --setting NAME KEY=VALUE ...")
    references = {label: history(folder) for label, folder in (r.split("=", 1) for r in args.reference)}
    walls = {s["name"]: [] for s in settings}
    process = {s["name"]: [] for s in settings}
    first = {}
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(args.repeats):
            for i, s in enumerate(settings):
                out = Path(tmp) / f"{i}-{rep}"
                command = [args.binary, "run", args.scenario, "--quiet", "--out", str(out)]
                for kv in s["sets"]:
                    command += ["--set", kv]
                start = time.perf_counter()
                done = subprocess.run(command, capture_output=True, text=True)
                process[s["name"]].append(time.perf_counter() - start)
                if done.returncode != 0:
                    sys.exit(f"{' '.join(command)}: exit {done.returncode}: {done.stderr.strip()}")
                summary = json.loads((out / "summary.json").read_text())
                walls[s["name"]].append(summary["solver"]["wall_s"])
                if rep == 0:
                    error = next((worst_peak_error(history(out), ref, args.t_exit)
                                  for label, ref in references.items() if s["name"].startswith(label)), None)
                    first[s["name"]] = (summary, error)
            print(f"repeat {rep + 1}/{args.repeats} done", file=sys.stderr)
    load_after = os.getloadavg()[0]
    print(f"1-minute load {load_before:.2f} before, {load_after:.2f} after; medians of {args.repeats}, "
          f"runs interleaved\n")
    print("| setting | solve wall s | process s | worst peak error | " + " | ".join(COUNTERS) + " |")
    print("|---|---:|---:|---:|" + "---:|" * len(COUNTERS))
    for s in settings:
        summary, error = first[s["name"]]
        err = "–" if error is None else f"{100 * error:.3f} %"
        print(f"| {s['name']} | {statistics.median(walls[s['name']]):.3f} | "
              f"{statistics.median(process[s['name']]):.3f} | {err} | " +
              " | ".join(str(summary["solver"][c]) for c in COUNTERS) + " |")


if __name__ == "__main__":
    main()
