#!/usr/bin/env python3
"""scripts/check_dated_timings.py finds an undated timing and accepts a dated one."""
import importlib.util
import pathlib
import sys
import unittest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "check_dated_timings.py"
spec = importlib.util.spec_from_file_location("check_dated_timings", SCRIPT)
check = importlib.util.module_from_spec(spec)
spec.loader.exec_module(check)


def found(text):
    return [sentence for _, sentence in check.undated_timings(text)]


class DatedTimings(unittest.TestCase):
    def test_an_undated_timing_is_found(self):
        self.assertEqual(found("# Speed\n\nThe main job takes 0.66 s to solve.\n"),
                         ["The main job takes 0.66 s to solve."])

    def test_a_timing_with_date_and_commit_in_its_paragraph_passes(self):
        self.assertEqual(found("# Speed\n\nThe main job takes 0.66 s (2026-12-22, commit fecc7d6).\n"), [])

    def test_a_date_or_a_commit_alone_is_not_enough(self):
        self.assertEqual(len(found("# Speed\n\nIt takes 0.66 s (2026-12-22).\n")), 1)
        self.assertEqual(len(found("# Speed\n\nIt takes 0.66 s (commit fecc7d6).\n")), 1)

    def test_the_section_may_carry_them_for_its_paragraphs(self):
        text = "## Timings (2026-12-22, commit fecc7d6)\n\nIt takes 0.66 s.\n\n| case | wall |\n| a | 1.2 s faster |\n"
        self.assertEqual(found(text), [])
        # ...but not for the next section's
        self.assertEqual(len(found(text + "\n## Other\n\nThis run takes 3 s.\n")), 1)

    def test_commands_with_their_time_and_minutes_are_timings(self):
        self.assertEqual(len(found("```sh\nbuild/monovbi validate   # the analytical cases (≈ 1 s)\n```\n")), 1)
        self.assertEqual(len(found("The study runs in about 8 min.\n")), 1)

    def test_simulated_times_and_units_are_not_timings(self):
        self.assertEqual(found("The peak comes at t ≈ 0.371 s.\n\nA damper of 1e4 N·s/m takes the load.\n"
                               "The run simulates 8.41 s of the crossing, faster trains later.\n"), [])


if __name__ == "__main__":
    sys.exit(unittest.main())
