#!/usr/bin/env python3
"""Every wall-clock timing quoted in the README and the docs carries its date and commit.

A timing is a sentence with a number in a time unit (µs, ms, s, min, h) that speaks of cost
("takes", "took", "wall", "faster", "slower", "real time", …), a shell comment giving a
command's time ("# … (≈ 1 s)"), or a time in minutes or hours ("about 8 min"). It is dated when its paragraph, or the section it stands in
(from its heading to the next), names a date (YYYY-MM-DD) and a commit (7–12 hex digits, with
at least one digit and one letter among them: a short hash of letters only is given longer).
Absolute times drift with the machine and the code, so an undated one cannot be checked again.

Usage: check_dated_timings.py [ROOT]   (exit 1, listing each undated timing, if any)
"""
import pathlib
import re
import sys

TIME = re.compile(r"(?<![\w.])\d[\d ,.]*\s?(?:µs|ms|min|minutes?|seconds?|s|h|hours?)\b(?!/)")
COST = re.compile(r"\bwall\b|\btakes?\b|\btook\b|\bfaster\b|\bslower\b|real time|solve time|run time|"
                  r"\bruntime\b|per case|speed-up|\bcosts?\b|\bin about\b", re.I)
COMMAND_TIME = re.compile(r"#.*\(≈ ?\d[\d.]*\s?(?:s|min|h)\b")
# Minutes and hours are wall times: no run here simulates that long.
LONG_TIME = re.compile(r"(?:about|≈|takes|took) ?\d[\d.–-]* ?(?:min|minutes|h|hours)\b")
SIMULATED = re.compile(r"\bt [=≈<>≤≥] ?\d|simulat|duration|transient")
DATE = re.compile(r"\b20\d\d-\d\d-\d\d\b")
COMMIT = re.compile(r"\b(?=[0-9a-f]*\d)(?=[0-9a-f]*[a-f])[0-9a-f]{7,12}\b")


def documents(root):
    yield root / "README.md"
    yield from sorted((root / "docs").glob("*.md"))
    yield from sorted(p for p in root.glob("*/README.md"))


def undated_timings(text):
    """(heading, sentence) of every timing whose paragraph and section lack a date or a commit."""
    for section in re.split(r"(?m)^(?=#{1,6} )", text):
        heading = section.split("\n", 1)[0]
        section_dated = DATE.search(section) and COMMIT.search(section)
        for paragraph in re.split(r"\n\s*\n", section):
            if section_dated or (DATE.search(paragraph) and COMMIT.search(paragraph)):
                continue
            for line in paragraph.split("\n"):
                for sentence in re.split(r"(?<=[.;])\s", line):
                    cost = TIME.search(sentence) and COST.search(sentence) and not SIMULATED.search(sentence)
                    if cost or COMMAND_TIME.search(sentence) or LONG_TIME.search(sentence):
                        yield heading, sentence.strip()


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    found = 0
    for path in documents(root):
        if not path.exists():
            continue
        for heading, sentence in undated_timings(path.read_text(encoding="utf-8")):
            found += 1
            print(f"{path.relative_to(root)}: under \"{heading.lstrip('# ')[:60]}\": no date and commit for: {sentence[:160]}")
    if found:
        print(f"{found} timing(s) without a date and a commit: add them to the paragraph or its section "
              "(\"measured YYYY-MM-DD at commit abc1234\"), or re-measure", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
