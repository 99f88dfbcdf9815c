#!/usr/bin/env python3
"""Every kind of output of the reduced bridge against the finite-element bridge.

Runs a scenario twice with the same integrator and step — `bridge.reduction = "none"` (the
reference) and the scenario's own reduction (or the --set's) — with the bridge forces on
and extra sensors appended: girder points near a support and at mid-span, at the centroid
and at section offsets (top face, side face), reading both directions; section forces at a
quarter span and next to a support; a pier top. Then it compares the peak of each column.
For forces the peak is of the train's effect, |value − its value under the weight alone|
(summary.json's `self_weight`), since the weight's share is the same static solve on both
models. Prints, and writes as CSV and Markdown, one row per column and the worst per kind.

    /usr/bin/python3 validation/reduction/compare_outputs.py scenarios/jiaoxin.toml \\
        --out out/compare-jiaoxin [--set KEY=VALUE ...] [--monovbi build/monovbi]

Units: displacements m, accelerations m/s², forces N, moments N·m; errors relative to the
finite-element peak.
"""
import argparse
import csv
import json
import math
import pathlib
import subprocess
import sys

EXTRA_SENSORS = """
# Sensors appended by validation/reduction/compare_outputs.py
[[output.points]]
name = "near_support_top"
span = 2
at = 0.05
z = 0.75
direction = "vertical"
[[output.points]]
name = "near_support_side"
span = 2
at = 0.05
y = 0.425
direction = "lateral"
[[output.points]]
name = "mid_side"
span = 2
at = 0.5
y = 0.425
z = -0.5
direction = "lateral"
[[output.points]]
name = "mid_top_along"
span = 2
at = 0.5
z = 0.75
direction = "tangent"
[[output.support_points]]
name = "pier1_top"
pier = 1
direction = "lateral"
[[output.sections]]
name = "quarter2_section"
span = 2
at = 0.25
[[output.sections]]
name = "support2"
span = 2
at = 0.05
"""

KINDS = [  # (kind, predicate on the column name), first match wins
    ("bearing force", lambda c: ".bearing_" in c and c.split(".")[-1] in ("fx", "fy", "fz")),
    ("bearing moment", lambda c: ".bearing_" in c and c.endswith(".mx")),
    ("pier-base force", lambda c: ".base." in c and c.split(".")[-1] in ("fx", "fy", "fz")),
    ("pier-base moment", lambda c: ".base." in c and c.split(".")[-1] in ("mx", "my", "mz")),
    ("section force", lambda c: c.split(".")[-1] in ("N", "Vy", "Vz")),
    ("section moment", lambda c: c.split(".")[-1] in ("T", "My", "Mz")),
    ("mid-span displacement", lambda c: c.startswith("span") and c.split(".")[-1] in ("uz", "uy")),
    ("mid-span acceleration", lambda c: c.startswith("span") and c.split(".")[-1] in ("az", "ay")),
    ("car-body acceleration", lambda c: c.startswith("car") and c.split(".")[-1] in ("az", "ay")),
    ("car-body displacement", lambda c: c.startswith("car") and c.split(".")[-1] in ("uz", "uy", "roll")),
    ("sensor displacement", lambda c: c.split(".")[-1] in ("u", "uz", "uy")),
    ("sensor acceleration", lambda c: c.split(".")[-1] in ("a", "az", "ay")),
]


def kind_of(column):
    for kind, test in KINDS:
        if test(column):
            return kind
    return None


def run(monovbi, scenario, out, sets):
    cmd = [monovbi, "run", str(scenario), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()}")
    with open(out / "history.csv") as f:
        rows = list(csv.reader(f))
    summary = json.loads((out / "summary.json").read_text())
    columns = rows[0]
    data = [list(map(float, r)) for r in rows[1:]]
    base = {c: v["self_weight"] for c, v in summary.get("bridge_forces", {}).items()}
    peaks = {}
    for j, c in enumerate(columns[1:], start=1):
        b = base.get(c, 0.0)
        peaks[c] = max(abs(r[j] - b) for r in data)
    return peaks, summary


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", type=pathlib.Path)
    p.add_argument("--out", type=pathlib.Path, required=True)
    p.add_argument("--set", action="append", default=[], dest="sets")
    p.add_argument("--monovbi", default="build/monovbi")
    p.add_argument("--floor", type=float, default=1e-3,
                   help="a column whose FE peak is below this share of its kind's largest is listed, not ranked")
    a = p.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    scenario = a.out / a.scenario.name
    scenario.write_text(a.scenario.read_text() + EXTRA_SENSORS)
    # Relative paths in the scenario (speed tables, measured profiles) resolve next to it.
    for extra in a.scenario.parent.glob("*.csv"):
        (a.out / extra.name).write_bytes(extra.read_bytes())
    common = a.sets + ["output.bridge_forces=true"]
    fe, _ = run(a.monovbi, scenario, a.out / "fe", common + ['bridge.reduction="none"'])
    reduced, summary = run(a.monovbi, scenario, a.out / "reduced", common)
    model = summary["bridge_model"]
    largest = {}
    for c, v in fe.items():
        k = kind_of(c)
        if k:
            largest[k] = max(largest.get(k, 0.0), v)
    rows = []
    for c, v in fe.items():
        k = kind_of(c)
        if not k:
            continue
        err = (reduced[c] - v) / v if v > 0 else (0.0 if reduced[c] == 0 else math.inf)
        ranked = v >= a.floor * largest[k]
        rows.append((k, c, v, reduced[c], err, ranked))
    with open(a.out / "compare.csv", "w") as f:
        w = csv.writer(f)
        w.writerow(["kind", "column", "fe_peak", "reduced_peak", "rel_error", "ranked"])
        for r in rows:
            w.writerow([r[0], r[1], f"{r[2]:.8g}", f"{r[3]:.8g}", f"{r[4]:.3e}", int(r[5])])
    lines = [f"{a.scenario} {' '.join(a.sets)}; reduced: {model.get('modes', '?')} modes up to "
             f"{model.get('modes_up_to_hz', '?')} Hz, {model.get('correction_vectors', '?')} corrections",
             "", "| output kind | columns | worst \\|error\\| of the peak | where | FE peak there |",
             "|---|---:|---:|---|---:|"]
    for kind, _ in KINDS:
        mine = [r for r in rows if r[0] == kind and r[5]]
        if not mine:
            continue
        worst = max(mine, key=lambda r: abs(r[4]))
        lines.append(f"| {kind} | {len(mine)} | {100 * abs(worst[4]):.3f} % | `{worst[1]}` | {worst[2]:.4g} |")
    small = [r for r in rows if not r[5]]
    if small:
        lines.append("")
        lines.append(f"Not ranked (FE peak below {a.floor:g} of its kind's largest): "
                     + ", ".join(f"`{r[1]}` ({r[2]:.3g} vs {r[3]:.3g})" for r in small))
    text = "\n".join(lines) + "\n"
    (a.out / "compare.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
