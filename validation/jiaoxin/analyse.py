#!/usr/bin/python3
"""The paper's speed and radius studies from their sweeps: PNG plots and a Markdown report
that states, for each of the five trend claims of the source paper,
whether our results reproduce it, with the numbers.

    /usr/bin/python3 validation/jiaoxin/analyse.py OUT      # OUT as run_studies.sh wrote it

Reads OUT/speed-smooth/sweep.csv, OUT/speed-irregular/sweep.csv (+ sweep_aggregate.csv) and
OUT/radius/sweep.csv; writes OUT/speed.png, OUT/radius.png (the paper's Figs. 13–16: beam and
car-body displacements and accelerations against the radius), OUT/report.md (also printed)
and OUT/verdicts.json (each claim's verdict and numbers, which check_verdicts.py compares).
The beam's responses are at mid-span of span 2 (the middle of the three 20 m spans); the car
body's are the largest over the four cars. Nothing is fitted or tuned: a claim that does
not reproduce is reported as such.
"""
import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

BEAM = {"VVD": ("span2.mid.uz_max_m", "m"), "LVD": ("span2.mid.uy_max_m", "m"),
        "VVA": ("span2.mid.az_max_m_s2", "m/s²"), "LVA": ("span2.mid.ay_max_m_s2", "m/s²")}
CARS = 4
IRREGULARITIES = ["none", "irregularity-1", "irregularity-2"]


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def number(row, key):
    value = row.get(key, "")
    return float(value) if value not in ("", None) else math.nan


def car_peak(row, axis):
    return max(number(row, f"car{k}.{axis}_max_m_s2") for k in range(1, CARS + 1))


def car_displacement(row, axis):
    """The largest car-body displacement (m) relative to the track frame, over the four cars."""
    return max(number(row, f"car{k}.{axis}_max_m") for k in range(1, CARS + 1))


def speed_table(out):
    """{irregularity: {speed: {metric: (mean, std, max)}}} over seeds (none: one case)."""
    table = {name: {} for name in IRREGULARITIES}
    for row in read(out / "speed-smooth" / "sweep.csv"):
        if row["status"] != "ok":
            continue
        v = float(row["vehicle.speed_kmh"])
        table["none"][v] = {m: (number(row, BEAM[m][0]), 0.0, number(row, BEAM[m][0])) for m in ("VVA", "LVA")}
        for metric, axis in (("car VVA", "az"), ("car LVA", "ay")):
            table["none"][v][metric] = (car_peak(row, axis), 0.0, car_peak(row, axis))
    groups = {}
    for row in read(out / "speed-irregular" / "sweep.csv"):
        if row["status"] != "ok":
            continue
        key = (row["irregularity.vertical"], float(row["vehicle.speed_kmh"]))
        g = groups.setdefault(key, {"VVA": [], "LVA": [], "car VVA": [], "car LVA": []})
        g["VVA"].append(number(row, BEAM["VVA"][0]))
        g["LVA"].append(number(row, BEAM["LVA"][0]))
        g["car VVA"].append(car_peak(row, "az"))
        g["car LVA"].append(car_peak(row, "ay"))
    for (name, v), g in groups.items():
        table[name][v] = {m: (float(np.mean(x)), float(np.std(x, ddof=1)) if len(x) > 1 else 0.0, float(np.max(x)))
                          for m, x in g.items()}
    return table


def radius_table(out):
    rows = [r for r in read(out / "radius" / "sweep.csv") if r["status"] == "ok"]
    rows.sort(key=lambda r: float(r["alignment.radius"]))
    R = np.array([float(r["alignment.radius"]) for r in rows])
    data = {m: np.array([number(r, key) for r in rows]) for m, (key, _) in BEAM.items()}
    data["car VVA"] = np.array([car_peak(r, "az") for r in rows])
    data["car LVA"] = np.array([car_peak(r, "ay") for r in rows])
    data["car VVD"] = np.array([car_displacement(r, "uz") for r in rows])
    data["car LVD"] = np.array([car_displacement(r, "uy") for r in rows])
    return R, data


