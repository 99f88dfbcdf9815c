#!/usr/bin/python3
"""Plots DIR/validation.csv written by `monovbi validate` into DIR/validation.png.

One row per comparison: the checked value over the reference, with the tolerance band
1 ± tolerance/|reference| shaded; green passes, red fails. The checked value is the model's
against a measurement or a closed form, or, in a history check (`--history`, the rows with a
`reference_error`), another code's against the monovbi reference. A row whose reference is 0
(a history check's normalised RMS error or time shift) is written as its value beside its
tolerance. The title counts the comparisons that pass, as the command's last line does.

Usage: /usr/bin/python3 scripts/plot_validation.py DIR
"""
import csv
import math
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def verdict(rows):
    """'N of M comparisons pass', as `monovbi validate` prints it."""
    return f"{sum(r['pass'] == 'PASS' for r in rows)} of {len(rows)} comparisons pass"


def ratio_label(rows):
    """What the dots are the ratio of."""
    if rows and all(r["reference_error"] for r in rows):  # only a history check has the reference's own error
        return "their history / monovbi reference (grey: tolerance band)"
    return "simulated / reference (grey: tolerance band)"


def plot(rows):
    n = len(rows)
    fig, ax = plt.subplots(figsize=(10, 0.9 + 0.32 * n))
    labels = []
    for i, r in enumerate(rows):
        y = n - 1 - i
        reference, simulated, tolerance = float(r["reference"]), float(r["simulated"]), float(r["tolerance"])
        band = tolerance / abs(reference) if reference else float("nan")
        ratio = simulated / reference if reference else float("nan")
        ax.fill_betweenx([y - 0.35, y + 0.35], 1 - band, 1 + band, color="0.85", lw=0)
        colour = "tab:green" if r["pass"] == "PASS" else "tab:red"
        if math.isfinite(ratio):
            ax.plot([ratio], [y], "o", color=colour, ms=6)
        elif reference == 0:  # a difference measure (history checks): its value beside the tolerance
            ax.text(1.0, y, f" {simulated:.3g} {r['unit']} (tolerance {tolerance:.3g})", color=colour, va="center",
                    fontsize=8)
        speed = f" @ {float(r['speed_kmh']):.0f} km/h" if r["speed_kmh"] else ""
        labels.append(f"{r['case']}: {r['quantity']}{speed}  [{r['pass']}]")
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_yticks(range(n - 1, -1, -1), labels, fontsize=8)
    ax.set_xlabel(ratio_label(rows))
    ax.set_title(f"monovbi validate: {verdict(rows)}")
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


def main():
    out = Path(sys.argv[1])
    with open(out / "validation.csv") as f:
        rows = list(csv.DictReader(f))
    fig = plot(rows)
    temporary = out / "validation.partial.png"
    fig.savefig(temporary, dpi=110)
    os.replace(temporary, out / "validation.png")


if __name__ == "__main__":
    main()
