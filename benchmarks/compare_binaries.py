#!/usr/bin/python3
"""Before/after timing of two monovbi binaries on the same settings, runs interleaved.

    /usr/bin/python3 benchmarks/compare_binaries.py --old OLD/monovbi --new build/monovbi \\
        --repeats 5 --setting "ida rtol 1e-3" solver.name=ida solver.rtol=1e-3 solver.atol=1e-9 \\
        solver.atol_velocity=1e-7 --setting "staggered 1 ms" solver.name=newmark-staggered solver.dt=1e-3

Each repeat runs every setting with the old binary and then the new one (round robin), so
that a drift of the machine's speed shows in both. Work is the solve phase (summary.json
solver.wall_s); the counters of each binary's first run are printed beside the medians, and
the peaks of the four accelerations of the train study (mid-span and car 2 body VVA and
LVA) are compared, so that a speed-up that changes the answer shows. Prints a Markdown
table; --json writes every wall.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COUNTERS = ["steps", "jacobian_evaluations", "factorizations", "symbolic_analyses", "linear_solves"]
PEAKS = [("bridge", "span2.mid", "az_max"), ("bridge", "span2.mid", "ay_max"),
         ("vehicles", "car2", "az_max"), ("vehicles", "car2", "ay_max")]


def parse_settings(argv):
    """--setting NAME KEY=VALUE ... groups, in order."""
    settings, current = [], None
    rest = []
    for a in argv:
        if a == "--setting":
            current = {"name": None, "sets": []}
            settings.append(current)
        elif current is not None and current["name"] is None:
            current["name"] = a
        elif current is not None and "=" in a and not a.startswith("--"):
            current["sets"].append(a)
        else:
            current = None
            rest.append(a)
    return settings, rest


def run(binary, scenario, sets, out):
    command = [binary, "run", scenario, "--quiet", "--out", str(out)]
    for s in sets:
        command += ["--set", s]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)}: exit {done.returncode}: {done.stderr.strip()}")
    return json.loads((out / "summary.json").read_text())


def peaks(summary):
    return [summary.get(group, {}).get(name, {}).get(key, float("nan")) for group, name, key in PEAKS]


def main():
    settings, rest = parse_settings(sys.argv[1:])
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--old", required=True)
    parser.add_argument("--new", default=str(ROOT / "build" / "monovbi"))
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "jiaoxin.toml"))
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(rest)
    if not settings:
        sys.exit("give at least one --setting NAME KEY=VALUE ...")
    walls = {(s["name"], b): [] for s in settings for b in ("old", "new")}
    first = {}
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(args.repeats):
            for s in settings:
                for label, binary in (("old", args.old), ("new", args.new)):
                    summary = run(binary, args.scenario, s["sets"], Path(tmp) / f"{label}-{rep}-{len(walls)}")
                    walls[(s["name"], label)].append(summary["solver"]["wall_s"])
                    first.setdefault((s["name"], label), summary)
            print(f"repeat {rep + 1}/{args.repeats} done", file=sys.stderr)
    load_after = os.getloadavg()[0]
    print(f"1-minute load {load_before:.2f} before, {load_after:.2f} after; medians of {args.repeats}\n")
    print("| setting | old wall s | new wall s | old/new | old counters | new counters | largest peak change |")
    print("|---|---:|---:|---:|---|---|---:|")
    for s in settings:
        old, new = (statistics.median(walls[(s["name"], b)]) for b in ("old", "new"))
        counters = [" / ".join(str(first[(s["name"], b)]["solver"].get(c, "–")) for c in COUNTERS) for b in ("old", "new")]
        change = max(abs(a - b) / abs(b) for a, b in zip(peaks(first[(s["name"], "new")]), peaks(first[(s["name"], "old")]))
                     if b == b and b != 0.0)
        print(f"| {s['name']} | {old:.3f} | {new:.3f} | {old / new:.2f} | {counters[0]} | {counters[1]} | {change:.1e} |")
    print(f"\ncounters: {' / '.join(COUNTERS)}")
    if args.json:
        Path(args.json).write_text(json.dumps({f"{k[0]} ({k[1]})": v for k, v in walls.items()}, indent=1))


if __name__ == "__main__":
    main()
