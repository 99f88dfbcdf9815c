#!/usr/bin/python3
"""Foundation validation tables: Frýba DAFs, Yang & Yau peaks and bare-span frequencies,
for every integrator, from the monovbi command. Prints Markdown (docs/validation.md).

Usage: /usr/bin/python3 validation/foundation.py [--binary build/monovbi] [--out out/validation]
"""
import argparse
import csv
import json
import math
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
INTEGRATORS = ["newmark-staggered", "newmark", "generalized-alpha", "ida", "arkode"]

# Frýba's beam = the Yang & Yau beam (scenarios/fryba.toml).
L, EI, M = 25.0, 2.87e9 * 2.9, 2303.0
OMEGA1 = math.pi ** 2 / L ** 2 * math.sqrt(EI / M)
F1 = OMEGA1 / (2 * math.pi)


def fryba_daf(alpha, samples=20000, terms=99):
    """Frýba's modal series, max over the crossing of w(L/2)/δ_st (docs/validation.md)."""
    if alpha == 1.0:
        return 0.5 * (fryba_daf(1 - 1e-6) + fryba_daf(1 + 1e-6))
    v = alpha * 2 * F1 * L
    best = 0.0
    for i in range(samples + 1):
        t = L / v * i / samples
        w = 0.0
        for j in range(1, 2 * terms, 2):
            jj = j * j
            w += math.sin(j * math.pi / 2) / (jj * (jj - alpha ** 2)) * (
                math.sin(j * math.pi * v * t / L) - alpha / j * math.sin(jj * OMEGA1 * t))
        best = max(best, w * 96 / math.pi ** 4)
    return best


def run(binary, scenario, out, *sets):
    command = [binary, "run", str(ROOT / "scenarios" / scenario), "--quiet", "--out", str(out)]
    for s in sets:
        command += ["--set", s]
    subprocess.run(command, check=True)
    with open(out / "history.csv") as f:
        rows = list(csv.DictReader(f))
    return rows, json.loads((out / "summary.json").read_text())


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", default=str(ROOT / "build" / "monovbi"))
    parser.add_argument("--out", default=str(ROOT / "out" / "validation"))
    args = parser.parse_args()
    out = Path(args.out)

    print("### Frýba: dynamic amplification at mid-span (20 elements, 2 kHz output)\n")
    print("| α | closed form | " + " | ".join(INTEGRATORS) + " |")
    print("|---|---|" + "---|" * len(INTEGRATORS))
    static = 56407.5 * L ** 3 / (48 * EI)
    for alpha in (0.1, 0.5, 0.618, 1.0):
        v = alpha * 2 * F1 * L
        exact = fryba_daf(alpha)
        cells = []
        for name in INTEGRATORS:
            rows, _ = run(args.binary, "fryba.toml", out / f"fryba-{alpha}-{name}", f"solver.name={name}",
                          f"vehicle.speed={v}")
            daf = max(-float(r["span1.mid.uz"]) for r in rows if float(r["t"]) <= L / v + 1e-12) / static
            cells.append(f"{daf:.4f} ({100 * (daf / exact - 1):+.2f} %)")
        print(f"| {alpha} | {exact:.4f} | " + " | ".join(cells) + " |")

    print("\n### Yang & Yau sprung mass: peaks while on the span (t ≤ 0.9 s), defaults\n")
    print("| integrator | max deflection (mm) | error | max vehicle accel. (m/s²) | error | wall (s) | steps |")
    print("|---|---|---|---|---|---|---|")
    for name in INTEGRATORS:
        rows, summary = run(args.binary, "yang-yau.toml", out / f"yang-yau-{name}", f"solver.name={name}")
        on = [r for r in rows if float(r["t"]) <= 0.9 + 1e-12]
        uz = max(abs(float(r["span1.mid.uz"])) for r in on) * 1e3
        az = max(abs(float(r["car1.az"])) for r in on)
        s = summary["solver"]
        print(f"| {name} | {uz:.4f} | {100 * (uz / 2.408 - 1):+.2f} % | {az:.4f} | {100 * (az / 0.148 - 1):+.2f} % "
              f"| {s['wall_s']:.3f} | {s['steps']} |")

    agreement(args.binary, out)
    convergence(args.binary, out)
    modes(args.binary, out)


def column(rows, name):
    return [float(r[name]) for r in rows]


def nrms(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / sum(y * y for y in b))


def max_rel(a, b):
    return max(abs(x - y) for x, y in zip(a, b)) / max(abs(y) for y in b)