def plot_speed(table, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for ax, metric in zip(axes.flat, ("VVA", "LVA", "car VVA", "car LVA")):
        for name, style in zip(IRREGULARITIES, ("k-o", "b-s", "r-^")):
            speeds = sorted(table[name])
            if not speeds:
                continue
            mean = [table[name][v][metric][0] for v in speeds]
            std = [table[name][v][metric][1] for v in speeds]
            ax.errorbar(speeds, mean, yerr=std, fmt=style, capsize=3, ms=4, label=name)
        ax.set_xlabel("speed, km/h")
        ax.set_ylabel(f"peak {metric}, m/s²")
        ax.set_title(("mid-span (span 2) " if not metric.startswith("car") else "car body (max of 4) ") + metric)
        ax.grid(alpha=0.4)
        ax.legend(fontsize=8)
    fig.suptitle("Speed study, jiaoxin.toml (R 150 m, 12 %); irregular: mean ± std over 3 seeds")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_radius(R, data, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 4, figsize=(18, 8))
    for ax, metric in zip(axes.flat, ("VVD", "LVD", "car VVD", "car LVD", "VVA", "LVA", "car VVA", "car LVA")):
        scale, unit = (1e3, "mm") if metric.endswith("D") else (1.0, "m/s²")
        ax.plot(R, scale * data[metric], "k-o", ms=4)
        ax.set_xlabel("curve radius R, m")
        ax.set_ylabel(f"peak {metric}, {unit}")
        ax.set_title(("mid-span (span 2) " if not metric.startswith("car") else "car body (max of 4) ") + metric)
        ax.grid(alpha=0.4)
    fig.suptitle("Radius study: 50 km/h, smooth track, the paper's superelevation per radius")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def growth(speeds, values):
    """Slope of a least-squares line through (speed, value), per 10 km/h, relative to the mean."""
    slope = np.polyfit(speeds, values, 1)[0]
    return 10 * slope / np.mean(values)


def local_maxima(speeds, values):
    return [speeds[i] for i in range(1, len(speeds) - 1) if values[i] > values[i - 1] and values[i] > values[i + 1]]


def report(table, R, data, checks):
    """The Markdown report; `checks` receives each claim's verdict and its numbers."""
    lines = ["## The paper's studies: trend claims (docs/validation.md)\n"]
    speeds = sorted(table["irregularity-2"])

    def series(name, metric):
        return [table[name][v][metric][0] for v in speeds]

    # 1. irregularity increases vibration
    ratios = {m: [table["irregularity-2"][v][m][0] / table["none"][v][m][0] for v in speeds]
              for m in ("VVA", "LVA", "car VVA", "car LVA")}
    ratios1 = {m: [table["irregularity-1"][v][m][0] / table["none"][v][m][0] for v in speeds]
               for m in ("VVA", "LVA", "car VVA", "car LVA")}
    ok1 = all(min(r) > 1.2 for r in ratios.values())
    checks["1"] = {"verdict": 'reproduced' if ok1 else 'partly reproduced' if any(min(r) > 1.2 for r in ratios.values())
                   else 'not reproduced', **{f"lowest ratio {m}": min(r) for m, r in ratios.items()}}
    lines.append(f"**1. Track irregularity increases beam and vehicle vibration significantly** — "
                 f"{'reproduced' if ok1 else 'partly reproduced' if any(min(r) > 1.2 for r in ratios.values()) else 'not reproduced'}. "
                 "Peak ratio irregularity-2 / smooth over 10–65 km/h (mean over 3 seeds): " +
                 "; ".join(f"{m} {min(r):.2f}–{max(r):.2f}" for m, r in ratios.items()) +
                 ". Irregularity-1 / smooth: " + "; ".join(f"{m} {min(r):.2f}–{max(r):.2f}" for m, r in ratios1.items()) + ".\n")

    # 2. beam accelerations grow with speed, fluctuating near 30 and 60 km/h
    text = []
    verdicts = []
    for name in IRREGULARITIES:
        for m in ("VVA", "LVA"):
            s = series(name, m) if name != "none" else [table["none"][v][m][0] for v in speeds]
            g = growth(speeds, s)
            peaks = local_maxima(speeds, s)
            verdicts.append(g > 0)
            text.append(f"{name} {m}: {s[0]:.3f} → {s[-1]:.3f} m/s² ({100 * g:+.0f} %/10 km/h), local maxima at "
                        f"{', '.join(f'{p:g}' for p in peaks) or 'none'} km/h")
    checks["2"] = {"verdict": 'reproduced' if all(verdicts) else 'partly reproduced' if any(verdicts) else 'not reproduced',
                   **{f"growth {name} {m}": growth(speeds, series(name, m)) for name in IRREGULARITIES
                      for m in ("VVA", "LVA")}}
    lines.append(f"**2. Mid-span beam accelerations grow with speed and fluctuate near 30 and 60 km/h** — "
                 f"growth {'reproduced' if all(verdicts) else 'partly reproduced' if any(verdicts) else 'not reproduced'} "
                 f"(check the local maxima against 30 and 60 km/h below). " + "; ".join(text) + ".\n")

    # 3. LVA above 1.40 m/s² over 40 km/h at R = 150 m (measured)
    above = [(v, table[n][v]["LVA"][2]) for n in IRREGULARITIES for v in speeds if v > 40]
    highest = max(x[1] for x in above)
    checks["3"] = {"verdict": 'reproduced' if highest > 1.40 else 'not reproduced', "highest LVA above 40 km/h": highest}
    lines.append(f"**3. Measured lateral beam acceleration exceeds 1.40 m/s² above 40 km/h at R = 150 m** — "
                 f"{'reproduced' if highest > 1.40 else 'not reproduced'}: our largest mid-span LVA above 40 km/h is "
                 f"{highest:.3f} m/s² (max over seeds and irregularities), "
                 f"{1.40 / highest:.1f}× below the measured 1.40 m/s². Likely causes: a measured value includes what the "
                 "model leaves out or estimates (the steel-beam lateral irregularity is a stand-in, the girder is a "
                 "solid-section upper bound, tyre parameters and preloads are estimates [E], measurement filtering and "
                 "sensor position unknown); no parameter was tuned to close the gap.\n")

    # 4. vehicle lateral grows with speed; vertical changes little
    lat = series("irregularity-2", "car LVA")
    ver = series("irregularity-2", "car VVA")
    g_lat, g_ver = growth(speeds, lat), growth(speeds, ver)
    ok4 = g_lat > 0 and abs(g_ver) < abs(g_lat)
    checks["4"] = {"verdict": 'reproduced' if ok4 else 'not reproduced', "car LVA growth": g_lat, "car VVA growth": g_ver}
    lines.append(f"**4. Vehicle lateral acceleration grows with speed; vertical changes little** — "
                 f"{'reproduced' if ok4 else 'not reproduced'} (irregularity-2, mean over seeds): car LVA "
                 f"{lat[0]:.3f} → {lat[-1]:.3f} m/s² ({100 * g_lat:+.0f} %/10 km/h), car VVA {ver[0]:.3f} → {ver[-1]:.3f} m/s² "
                 f"({100 * g_ver:+.0f} %/10 km/h). Smooth track: car LVA "
                 f"{table['none'][speeds[0]]['car LVA'][0]:.3f} → {table['none'][speeds[-1]]['car LVA'][0]:.3f}, car VVA "
                 f"{table['none'][speeds[0]]['car VVA'][0]:.3f} → {table['none'][speeds[-1]]['car VVA'][0]:.3f} m/s².\n")

    # 5. radius: steep to 200 m, slow 200–600 m, flat ≥ 600 m; more laterally
    def drop(metric, lo, hi):
        x = data[metric]
        a, b = np.interp(lo, R, x), np.interp(hi, R, x)
        return (a - b) / a if a else math.nan
    parts, steep, flat = [], [], []
    for m in ("VVD", "LVD", "VVA", "LVA", "car VVD", "car LVD", "car VVA", "car LVA"):
        d1, d2, d3 = drop(m, R[0], 200.0), drop(m, 200.0, 600.0), drop(m, 600.0, R[-1])
        parts.append(f"{m}: {100 * d1:.0f} % (R {R[0]:g}→200), {100 * d2:.0f} % (200→600), {100 * d3:.0f} % (600→{R[-1]:g})")
        steep.append(d1 > d2 > abs(d3) - 1e-12)
        flat.append(abs(d3) < 0.1)
    lateral_more = drop("LVA", R[0], R[-1]) > drop("VVA", R[0], R[-1])
    verdict = "reproduced" if all(steep) and all(flat) and lateral_more else \
        "partly reproduced" if any(steep) or lateral_more else "not reproduced"
    checks["5"] = {"verdict": verdict, **{f"fall {m}": drop(m, R[0], R[-1])
                                          for m in ("VVD", "LVD", "VVA", "LVA", "car VVD", "car LVD", "car VVA", "car LVA")}}
    lines.append(f"**5. At 50 km/h, smooth: responses fall steeply with R to 200 m, slowly to 600 m, nearly flat beyond; "
                 f"radius matters more laterally** — {verdict}. Falls of the peak: " + "; ".join(parts) +
                 f". Whole range, LVA {100 * drop('LVA', R[0], R[-1]):.0f} % vs VVA {100 * drop('VVA', R[0], R[-1]):.0f} %.\n")

    lines.append("### Speed study (peaks, m/s²; irregular: mean ± std over 3 seeds)\n")
    lines.append("| km/h | " + " | ".join(f"{n} {m}" for n in IRREGULARITIES for m in ("VVA", "LVA", "car VVA", "car LVA")) + " |")
    lines.append("|---|" + "---|" * 12)
    for v in speeds:
        cells = []
        for n in IRREGULARITIES:
            for m in ("VVA", "LVA", "car VVA", "car LVA"):
                mean, std, _ = table[n][v][m]
                cells.append(f"{mean:.3f}" + (f" ± {std:.3f}" if n != "none" else ""))
        lines.append(f"| {v:g} | " + " | ".join(cells) + " |")
    lines.append("\n### Radius study (50 km/h, smooth)\n")
    lines.append("| R m | VVD mm | LVD mm | VVA m/s² | LVA m/s² | car VVD mm | car LVD mm | car VVA m/s² | car LVA m/s² |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for i, r in enumerate(R):
        lines.append(f"| {r:g} | {1e3 * data['VVD'][i]:.3f} | {1e3 * data['LVD'][i]:.3f} | {data['VVA'][i]:.4f} | "
                     f"{data['LVA'][i]:.4f} | {1e3 * data['car VVD'][i]:.3f} | {1e3 * data['car LVD'][i]:.3f} | "
                     f"{data['car VVA'][i]:.4f} | {data['car LVA'][i]:.4f} |")
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    table = speed_table(out)
    R, data = radius_table(out)
    plot_speed(table, out / "speed.png")
    plot_radius(R, data, out / "radius.png")
    checks = {}
    text = report(table, R, data, checks)
    (out / "report.md").write_text(text)
    (out / "verdicts.json").write_text(json.dumps(checks, indent=2) + "\n")
    print(text)


if __name__ == "__main__":
    main()
