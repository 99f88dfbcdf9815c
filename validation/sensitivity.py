#!/usr/bin/python3
"""Which estimates matter: every estimated ([E]) parameter of the monorail preset and of the
default bridge moved to the ends of its plausible range, one at a time, then a Morris
screening of the most influential ones (docs/validation.md, "Which estimates matter").

    /usr/bin/python3 validation/sensitivity.py                  # about 4 minutes on 2 cores
    /usr/bin/python3 validation/sensitivity.py --seeds 1 --morris-trajectories 0   # one seed, no screening

Every case is a `monovbi sweep` case of scenarios/jiaoxin.toml (its defaults: reduced bridge,
staggered scheme at 1 ms, irregularity-2) at --speed-kmh. Metrics, from each case's
summary.json: the peak mid-span (span 2) vertical and lateral accelerations, the worst car
body's vertical and lateral accelerations (at the centres of gravity), all m/s², and the
lowest radial tyre force (N). Effect of a parameter: metric(high end) − metric(low end),
relative to the default's metric, averaged over the seeds; the ranking is by the largest
|effect| over the five metrics.

Morris: for the --morris-top parameters, --morris-trajectories one-at-a-time trajectories on
a 4-level grid over the same ranges (seed 1), elementary effects relative to the default's
metric; μ* (mean |EE|) ranks, σ (their spread) says how non-linear or interacting.

Writes RESULTS/sensitivity_oat.csv, sensitivity_morris.csv, sensitivity_tornado.png and a
Markdown report on stdout.
"""
import argparse
import csv
import json
import random
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# name, scenario key(s) as a function of the value, default, low, high, unit, basis of the range.
# Ranges are engineering judgement (no source gives them); each says why.
def vehicle(name):
    return lambda v: {f"vehicle.parameters.{name}": v}


def pier_width(d):
    # The square 1.6 m pier scaled: A = d², I = d⁴/12, J = 0.1406 d⁴.
    return {"bridge.piers.section.A": d * d, "bridge.piers.section.I_transverse": d ** 4 / 12,
            "bridge.piers.section.I_longitudinal": d ** 4 / 12, "bridge.piers.section.J": 0.1406 * d ** 4}