def agreement(binary, out):
    print("\n### Yang & Yau: pairwise normalised RMS difference of the mid-span deflection history\n")
    histories = {n: column(run(binary, "yang-yau.toml", out / f"yang-yau-{n}", f"solver.name={n}")[0], "span1.mid.uz")
                 for n in INTEGRATORS}
    print("| | " + " | ".join(INTEGRATORS) + " |")
    print("|---|" + "---|" * len(INTEGRATORS))
    for a in INTEGRATORS:
        print(f"| {a} | " + " | ".join(f"{nrms(histories[a], histories[b]):.1e}" for b in INTEGRATORS) + " |")
    newmark, _ = run(binary, "yang-yau.toml", out / "yy-newmark-dt", "solver.name=newmark", "solver.dt=1e-4")
    trapezoid, _ = run(binary, "yang-yau.toml", out / "yy-trapezoid", "solver.name=arkode", "solver.table=trapezoid",
                       "solver.fixed_step=1e-4")
    print("\nARKODE trapezoid table at a fixed 0.1 ms step against newmark at 0.1 ms, max difference relative "
          "to the peak: deflection {:.1e}, vehicle acceleration {:.1e}.".format(
              max_rel(column(trapezoid, "span1.mid.uz"), column(newmark, "span1.mid.uz")),
              max_rel(column(trapezoid, "car1.az"), column(newmark, "car1.az"))))


def convergence(binary, out):
    damped = ["bridge.damping.ratio=0.02", "bridge.damping.frequencies=[4.0, 40.0]"]
    print("\n### Convergence on the sprung-mass crossing, 2 % damping at 4 and 40 Hz\n")
    print("Max error of the mid-span deflection history relative to its peak, against the same scheme at "
          "Δt = 1/32 ms (fixed step) or rtol = 1e-10 (adaptive); observed order in brackets.\n")
    print("| scheme | Δt = 1 ms | 0.5 ms | 0.25 ms |")
    print("|---|---|---|---|")
    for name, extra in (("newmark", []), ("generalized-alpha", ["solver.rho_inf=0.8"]),
                        ("newmark-staggered", ["solver.coupling_tolerance=1e-10"])):
        def deflection(dt):
            rows, _ = run(binary, "yang-yau.toml", out / f"conv-{name}-{dt}", f"solver.name={name}", f"solver.dt={dt}",
                          *damped, *extra)
            return column(rows, "span1.mid.uz")
        ref = deflection(1e-3 / 32)
        errors = [max_rel(deflection(dt), ref) for dt in (1e-3, 5e-4, 2.5e-4)]
        cells = [f"{errors[0]:.2e}"] + [f"{e:.2e} ({math.log2(p / e):.2f})" for p, e in zip(errors, errors[1:])]
        print(f"| {name} | " + " | ".join(cells) + " |")
    print("\n| scheme | rtol = 1e-3 | 1e-5 | 1e-7 |")
    print("|---|---|---|---|")
    for name in ("ida", "arkode"):
        def deflection(rtol):
            rows, _ = run(binary, "yang-yau.toml", out / f"conv-{name}-{rtol}", f"solver.name={name}",
                          f"solver.rtol={rtol}", f"solver.atol={rtol * 1e-4}", f"solver.atol_velocity={rtol * 1e-2}",
                          *damped)
            return column(rows, "span1.mid.uz")
        ref = deflection(1e-10)
        print(f"| {name} | " + " | ".join(f"{max_rel(deflection(r), ref):.2e}" for r in (1e-3, 1e-5, 1e-7)) + " |")


def modes(binary, out):
    print("\n### Bare 20 m PC span (scenarios/pc-span.toml): frequencies against the closed forms\n")
    E, G, A, Iv, Il, J, rho = 3.45e10, 1.4375e10, 1.275, 0.2391, 0.0768, 0.198, 2500.0
    m, Lp = rho * A, 20.0
    exact = {"vertical": [n * n * math.pi / (2 * Lp ** 2) * math.sqrt(E * Iv / m) for n in (1, 2, 3)],
             "lateral": [n * n * math.pi / (2 * Lp ** 2) * math.sqrt(E * Il / m) for n in (1, 2, 3)],
             "torsional": [n / (2 * Lp) * math.sqrt(G * J / (rho * (Iv + Il))) for n in (1, 2, 3)]}
    found = {}
    for elements in (10, 20, 40):
        dir_ = out / f"modes-{elements}"
        subprocess.run([binary, "modes", str(ROOT / "scenarios" / "pc-span.toml"), "--count", "40", "--out", str(dir_),
                        "--set", f"bridge.elements_per_span={elements}"], check=True, stdout=subprocess.DEVNULL)
        with open(dir_ / "modes.csv") as f:
            rows = list(csv.DictReader(f))
        for kind in exact:
            found[(kind, elements)] = [float(r["frequency_hz"]) for r in rows if r["kind"] == kind][:3]
    print("| mode | closed form (Hz) | 10 elements | 20 elements | 40 elements | order 20→40 |")
    print("|---|---|---|---|---|---|")
    for kind, values in exact.items():
        for n, f_exact in enumerate(values):
            errs = [found[(kind, e)][n] / f_exact - 1 for e in (10, 20, 40)]
            cells = [f"{found[(kind, e)][n]:.4f} ({100 * err:+.3f} %)" for e, err in zip((10, 20, 40), errs)]
            print(f"| {kind} {n + 1} | {f_exact:.4f} | " + " | ".join(cells) + f" | {math.log2(errs[1] / errs[2]):.2f} |")


if __name__ == "__main__":
    main()
