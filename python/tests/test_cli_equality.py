"""The module's runs equal the command's bit for bit: history and tyres printed as the CLI
prints them equal its CSV text, and the summary equals summary.json (but for the wall time),
provenance included."""

import sys

from cli_support import ROOT, cli_run, same_text, without_wall_time

import monovbi

CASES = [
    ("scenarios/yang-yau.toml", []),
    # A short monorail case: the main job's first 0.3 s, tyres included.
    ("scenarios/jiaoxin.toml", ["output.duration=0.3"]),
]

failures = []
for scenario, sets in CASES:
    history, tyres, summary = cli_run(scenario, *sets)
    result = monovbi.run(monovbi.load(scenario, overrides=sets))
    problems = [same_text(result.history, history, "%.10g")]
    if tyres is not None:
        problems.append(same_text(result.tyres, tyres, "%.8g"))
    elif result.tyres:
        problems.append("tyres: the module has them, the command wrote no tyres.csv")
    if without_wall_time(result.summary) != without_wall_time(summary):
        problems.append("summary differs from summary.json")
    if result.counters["steps"] != summary["solver"]["steps"] or result.counters["name"] != summary["solver"]["name"]:
        problems.append("counters differ from summary.json's solver")
    if result.time is not result.history["t"]:
        problems.append("time is not history['t']")
    problems = [p for p in problems if p]
    print(f"{scenario} {' '.join(sets)}: {len(result.time)} rows, {len(result.history)} columns: "
          f"{'; '.join(problems) or 'identical'}")
    failures += problems

# The same keys given as a dict (typed values) and as --set text.
typed = monovbi.run(monovbi.load("scenarios/yang-yau.toml", overrides={"vehicle.speed_kmh": 80, "solver.dt": 1e-3}))
text = monovbi.run(monovbi.load("scenarios/yang-yau.toml", overrides=["vehicle.speed_kmh=80", "solver.dt=1e-3"]))
if typed.history["span1.mid.uz"].tolist() != text.history["span1.mid.uz"].tolist():
    failures.append("typed overrides differ from --set text")

# A dict of the file's tables is the same scenario.
import tomllib  # noqa: E402

with open(ROOT / "scenarios" / "jiaoxin.toml", "rb") as f:
    tables = tomllib.load(f)
from_dict = monovbi.run(monovbi.load(tables, overrides={"output.duration": 0.3}))
from_file = monovbi.run(monovbi.load("scenarios/jiaoxin.toml", overrides={"output.duration": 0.3}))
if any(from_dict.history[c].tolist() != from_file.history[c].tolist() for c in from_file.history):
    failures.append("the scenario as a dict runs otherwise than from its file")
# Its provenance names no file, and hashes the tables instead.
dict_provenance, file_provenance = from_dict.summary["provenance"], from_file.summary["provenance"]
if dict_provenance["scenario_file"] is not None or len(dict_provenance["scenario_fnv1a64"]) != 16:
    failures.append(f"a dict's provenance: {dict_provenance}")
if (dict_provenance["overrides"] != ["output.duration=0.3"]
        or {k: v for k, v in dict_provenance.items() if k not in ("scenario_file", "scenario_fnv1a64")}
        != {k: v for k, v in file_provenance.items() if k not in ("scenario_file", "scenario_fnv1a64")}):
    failures.append("a dict's provenance differs from its file's beyond the file and its hash")

# run(solver=...) is --solver.
history, _, summary = cli_run("scenarios/yang-yau.toml", "solver.name=newmark")
result = monovbi.run(monovbi.load("scenarios/yang-yau.toml"), solver="newmark")
if problem := same_text(result.history, history, "%.10g"):
    failures.append(f"solver=newmark: {problem}")

sys.exit("FAILED: " + "; ".join(failures) if failures else 0)