PARAMETERS = [
    ("bogie_mass", vehicle("bogie_mass"), 4000.0, 3000.0, 5500.0, "kg", "straddle bogies with two motors: 3–5.5 t"),
    ("bogie_roll_inertia", vehicle("bogie_roll_inertia"), 2400.0, 1500.0, 3600.0, "kg·m²", "×0.6 … ×1.5"),
    ("bogie_pitch_inertia", vehicle("bogie_pitch_inertia"), 4100.0, 2500.0, 6000.0, "kg·m²", "×0.6 … ×1.5"),
    ("bogie_yaw_inertia", vehicle("bogie_yaw_inertia"), 4300.0, 2600.0, 6400.0, "kg·m²", "×0.6 … ×1.5"),
    ("body_roll_inertia_per_kg", vehicle("body_roll_inertia_per_kg"), 1.866, 1.5, 2.25, "m²", "box estimate ±20 %"),
    ("body_pitch_inertia_per_kg", vehicle("body_pitch_inertia_per_kg"), 19.42, 15.5, 23.3, "m²", "box estimate ±20 %"),
    ("body_yaw_inertia_per_kg", vehicle("body_yaw_inertia_per_kg"), 18.95, 15.2, 22.7, "m²", "box estimate ±20 %"),
    ("bogie_half_distance", vehicle("bogie_half_distance"), 4.8, 4.5, 5.1, "m", "bogie centres 9–10.2 m apart"),
    ("axle_half_spacing", vehicle("axle_half_spacing"), 0.75, 0.65, 0.85, "m", "wheelbase 1.3–1.7 m"),
    ("running_tyre_half_track", vehicle("running_tyre_half_track"), 0.225, 0.2, 0.25, "m", "on the 0.85 m beam top"),
    ("guide_half_spacing", vehicle("guide_half_spacing"), 1.25, 1.1, 1.4, "m", "±12 %"),
    ("air_spring_half_spacing", vehicle("air_spring_half_spacing"), 0.9, 0.8, 1.0, "m", "within the body's width"),
    ("bogie_cg_height", vehicle("bogie_cg_height"), 0.5, 0.35, 0.65, "m", "±0.15 m"),
    ("air_spring_height", vehicle("air_spring_height"), 1.0, 0.85, 1.15, "m", "±0.15 m"),
    ("body_cg_height", vehicle("body_cg_height"), 2.1, 1.8, 2.4, "m", "±0.3 m, loaded or empty"),
    ("guide_depth", vehicle("guide_depth"), 0.35, 0.25, 0.45, "m", "±0.1 m"),
    ("stabilising_depth", vehicle("stabilising_depth"), 1.2, 1.1, 1.3, "m", "±0.1 m, inside the 1.5 m beam"),
    ("running_damping", vehicle("running_damping"), 4.0e3, 2.0e3, 8.0e3, "N·s/m", "rubber tyre: ×0.5 … ×2"),
    ("cornering_stiffness", vehicle("cornering_stiffness"), 9.37e3, 5.0e3, 2.0e4, "N/rad", "[S] but doubtful: ×0.5 … ×2"),
    ("aligning_stiffness", vehicle("aligning_stiffness"), 3.5e3, 2.0e3, 5.0e3, "N·m/rad", "±45 %"),
    ("guide_stiffness", vehicle("guide_stiffness"), 0.8e6, 0.5e6, 1.2e6, "N/m", "guide tyres 0.5–1.2 MN/m"),
    ("guide_damping", vehicle("guide_damping"), 3.0e3, 1.5e3, 6.0e3, "N·s/m", "×0.5 … ×2"),
    ("guide_preload", vehicle("guide_preload"), 7.5e3, 5.0e3, 10.0e3, "N", "±33 %"),
    ("stabilising_stiffness", vehicle("stabilising_stiffness"), 0.8e6, 0.5e6, 1.2e6, "N/m", "as the guide tyres"),
    ("stabilising_damping", vehicle("stabilising_damping"), 3.0e3, 1.5e3, 6.0e3, "N·s/m", "×0.5 … ×2"),
    ("stabilising_preload", vehicle("stabilising_preload"), 7.5e3, 5.0e3, 10.0e3, "N", "±33 %"),
    ("air_vertical_damping", vehicle("air_vertical_damping"), 30.0e3, 15.0e3, 45.0e3, "N·s/m", "±50 %"),
    ("air_lateral_damping", vehicle("air_lateral_damping"), 30.0e3, 15.0e3, 45.0e3, "N·s/m", "±50 %"),
    ("anti_roll_stiffness", vehicle("anti_roll_stiffness"), 0.0, 0.0, 3.0e6, "N·m/rad",
     "none (the paper's car) … twice the estimate for a real car, 1.5 MN·m/rad"),
    ("lateral_stop_clearance", vehicle("lateral_stop_clearance"), 0.040, 0.020, 0.040, "m", "20–40 mm free play"),
    ("lateral_stop_stiffness", vehicle("lateral_stop_stiffness"), 2.0e6, 1.0e6, 4.0e6, "N/m", "×0.5 … ×2"),
    ("carcass_lateral_stiffness", vehicle("carcass_lateral_stiffness"), 0.5e6, 0.25e6, 1.0e6, "N/m",
     "×0.5 … ×2 (standing tyres only)"),
    ("coupler lateral stiffness", lambda v: {"vehicle.couplers.lateral_stiffness": v}, 0.2e6, 0.05e6, 0.5e6, "N/m",
     "couplers on at both ends: centring device and gangway"),
    ("bridge damping ratio", lambda v: {"bridge.damping.ratio": v}, 0.02, 0.01, 0.05, "–", "concrete viaducts 1–5 %"),
    ("bearing_offset", lambda v: {"bridge.supports.bearing_offset": v}, 1.0, 0.85, 1.15, "m", "±0.15 m"),
    ("pier height", lambda v: {"bridge.piers.height": v}, 10.0, 8.0, 12.0, "m", "±2 m"),
    ("pier width", pier_width, 1.6, 1.4, 1.8, "m", "square section 1.4–1.8 m"),
    ("pier concrete E", lambda v: {"bridge.piers.section.E": v}, 3.25e10, 3.0e10, 3.45e10, "Pa", "C35–C50"),
]
METRICS = [("mid-span VVA", "m/s²"), ("mid-span LVA", "m/s²"), ("car VVA", "m/s²"), ("car LVA", "m/s²"),
           ("lowest radial tyre force", "N")]


def metrics(summary):
    cars = [v for k, v in summary["vehicles"].items() if k.count(".") == 0]
    radial = [v["min_N"] for k, v in summary["tyres"].items() if not k.endswith(".lateral")]
    mid = summary["bridge"]["span2.mid"]
    return [mid["az_max"], mid["ay_max"], max(c["az_max"] for c in cars), max(c["ay_max"] for c in cars), min(radial)]


def toml_value(v):
    return repr(float(v))


