#!/usr/bin/python3
"""The rooms of app/ and model/ and what each may include (docs/architecture.md, "The rooms").

Every source of app/ and model/ lives in a room (a sub-folder), except the few files named
below that join the rooms, and it includes the project's headers only from the rooms its own
room may see. No room holds more than ten translation units. Prints one line per breach and
exits 1 when there is one; `check_rooms.py ROOT`.
"""
import re
import sys
from pathlib import Path

# Each room, and the rooms of its own layer it may include besides itself. Within model/ the
# track knows no bridge, the bridge no vehicle; within app/ the scenario reader knows no run,
# a run writes no file, and validation and sweeps are two clients of the outputs.
ROOMS = {
    "model/track": [],
    "model/bridge": ["model/track"],
    "model/vehicle": ["model/track", "model/bridge"],
    "app/scenario": [],
    "app/run": ["app/scenario"],
    "app/output": ["app/scenario", "app/run"],
    "app/validate": ["app/scenario", "app/run", "app/output"],
    "app/sweep": ["app/scenario", "app/run", "app/output"],
    "app/calibrate": ["app/scenario", "app/run", "app/output", "app/validate"],
}
# Files at a layer's top, where its rooms meet, and what they may include.
JOINS = {
    "model": ["model/track", "model/bridge", "model/vehicle"],  # the coupled system
    "app": list(r for r in ROOMS if r.startswith("app/")),     # main.cpp, the command
}
MAX_UNITS = 10

INCLUDE = re.compile(r'^\s*#\s*include\s+"((?:app|model)/[^"]+)"', re.MULTILINE)


def room_of(relative: str) -> str:
    """The room (or join) that a path of app/ or model/ belongs to."""
    parts = relative.split("/")
    if len(parts) == 2:
        return parts[0]
    return "/".join(parts[:2])


def breaches(root: Path) -> list[str]:
    found = []
    for layer in ("app", "model"):
        units: dict[str, int] = {}
        for path in sorted((root / layer).rglob("*")):
            if path.suffix not in (".cpp", ".hpp"):
                continue
            relative = path.relative_to(root).as_posix()
            room = room_of(relative)
            if room not in ROOMS and room not in JOINS:
                found.append(f"{relative}: in no room of {layer}/ ({', '.join(r for r in ROOMS if r.startswith(layer))})")
                continue
            if path.suffix == ".cpp":
                units[room] = units.get(room, 0) + 1
            allowed = {room, *(ROOMS.get(room) or JOINS.get(room, []))}
            for included in INCLUDE.findall(path.read_text(encoding="utf-8")):
                other = room_of(included)
                if other.split("/")[0] != layer:
                    continue  # another layer: the compile-time probes (IncludeBoundary.*) hold those
                if other not in allowed:
                    found.append(f"{relative}: includes {included}, but {room}/ may include only "
                                 f"{', '.join(sorted(allowed))}")
        for room, count in units.items():
            if room in ROOMS and count > MAX_UNITS:
                found.append(f"{room}/: {count} translation units, more than {MAX_UNITS}: give it a sub-room")
    return found


def main() -> int:
    root = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    found = breaches(root)
    for line in found:
        print(line)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
