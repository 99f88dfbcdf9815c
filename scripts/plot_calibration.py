#!/usr/bin/python3
"""calibration.png from DIR/calibration.csv: each measured channel, filtered as the fit saw it,
against the simulation before and after the fit (`monovbi calibrate`, docs/measured.md)."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(directory: Path) -> None:
    with open(directory / "calibration.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], [[float(x) for x in row] for row in rows[1:]]
    channels = [name[: -len(".measured")] for name in header if name.endswith(".measured")]
    t = [row[0] for row in values]
    fig, axes = plt.subplots(len(channels), 1, figsize=(9, 2.6 * len(channels)), sharex=True, squeeze=False)
    for ax, channel in zip(axes[:, 0], channels):
        for what, style in (("measured", dict(color="0.3", lw=0.8)), ("before", dict(color="tab:orange", lw=0.8, ls="--")),
                            ("after", dict(color="tab:blue", lw=1.0))):
            j = header.index(f"{channel}.{what}")
            ax.plot(t, [row[j] for row in values], label=what, **style)
        ax.set_ylabel(channel)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper right", ncol=3, fontsize=8)
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle("measured against the simulation before and after calibration (filtered as fitted)")
    fig.tight_layout()
    fig.savefig(directory / "calibration.png", dpi=120)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
