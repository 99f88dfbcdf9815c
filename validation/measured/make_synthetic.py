#!/usr/bin/python3
"""Writes the SYNTHETIC example records of validation/measured/ from monovbi's own output.

No public measured records of the Chongqing Jiao-Xin line are available to this project, so
the example files are made from a simulation, deliberately perturbed, and say so in their
headers. They exercise the file formats and `monovbi validate`; they validate nothing.

Usage (2-core machine: about 20 s, one run of scenarios/jiaoxin.toml):
  build/monovbi run scenarios/jiaoxin.toml --out out/synthetic50 --quiet
  /usr/bin/python3 validation/measured/make_synthetic.py out/synthetic50/history.csv
"""
import sys
from pathlib import Path

import numpy as np

CHANNELS = ["span2.mid.az", "span2.mid.ay", "car1.az", "car1.floor1.ay"]
SOURCE_RATE, RATE = 1000.0, 200.0  # Hz: monovbi's output rate, the synthetic "logger's" rate
GAIN = 1.08                        # a synthetic 8 % calibration error
NOISE = 0.01                       # m/s², RMS of the added white "sensor" noise
SEED = 20261213


def main():
    history = Path(sys.argv[1])
    out = Path(__file__).resolve().parent / "example_history.csv"
    with open(history) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(history, delimiter=",", skiprows=1)
    rng = np.random.default_rng(SEED)
    step = int(SOURCE_RATE / RATE)
    columns = []
    for channel in CHANNELS:
        x = data[:, names.index(channel)]
        # Anti-alias by an ideal low-pass at 0.4 × RATE (FFT), then keep every step-th sample.
        spectrum = np.fft.rfft(x)
        spectrum[np.fft.rfftfreq(len(x), 1 / SOURCE_RATE) > 0.4 * RATE] = 0
        x = np.fft.irfft(spectrum, len(x))[::step]
        columns.append(GAIN * x + NOISE * rng.standard_normal(len(x)))
    with open(out, "w") as f:
        f.write("# SYNTHETIC EXAMPLE - NOT A MEASUREMENT.\n")
        f.write("# No public measured records of the Jiao-Xin line are available to this project. This file was made\n")
        f.write("# by validation/measured/make_synthetic.py from monovbi's own run of scenarios/jiaoxin.toml at\n")
        f.write(f"# 50 km/h: low-passed at {0.4 * RATE:g} Hz, decimated to {RATE:g} Hz, scaled by {GAIN:g} and given white noise\n")
        f.write(f"# of {NOISE:g} m/s^2 RMS (seed {SEED}). It shows the format of a measured time history (docs/measured.md).\n")
        f.write(f"# sampling_rate_hz = {RATE:g}\n")
        f.write("# t0_s = 0\n")
        f.write("# speed_kmh = 50\n")
        f.write("# unit = m/s^2\n")
        f.write(",".join(CHANNELS) + "\n")
        for row in np.column_stack(columns):
            f.write(",".join(f"{v:.5g}" for v in row) + "\n")
    print(f"wrote {out} ({len(columns[0])} samples per channel)")


if __name__ == "__main__":
    main()
