#!/usr/bin/python3
"""check_rooms.py finds each kind of breach and passes a tree that has none."""
import subprocess
import sys
import tempfile
from pathlib import Path

CHECK = Path(__file__).with_name("check_rooms.py")


def run(files: dict[str, str]) -> tuple[int, str]:
    with tempfile.TemporaryDirectory() as root:
        for name, text in files.items():
            path = Path(root) / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
        done = subprocess.run([sys.executable, str(CHECK), root], capture_output=True, text=True)
        return done.returncode, done.stdout


CLEAN = {
    "model/track/alignment.hpp": "#pragma once\n",
    "model/bridge/bridge.hpp": '#include "model/track/alignment.hpp"\n',
    "model/vehicle/vehicle.hpp": '#include "model/bridge/bridge.hpp"\n',
    "model/coupled_system.hpp": '#include "model/vehicle/vehicle.hpp"\n',
    "app/scenario/scenario.hpp": '#include "model/bridge/bridge.hpp"\n',
    "app/run/simulation.hpp": '#include "app/scenario/scenario.hpp"\n',
    "app/main.cpp": '#include "app/run/simulation.hpp"\n',
}
CASES = {
    "a track header that includes the bridge": (
        {"model/track/alignment.hpp": '#include "model/bridge/bridge.hpp"\n'}, "model/track/alignment.hpp: includes"),
    "the scenario reader including a run": (
        {"app/scenario/scenario.cpp": '  #  include "app/run/simulation.hpp"\n'}, "app/scenario/scenario.cpp: includes"),
    "a source in no room": ({"app/misc/helper.cpp": ""}, "app/misc/helper.cpp: in no room"),
    "a room of eleven units": (
        {f"model/track/unit{k}.cpp": "" for k in range(11)}, "model/track/: 11 translation units"),
}


def main() -> int:
    failures = []
    status, out = run(CLEAN)
    if status != 0 or out:
        failures.append(f"a clean tree was refused: {out.strip()}")
    for name, (extra, expected) in CASES.items():
        status, out = run({**CLEAN, **extra})
        if status != 1 or expected not in out:
            failures.append(f"{name}: exit {status}, printed {out.strip()!r}, expected {expected!r}")
    for line in failures:
        print(line)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
