#!/usr/bin/python3
"""What forward sensitivities cost: the main job with --solver ida, plain and with the
sensitivities to 1, 3 and 6 keys under both IDAS correctors, and by finite differences.

    /usr/bin/python3 benchmarks/sensitivity_cost.py [--binary build/monovbi] [--repeats 5]

Each repeat runs every setting once, in order (round robin), so that a drift of the machine's
speed shows in all of them. Prints a Markdown table of the medians: the solve phase
(summary.json solver.wall_s, which for finite differences is the sum over its reruns' own
solve phases, read from the one process's wall time instead) and the whole process, each as a
ratio to the plain run, with the steps and the neighbours' residual evaluations.
"""
import argparse
import json
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
KEYS = ["vehicle.parameters.bogie_mass", "bridge.damping.ratio", "bridge.section.E",
        "bridge.section.mass_per_length", "vehicle.parameters.air_vertical_stiffness",
        "vehicle.parameters.guide_stiffness"]


def settings():
    rows = [("plain", [])]
    for count in (1, 3, 6):
        for corrector in ("staggered", "simultaneous"):
            rows.append((f"{count} key{'s' if count > 1 else ''}, {corrector}",
                         ["--sensitivities", ",".join(KEYS[:count]), "--set",
                          f'solver.sensitivity_corrector="{corrector}"']))
    rows.append(("1 key, staggered, out of the error test",
                 ["--sensitivities", KEYS[0], "--set", "solver.sensitivity_error_control=false"]))
    rows.append(("1 key, finite differences (5 runs)", ["--sensitivities", KEYS[0], "--finite-differences"]))
    return rows


def run(binary, scenario, extra, out):
    start = time.perf_counter()
    subprocess.run([binary, "run", scenario, "--solver", "ida", "--quiet", "--out", out, *extra], check=True)
    process = time.perf_counter() - start
    summary = json.loads((Path(out) / "summary.json").read_text())
    return summary["solver"], process


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", default=str(ROOT / "build" / "monovbi"))
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "jiaoxin.toml"))
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    table = settings()
    solve = {name: [] for name, _ in table}
    process = {name: [] for name, _ in table}
    counters = {}
    with tempfile.TemporaryDirectory() as scratch:
        for _ in range(args.repeats):
            for name, extra in table:
                solver, seconds = run(args.binary, args.scenario, extra, f"{scratch}/run")
                solve[name].append(solver["wall_s"])
                process[name].append(seconds)
                counters.setdefault(name, solver)
    base_solve, base_process = statistics.median(solve["plain"]), statistics.median(process["plain"])
    print("| setting | solve (s) | ÷ plain | process (s) | ÷ plain | steps | sensitivity residuals |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, _ in table:
        s, p = statistics.median(solve[name]), statistics.median(process[name])
        fd = "finite" in name
        c = counters[name]
        print(f"| {name} | {'–' if fd else f'{s:.3f}'} | {'–' if fd else f'{s / base_solve:.2f}'} | {p:.3f} | "
              f"{p / base_process:.2f} | {c['steps'] if not fd else '–'} | {c.get('sensitivity_residuals', 0)} |")


if __name__ == "__main__":
    main()
