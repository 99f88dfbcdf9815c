#!/usr/bin/python3
"""Reduced bridge against the finite-element bridge over a grid of speeds, radii, irregularities
and seeds: which cutoff frequency (bridge.modes_up_to) keeps every peak within 1 %.

    /usr/bin/python3 validation/reduction/cutoff_grid.py --quick --out /tmp/grid/quick
    /usr/bin/python3 validation/reduction/cutoff_grid.py --out /tmp/grid/full --cutoffs 60,80,100,150 --refine 200

Every case runs scenarios/jiaoxin.toml once on the finite-element bridge (bridge.reduction =
"none") and once per cutoff on the reduced bridge (bridge.reduction = "modal", the cutoff,
bridge.correction_points = --points), all with the same integrator and step
(newmark-staggered, dt 5e-4 s by default), so that the difference is the reduction's. From
each run's history.csv it takes the peak |value| of the mid-span accelerations and
displacements of every span and the car-body accelerations of every car, and from
summary.json the solve time (solver.wall_s). Relative error of a peak = (reduced - fe)/fe.

Writes OUT/grid.csv (one row per case x cutoff x column) and OUT/summary.md. Each run has its
own folder OUT/runs/<case>/<model>/ holding peaks.json; a run whose peaks.json was made by the
same command is not rerun, so a later call with more cutoffs (or --refine) reuses the others.
history.csv and tyres.csv are deleted after reading unless --keep-history.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent.parent
SPANS = 3
CARS = 4
COLUMNS = ([f"span{i}.mid.{q}" for i in range(1, SPANS + 1) for q in ("az", "ay")]
           + [f"car{k}.{q}" for k in range(1, CARS + 1) for q in ("az", "ay")]
           + [f"span{i}.mid.{q}" for i in range(1, SPANS + 1) for q in ("uz", "uy")])
KINDS = ["bridge VVA", "bridge LVA", "car VVA", "car LVA", "displacement"]
TOLERANCE = 0.01


def kind(column):
    if column.startswith("span"):
        return {"az": "bridge VVA", "ay": "bridge LVA"}.get(column.rsplit(".", 1)[1], "displacement")
    return {"az": "car VVA", "ay": "car LVA"}[column.rsplit(".", 1)[1]]


def case_id(c):
    return f"v{c['speed_kmh']:g}-R{c['radius_m']:g}-{c['irregularity']}-s{c['seed']}"


def make_case(speed, radius, irregularity, seed):
    return {"speed_kmh": float(speed), "radius_m": float(radius), "irregularity": irregularity, "seed": int(seed)}


def grid(quick):
    """The design. Speeds 30, 50, 65 km/h: full factorial with radius (100, 150, 400, 850 m)
    and irregularity (five spectra), the seed rotating over 1, 2, 3 so that each seed meets
    every level of every other factor; 10 km/h (long crossings): four cases, one per radius,
    irregularity and seed rotating; plus the known hard case (60 km/h, R 100, irregularity-1)
    and the shipped main job (50 km/h, R 150, irregularity-2), each at seeds 1, 2, 3."""
    irregularities = ["irregularity-1", "irregularity-2", "fra-4", "fra-5", "fra-6"]
    radii = [100.0, 150.0, 400.0, 850.0]
    hard = make_case(60, 100, "irregularity-1", 1)
    main = make_case(50, 150, "irregularity-2", 1)
    if quick:
        return [main, hard, make_case(30, 850, "fra-4", 2), make_case(65, 400, "fra-6", 3)]
    cases = []
    for i, speed in enumerate([30.0, 50.0, 65.0]):
        for j, radius in enumerate(radii):
            for k, irr in enumerate(irregularities):
                cases.append(make_case(speed, radius, irr, 1 + (i + j + k) % 3))
    for j, (radius, irr) in enumerate(zip(radii, ["irregularity-1", "irregularity-2", "fra-4", "fra-6"])):
        cases.append(make_case(10, radius, irr, 1 + j % 3))
    for extra in [hard, main] + [make_case(60, 100, "irregularity-1", s) for s in (2, 3)] \
            + [make_case(50, 150, "irregularity-2", s) for s in (2, 3)]:
        if case_id(extra) not in {case_id(c) for c in cases}:
            cases.append(extra)
    return cases


def case_sets(c):
    sets = [f"vehicle.speed_kmh={c['speed_kmh']:g}", f"alignment.radius={c['radius_m']:g}",
            f"irregularity.seed={c['seed']}"]
    if c["irregularity"] != "irregularity-2":      # the shipped file's own setting otherwise
        sets += [f'irregularity.vertical="{c["irregularity"]}"', f'irregularity.lateral="{c["irregularity"]}"']
    return sets


def model_sets(cutoff, points):
    if cutoff is None:
        return ['bridge.reduction="none"']
    return ['bridge.reduction="modal"', f"bridge.modes_up_to={cutoff:g}", f"bridge.correction_points={points}"]


def peaks_of(history, columns):
    with open(history) as f:
        header = f.readline().strip().split(",")
    missing = [c for c in columns if c not in header]
    if missing:
        raise RuntimeError(f"{history}: no columns {missing}")
    use = [header.index(c) for c in columns]
    data = np.loadtxt(history, delimiter=",", skiprows=1, usecols=use, ndmin=2)
    peak = np.max(np.abs(data), axis=0)
    return {c: float(p) for c, p in zip(columns, peak)}


def run_one(args, c, cutoff):
    """One run (cutoff None: the finite-element bridge); returns its peaks.json content."""
    name = "fe" if cutoff is None else f"modal-{cutoff:g}Hz-p{args.points}"
    out = Path(args.out) / "runs" / case_id(c) / name
    solver = [f'solver.name="{args.solver}"', f"solver.dt={args.dt:g}"]
    command = [args.monovbi, "run", args.scenario, "--quiet", "--out", str(out)]
    for s in case_sets(c) + model_sets(cutoff, args.points) + solver + args.set:
        command += ["--set", s]
    stamp = out / "peaks.json"
    if stamp.exists():
        saved = json.loads(stamp.read_text())
        if saved.get("command") == command:
            return saved
    out.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(command)}: exit {done.returncode}\n{done.stdout}{done.stderr}")
    elapsed = time.monotonic() - start
    summary = json.loads((out / "summary.json").read_text())
    result = {"command": command, "peaks": peaks_of(out / "history.csv", COLUMNS),
              "wall_s": summary["solver"]["wall_s"], "process_s": elapsed,
              "duration_s": summary["scenario"]["duration_s"], "bridge_model": summary["bridge_model"]}
    if not args.keep_history:
        for f in ("history.csv", "tyres.csv"):
            (out / f).unlink(missing_ok=True)
    stamp.write_text(json.dumps(result, indent=1))
    print(f"  {case_id(c)} {name}: {elapsed:.1f} s", file=sys.stderr, flush=True)
    return result


def run_all(args, jobs):
    """jobs: list of (case, cutoff); returns {(case id, cutoff): result}, at most args.jobs at once."""
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {(case_id(c), cutoff): pool.submit(run_one, args, c, cutoff) for c, cutoff in jobs}
        return {key: f.result() for key, f in futures.items()}


def fmt(x, digits=4):
    return f"{100 * x:+.{digits}f} %"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--monovbi", default=str(ROOT / "build" / "monovbi"))
    parser.add_argument("--scenario", default="scenarios/jiaoxin.toml")
    parser.add_argument("--out", default=str(ROOT / "out" / "cutoff_grid"))
    parser.add_argument("--cutoffs", default="60,80,100,150", help="bridge.modes_up_to values, Hz")
    parser.add_argument("--refine", default="", help="further cutoffs, Hz, run only on the cases that still "
                        "fail 1 %% at the last of --cutoffs (one after the other, until a case passes)")
    parser.add_argument("--points", type=int, default=1, help="bridge.correction_points (the shipped 1)")
    parser.add_argument("--solver", default="newmark-staggered")
    parser.add_argument("--dt", type=float, default=5e-4)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="a 4-case subset (smoke test)")
    parser.add_argument("--cases", default="", help="only these case ids (comma-separated)")
    parser.add_argument("--keep-history", action="store_true", help="keep history.csv and tyres.csv")
    parser.add_argument("--set", action="append", default=[], help="a further --set KEY=VALUE for every run")
    args = parser.parse_args()
    args.monovbi = str(Path(args.monovbi).resolve()) if os.sep in args.monovbi else args.monovbi
    args.out = str(Path(args.out).resolve())
    Path(args.out).mkdir(parents=True, exist_ok=True)
    cutoffs = [float(x) for x in args.cutoffs.split(",") if x]
    refine = [float(x) for x in args.refine.split(",") if x]
    cases = grid(args.quick)
    if args.cases:
        wanted = set(args.cases.split(","))
        cases = [c for c in cases if case_id(c) in wanted]
    print(f"{len(cases)} cases x (fe + {len(cutoffs)} cutoffs)", file=sys.stderr, flush=True)
    t0 = time.monotonic()
    results = run_all(args, [(c, None) for c in cases] + [(c, f) for c in cases for f in cutoffs])

    def worst(c, cutoff):
        fe, red = results[(case_id(c), None)]["peaks"], results[(case_id(c), cutoff)]["peaks"]
        return max(abs(red[k] - fe[k]) / fe[k] for k in COLUMNS)

    pending = [c for c in cases if cutoffs and worst(c, cutoffs[-1]) > TOLERANCE]
    for f in refine:
        if not pending:
            break
        results.update(run_all(args, [(c, f) for c in pending]))
        pending = [c for c in pending if worst(c, f) > TOLERANCE]
    wall = time.monotonic() - t0

    rows = []
    for c in cases:
        fe = results[(case_id(c), None)]
        for cutoff in cutoffs + refine:
            red = results.get((case_id(c), cutoff))
            if red is None:
                continue
            for col in COLUMNS:
                f, r = fe["peaks"][col], red["peaks"][col]
                rows.append({"case": case_id(c), **c, "cutoff_hz": cutoff, "column": col, "kind": kind(col),
                             "fe_peak": f, "reduced_peak": r, "rel_error": (r - f) / f,
                             "reduced_wall_s": red["wall_s"], "fe_wall_s": fe["wall_s"],
                             "modes": red["bridge_model"].get("modes"),
                             "coordinates": red["bridge_model"].get("coordinates"),
                             "correction_vectors": red["bridge_model"].get("correction_vectors"),
                             "highest_mode_hz": red["bridge_model"].get("highest_mode_hz")})
    fields = ["case", "speed_kmh", "radius_m", "irregularity", "seed", "cutoff_hz", "column", "kind", "fe_peak",
              "reduced_peak", "rel_error", "reduced_wall_s", "fe_wall_s", "modes", "coordinates",
              "correction_vectors", "highest_mode_hz"]
    with open(Path(args.out) / "grid.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.9g}" if isinstance(r[k], float) else r[k]) for k in fields})
    process = sum(r["process_s"] for r in results.values())
    write_summary(args, cases, cutoffs + refine, rows, wall, process)
    print(f"wrote {Path(args.out) / 'grid.csv'} and summary.md ({wall:.0f} s)", file=sys.stderr)


def stays_within(worst, cutoffs, tol=TOLERANCE):
    """The lowest cutoff from which every higher one in the list is within tol too (None: none)."""
    have = [f for f in cutoffs if f in worst]
    for i, f in enumerate(have):
        if all(worst[g] <= tol for g in have[i:]):
            return f
    return None


def write_summary(args, cases, cutoffs, rows, wall, process):
    top = max(cutoffs)
    peak = {(r["case"], r["cutoff_hz"], r["column"]): r for r in rows}
    lines = [f"# Reduced against finite-element bridge: {len(cases)} cases",
             "",
             f"scenarios/jiaoxin.toml, {args.solver} dt = {args.dt:g} s on both models, correction_points = "
             f"{args.points}{''.join(' --set ' + s for s in args.set)}; relative error of each peak |value| = "
             "(reduced - fe)/fe over the columns span1-3.mid.az/ay/uz/uy and car1-4.az/ay. This call's wall time "
             f"{wall:.0f} s on {args.jobs} jobs (runs reused from an earlier call not counted); the runs' own "
             f"process times add up to {process:.0f} s. Wall ratio: summary.json solver.wall_s, reduced/fe, "
             "median over the cases.", "",
             "## Worst |rel_error| per cutoff", "",
             "| cutoff Hz | cases | worst | case | column | cases within 1 % | " + " | ".join(KINDS)
             + " | median wall ratio reduced/fe |",
             "|---" * (6 + len(KINDS) + 1) + "|"]
    for cutoff in cutoffs:
        sel = [r for r in rows if r["cutoff_hz"] == cutoff]
        if not sel:
            continue
        w = max(sel, key=lambda r: abs(r["rel_error"]))
        ids = sorted({r["case"] for r in sel})
        ok = sum(1 for i in ids if max(abs(r["rel_error"]) for r in sel if r["case"] == i) <= TOLERANCE)
        per_kind = []
        for k in KINDS:
            ks = [r for r in sel if r["kind"] == k]
            kw = max(ks, key=lambda r: abs(r["rel_error"]))
            per_kind.append(f"{fmt(kw['rel_error'])} ({kw['case']} {kw['column']})")
        ratios = {r["case"]: r["reduced_wall_s"] / r["fe_wall_s"] for r in sel}
        lines.append(f"| {cutoff:g} | {len(ids)} | {fmt(w['rel_error'])} | {w['case']} | {w['column']} | "
                     f"{ok}/{len(ids)} | " + " | ".join(per_kind) + f" | {np.median(list(ratios.values())):.3f} |")
    lines += ["", f"## Truncation alone: (reduced at the cutoff - reduced at {top:g} Hz)/fe", "",
              f"The highest cutoff of the list ({top:g} Hz) as the reference: where it keeps every mode of the "
              "model (summary.json coordinates = the free unknowns, correction vectors dropped as already in "
              "the basis), its difference from the finite-element run is the smooth contact kinematics' alone "
              "(docs/theory.md, Reduced bridge), and this table is the cutoff's share.", "",
              "| cutoff Hz | worst | case | column | " + " | ".join(KINDS) + " |", "|---" * (4 + len(KINDS)) + "|"]
    for cutoff in cutoffs:
        if cutoff == top:
            continue
        sel = [(abs(r["reduced_peak"] - peak[(r["case"], top, r["column"])]["reduced_peak"]) / r["fe_peak"], r)
               for r in rows if r["cutoff_hz"] == cutoff and (r["case"], top, r["column"]) in peak]
        if not sel:
            continue
        e, w = max(sel, key=lambda x: x[0])
        per_kind = []
        for k in KINDS:
            ke, kr = max(((x, r) for x, r in sel if r["kind"] == k), key=lambda x: x[0])
            per_kind.append(f"{100 * ke:.4f} % ({kr['case']} {kr['column']})")
        lines.append(f"| {cutoff:g} | {100 * e:.4f} % | {w['case']} | {w['column']} | " + " | ".join(per_kind) + " |")
    lines += ["", "## Lowest cutoff with every column within 1 % (per case)", "",
              "first: the lowest cutoff of the list within 1 %; stays: the lowest from which every higher one is "
              "within 1 % too.", "",
              "| case | speed km/h | R m | irregularity | seed | v/1 m Hz | first | stays | worst at each cutoff |",
              "|---|---|---|---|---|---|---|---|---|"]
    for c in cases:
        cid = case_id(c)
        worst = {}
        for cutoff in cutoffs:
            sel = [r for r in rows if r["case"] == cid and r["cutoff_hz"] == cutoff]
            if sel:
                worst[cutoff] = max(abs(r["rel_error"]) for r in sel)
        first = next((f for f in cutoffs if f in worst and worst[f] <= TOLERANCE), None)
        stays = stays_within(worst, cutoffs)
        name = lambda f: f"> {max(worst):g}" if f is None else f"{f:g}"
        lines.append(f"| {cid} | {c['speed_kmh']:g} | {c['radius_m']:g} | {c['irregularity']} | {c['seed']} | "
                     f"{c['speed_kmh'] / 3.6:.2f} | {name(first)} | {name(stays)} | "
                     + ", ".join(f"{f:g}: {100 * e:.3f} %" for f, e in worst.items()) + " |")
    (Path(args.out) / "summary.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
