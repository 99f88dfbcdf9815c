#!/usr/bin/python3
"""Checks the trend report's verdicts and numbers against the expected ones.

    /usr/bin/python3 validation/jiaoxin/check_verdicts.py OUT/verdicts.json EXPECTED.json

EXPECTED (validation/jiaoxin/quick_verdicts.json for run_studies.sh --quick) holds, per
claim, the verdict and the numbers behind it. A verdict must match exactly; a number within
`relative_tolerance` of EXPECTED's top level (1e-6). The runs are deterministic and the
sweep tables keep every digit, so the tolerance only has to cover round-off between
compilers and machines (≈ 1e-12, amplified in the slopes and differences); any change of
the physics, of a default or of the studies' settings moves them by far more (the
defaults' own error is 0.27 %). Updating on purpose: rerun
`validation/jiaoxin/run_studies.sh --quick OUT`, check the report, and copy OUT/verdicts.json
into EXPECTED's "claims" with the commit that changed it. Exit 1 on any difference.
"""
import json
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    found = json.load(open(sys.argv[1]))
    expected = json.load(open(sys.argv[2]))
    tolerance = expected["relative_tolerance"]
    failures = []
    for claim, numbers in expected["claims"].items():
        if claim not in found:
            failures.append(f"claim {claim}: missing")
            continue
        for key, want in numbers.items():
            got = found[claim].get(key)
            if isinstance(want, str):
                if got != want:
                    failures.append(f"claim {claim}: {key} is {got!r}, expected {want!r}")
            elif got is None or abs(got - want) > tolerance * max(abs(want), 1e-12):
                failures.append(f"claim {claim}: {key} = {got}, expected {want} (relative tolerance {tolerance:g})")
    for line in failures:
        print(line, file=sys.stderr)
    print(f"{sum(len(n) for n in expected['claims'].values())} verdicts and numbers checked, {len(failures)} differ")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
