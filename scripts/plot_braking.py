#!/usr/bin/python3
"""Plots a braking run (scenarios/jiaoxin-braking.toml): the train's speed and station, the
longitudinal bearing and pier-base reactions, span 2's mid-span accelerations, and the
couplers' tensions when the train has couplers.

Usage: /usr/bin/python3 scripts/plot_braking.py [-o OUT.png] [--span N] DIR [DIR ...]

Each DIR is a `monovbi run ... --out DIR` folder (history.csv, summary.json; the run needs
`output.bridge_forces = true`). The first folder is drawn in full lines, the others dashed
on top of it, labelled by their integrator (by their folder where two share one). Default
output: DIR/braking.png of the first.
"""
import argparse
import json
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(folder):
    history = np.genfromtxt(folder / "history.csv", delimiter=",", names=True, deletechars="")
    label = folder.name
    summary = folder / "summary.json"
    if summary.exists():
        label = json.loads(summary.read_text()).get("solver", {}).get("name", label)
    return history, label


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders (history.csv)")
    parser.add_argument("-o", "--out", type=Path, help="PNG to write (default FIRST/braking.png)")
    parser.add_argument("--span", type=int, default=2, help="span whose mid-span accelerations are drawn")
    parser.add_argument("--dpi", type=int, default=100)
    args = parser.parse_args()

    runs = [load(folder) for folder in args.runs]
    solvers = [label for _, label in runs]
    runs = [(h, label if solvers.count(label) == 1 else folder.name) for (h, label), folder in zip(runs, args.runs)]
    coupled = any(c.endswith(".tension") for h, _ in runs for c in h.dtype.names)
    fig, axes = plt.subplots(5 if coupled else 4, 1, figsize=(8, 11 if coupled else 9), sharex=True)
    speed, forces, az, ay = axes[:4]
    station = speed.twinx()
    styles = ["-", "--", ":", "-."]
    for r, (h, label) in enumerate(runs):
        ls, lw = styles[r % len(styles)], 1.0 if r == 0 else 0.8
        t = h["t"]
        names = h.dtype.names
        speed.plot(t, 3.6 * h["train.v"], "C0", ls=ls, lw=lw, label=f"v ({label})")
        station.plot(t, h["train.s"], "C1", ls=ls, lw=lw, label=f"s ({label})")
        columns = [c for c in names if c.startswith("span") and c.endswith(".bearing_start.fx")]
        columns += [c for c in names if c.startswith("pier") and c.endswith(".base.fx")]
        for k, c in enumerate(columns):
            forces.plot(t, 1e-3 * h[c], f"C{k}", ls=ls, lw=lw, label=c if r == 0 else None)
        mid = f"span{args.span}.mid"
        az.plot(t, h[f"{mid}.az"], f"C{r}", ls=ls, lw=lw, label=label)
        ay.plot(t, h[f"{mid}.ay"], f"C{r}", ls=ls, lw=lw, label=label)
        if coupled:
            for k, c in enumerate(c for c in names if c.startswith("coupler") and c.endswith(".tension")):
                axes[4].plot(t, 1e-3 * h[c], f"C{k}", ls=ls, lw=lw, label=f"{c.split('.')[0]} ({label})")

    h, _ = runs[0]
    stopped = np.flatnonzero(h["train.v"] <= 0.0)
    if stopped.size:
        for ax in axes:
            ax.axvline(h["t"][stopped[0]], color="0.5", lw=0.6, ls=":")
    speed.set_ylabel("speed v (km/h)", color="C0")
    station.set_ylabel("head station s (m)", color="C1")
    speed.set_title("train: speed (blue) and head station (orange); dotted line: the stop")
    forces.set_ylabel("fx (kN)")
    forces.set_title("longitudinal reactions: fixed bearings (span starts) and pier bases")
    forces.legend(fontsize=7, ncol=3, loc="best")
    az.set_ylabel("az (m/s²)")
    az.set_title(f"span {args.span} mid-span vertical acceleration")
    ay.set_ylabel("ay (m/s²)")
    ay.set_title(f"span {args.span} mid-span lateral acceleration")
    if coupled:
        axes[4].set_ylabel("tension (kN)")
        axes[4].set_title("couplers: tension (+) or compression (−) between the cars")
        axes[4].legend(fontsize=7, ncol=2, loc="best")
    axes[-1].set_xlabel("time t (s)")
    if len(runs) > 1:
        az.legend(fontsize=8)
        ay.legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    out = args.out or args.runs[0] / "braking.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=args.dpi)
    print(out)


if __name__ == "__main__":
    main()
