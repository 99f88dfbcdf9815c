#!/usr/bin/python3
"""Quick look at one run: DIR/history.csv (and DIR/tyres.csv) from `monovbi run` into DIR/quicklook.png.

Panels: the mid-span vertical and lateral accelerations (VVA, LVA) of every span, the car
bodies' VVA and LVA, and the lowest radial tyre force of the train at each time. The beam's
LVA panel carries the 1.40 m/s² limit on the track beam's lateral acceleration that the source
paper checks its measurements against (docs/output.md).

Usage: /usr/bin/python3 scripts/quicklook.py DIR
"""
import re
import sys
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

BEAM_LATERAL_LIMIT = 1.40  # m/s², the track beam's lateral acceleration limit (source paper §3.1.1)


def read_csv(path):
    """Columns by name: {name: numpy array}."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, j] for j, name in enumerate(header)}


def matching(history, pattern):
    """(label, values) of every column matching `pattern`, in the file's order."""
    regex = re.compile(pattern)
    return [(m.group(1), values) for name, values in history.items() if (m := regex.fullmatch(name))]


def radial_tyre_columns(names):
    """The tyres.csv columns of radial forces (compression positive), without the running tyres'
    signed cornering (.lateral) and longitudinal (.longitudinal) forces."""
    return [name for name in names if name != "t" and not name.endswith((".lateral", ".longitudinal"))]


def plot_group(ax, t, series, ylabel, title):
    for label, values in series:
        ax.plot(t, values, lw=0.7, label=label)
    ax.set(xlabel="t (s)", ylabel=ylabel, title=title)
    ax.grid(alpha=0.3)
    if series:
        ax.legend(fontsize="small", ncol=2, loc="upper right")
    else:
        ax.text(0.5, 0.5, "no such columns", ha="center", va="center", transform=ax.transAxes)


def main():
    out = Path(sys.argv[1])
    history = read_csv(out / "history.csv")
    t = history["t"]
    fig, axes = plt.subplots(3, 2, figsize=(13, 10))
    plot_group(axes[0, 0], t, matching(history, r"(span\d+)\.mid\.az"), "VVA (m/s²)", "girder mid-span, vertical")
    plot_group(axes[0, 1], t, matching(history, r"(span\d+)\.mid\.ay"), "LVA (m/s²)", "girder mid-span, lateral")
    for sign in (1, -1):
        axes[0, 1].axhline(sign * BEAM_LATERAL_LIMIT, color="red", ls="--", lw=1.0,
                           label=f"±{BEAM_LATERAL_LIMIT:.2f} m/s² limit" if sign > 0 else None)
    axes[0, 1].legend(fontsize="small", ncol=2, loc="upper right")
    plot_group(axes[1, 0], t, matching(history, r"(car\d+)\.az"), "VVA (m/s²)", "car bodies, vertical")
    plot_group(axes[1, 1], t, matching(history, r"(car\d+)\.ay"), "LVA (m/s²)", "car bodies, lateral")

    gs = axes[2, 0].get_gridspec()
    axes[2, 0].remove()
    axes[2, 1].remove()
    ax = fig.add_subplot(gs[2, :])
    tyres_file = out / "tyres.csv"
    if tyres_file.exists():
        tyres = read_csv(tyres_file)
        radial = radial_tyre_columns(tyres)
        forces = np.column_stack([tyres[name] for name in radial])
        lowest = forces.min(axis=1)
        k = int(lowest.argmin())
        worst = radial[int(forces[k].argmin())]
        ax.plot(tyres["t"], 1e-3 * lowest, lw=0.8, color="tab:blue", label="lowest radial tyre force")
        ax.axhline(0.0, color="red", ls="--", lw=1.0, label="0: the tyre would lift off")
        ax.plot([tyres["t"][k]], [1e-3 * lowest[k]], "o", color="tab:red",
                label=f"minimum {1e-3 * lowest[k]:.2f} kN, {worst}")
        ax.legend(fontsize="small", loc="center right")
    else:
        ax.text(0.5, 0.5, "no tyres.csv (not a monorail train)", ha="center", va="center", transform=ax.transAxes)
    ax.set(xlabel="t (s)", ylabel="force (kN)", title="lowest tyre force of the train")
    ax.grid(alpha=0.3)
    fig.suptitle(f"monovbi quick look: {out}")
    fig.tight_layout()
    fig.savefig(out / "quicklook.png", dpi=100)


if __name__ == "__main__":
    main()