def run_sweep(args, cases, fixed, name):
    """Writes a sweep of explicit cases and runs it; returns one metrics list per case."""
    folder = args.work / name
    folder.mkdir(parents=True, exist_ok=True)
    lines = [f'scenario = "{(ROOT / "scenarios" / "jiaoxin.toml").as_posix()}"', "", "[set]"]
    lines += [f'"{k}" = {v}' for k, v in fixed.items()]
    for case in cases:
        lines += ["", "[[case]]"] + [f'"{k}" = {toml_value(v) if not isinstance(v, int) else v}' for k, v in case.items()]
    sweep = folder / "sweep.toml"
    sweep.write_text("\n".join(lines) + "\n")
    out = folder / "out"
    subprocess.run([str(args.binary), "sweep", str(sweep), "--out", str(out), "--jobs", str(args.jobs), "--resume"],
                   check=True, stdout=subprocess.DEVNULL)
    results = []
    for i in range(len(cases)):
        results.append(metrics(json.loads((out / "cases" / f"{i:04d}" / "summary.json").read_text())))
    return results


def one_at_a_time(args):
    """Rows: parameter, low, high, per metric the mean relative effect (high − low)/default."""
    cases = []
    for seed in args.seeds:
        cases.append({"irregularity.seed": seed})
        for _, keys, _, low, high, _, _ in PARAMETERS:
            for value in (low, high):
                case = {"irregularity.seed": seed}
                case.update(keys(value))
                cases.append(case)
    fixed = {"vehicle.speed_kmh": toml_value(args.speed_kmh)}
    results = run_sweep(args, cases, fixed, "oat")
    per_seed = 1 + 2 * len(PARAMETERS)
    rows = []
    for p, (name, _, default, low, high, unit, basis) in enumerate(PARAMETERS):
        effects = [[] for _ in METRICS]
        lows = [[] for _ in METRICS]
        highs = [[] for _ in METRICS]
        for s in range(len(args.seeds)):
            base = results[s * per_seed]
            lo, hi = results[s * per_seed + 1 + 2 * p], results[s * per_seed + 2 + 2 * p]
            for m in range(len(METRICS)):
                lows[m].append((lo[m] - base[m]) / abs(base[m]))
                highs[m].append((hi[m] - base[m]) / abs(base[m]))
                effects[m].append((hi[m] - lo[m]) / abs(base[m]))
        mean = lambda x: sum(x) / len(x)
        rows.append({"parameter": name, "unit": unit, "default": default, "low": low, "high": high, "basis": basis,
                     **{f"{m[0]} low": mean(lows[i]) for i, m in enumerate(METRICS)},
                     **{f"{m[0]} high": mean(highs[i]) for i, m in enumerate(METRICS)},
                     **{f"{m[0]} effect": mean(effects[i]) for i, m in enumerate(METRICS)}})
    for r in rows:
        r["rank measure"] = max(abs(r[f"{m[0]} effect"]) for m in METRICS)
    rows.sort(key=lambda r: -r["rank measure"])
    base_metrics = [sum(results[s * per_seed][m] for s in range(len(args.seeds))) / len(args.seeds)
                    for m in range(len(METRICS))]
    return rows, base_metrics


def morris(args, top):
    """Elementary effects on a 4-level grid, r trajectories, seed 1: (name, μ*, σ) per metric."""
    rng = random.Random(20261217)
    levels = [0.0, 1 / 3, 2 / 3, 1.0]
    delta = 2 / 3
    params = [next(p for p in PARAMETERS if p[0] == name) for name in top]
    cases, steps = [], []
    for _ in range(args.morris_trajectories):
        x = [rng.choice(levels[:2]) for _ in params]  # start low enough for +Δ
        order = list(range(len(params)))
        rng.shuffle(order)
        points = [list(x)]
        for i in order:
            x[i] += delta
            points.append(list(x))
        start = len(cases)
        for point in points:
            case = {"irregularity.seed": 1}
            for (name, keys, _, low, high, _, _), u in zip(params, point):
                case.update(keys(low + u * (high - low)))
            cases.append(case)
        steps.append((start, order))
    fixed = {"vehicle.speed_kmh": toml_value(args.speed_kmh)}
    base = run_sweep(args, [{"irregularity.seed": 1}], fixed, "morris-base")[0]
    results = run_sweep(args, cases, fixed, "morris")
    effects = {name: [[] for _ in METRICS] for name in top}
    for start, order in steps:
        for k, i in enumerate(order):
            before, after = results[start + k], results[start + k + 1]
            for m in range(len(METRICS)):
                effects[top[i]][m].append((after[m] - before[m]) / abs(base[m]) / delta)
    out = []
    for name in top:
        row = {"parameter": name}
        for m, (metric, _) in enumerate(METRICS):
            ee = effects[name][m]
            mu_star = sum(abs(e) for e in ee) / len(ee)
            mean = sum(ee) / len(ee)
            sigma = (sum((e - mean) ** 2 for e in ee) / max(len(ee) - 1, 1)) ** 0.5
            row[f"{metric} mu*"], row[f"{metric} sigma"] = mu_star, sigma
        out.append(row)
    return out


def plot(rows, path, count):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown = rows[:count]
    fig, axes = plt.subplots(1, len(METRICS), figsize=(4 * len(METRICS), 0.35 * count + 1.5), sharey=True)
    names = [r["parameter"] for r in shown][::-1]
    for ax, (metric, _) in zip(axes, METRICS):
        for y, r in enumerate(shown[::-1]):  # both ends side by side: they may change the metric the same way
            ax.barh(y + 0.18, 100 * r[f"{metric} low"], color="tab:blue", height=0.36, label="low end" if y == 0 else None)
            ax.barh(y - 0.18, 100 * r[f"{metric} high"], color="tab:red", height=0.36, label="high end" if y == 0 else None)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_title(metric, fontsize=9)
        ax.set_xlabel("change from the default (%)")
        ax.set_yticks(range(len(names)))
        ax.set_yticklabels(names, fontsize=8)
    axes[0].legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--binary", type=Path, default=ROOT / "build" / "monovbi")
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    p.add_argument("--speed-kmh", type=float, default=50.0)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--morris-top", type=int, default=6)
    p.add_argument("--morris-trajectories", type=int, default=6)
    p.add_argument("--results", type=Path, default=ROOT / "validation" / "results")
    p.add_argument("--work", type=Path, default=ROOT / "out" / "sensitivity")
    p.add_argument("--plot-only", action="store_true", help="redraw the tornado from the CSV, run nothing")
    args = p.parse_args()
    args.results.mkdir(parents=True, exist_ok=True)

    if args.plot_only:  # the tornado again from RESULTS/sensitivity_oat.csv
        with open(args.results / "sensitivity_oat.csv") as f:
            rows = [{k: (v if k in ("parameter", "unit", "basis") else float(v)) for k, v in r.items()}
                    for r in csv.DictReader(f)]
        plot(rows, args.results / "sensitivity_tornado.png", min(15, len(rows)))
        return 0
    rows, base = one_at_a_time(args)
    fields = ["parameter", "unit", "default", "low", "high", "basis"] + \
             [f"{m[0]} {k}" for m in METRICS for k in ("low", "high", "effect")] + ["rank measure"]
    with open(args.results / "sensitivity_oat.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in fields})
    plot(rows, args.results / "sensitivity_tornado.png", min(15, len(rows)))
    print(f"Default ({args.speed_kmh:g} km/h, mean of seeds {args.seeds}): " +
          ", ".join(f"{m[0]} {v:.4g} {m[1]}" for m, v in zip(METRICS, base)) + "\n")
    print("| rank | parameter | default | range | basis | " + " | ".join(m[0] for m in METRICS) + " |")
    print("|---:|---|---:|---|---|" + "---:|" * len(METRICS))
    for i, r in enumerate(rows, 1):
        cells = " | ".join(f"{100 * r[m[0] + ' effect']:+.1f} %" for m in METRICS)
        print(f"| {i} | {r['parameter']} | {r['default']:g} {r['unit']} | {r['low']:g} … {r['high']:g} | "
              f"{r['basis']} | {cells} |")
    if args.morris_trajectories > 0:
        top = [r["parameter"] for r in rows[:args.morris_top]]
        screening = morris(args, top)
        mfields = ["parameter"] + [f"{m[0]} {k}" for m in METRICS for k in ("mu*", "sigma")]
        with open(args.results / "sensitivity_morris.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=mfields)
            w.writeheader()
            for r in screening:
                w.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in mfields})
        print(f"\nMorris ({args.morris_trajectories} trajectories, 4 levels, seed 1): μ* / σ of the elementary "
              "effects, relative to the default, per full range\n")
        print("| parameter | " + " | ".join(m[0] for m in METRICS) + " |")
        print("|---|" + "---:|" * len(METRICS))
        for r in screening:
            print(f"| {r['parameter']} | " + " | ".join(f"{100 * r[m[0] + ' mu*']:.1f} / {100 * r[m[0] + ' sigma']:.1f} %"
                                                      for m in METRICS) + " |")


if __name__ == "__main__":
    sys.exit(main())
