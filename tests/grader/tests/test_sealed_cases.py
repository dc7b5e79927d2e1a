#!/usr/bin/env python3
"""sealed_cases.py: a case graded by a program that holds the reference's code shows its
verdict in the grader's words only (no value, row or text the program made), and none of
its pictures; the submission's own program's pictures take their place."""
import pathlib
import sys
import tempfile
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
import sealed_cases  # noqa: E402
from casework import evaluate  # noqa: E402

# A render's comparison in which the program chose every value it could: its rows' numbers,
# its header's free text. None of it may reach the student.
SECRET = "7f454c46020101"  # what a dump of an object file would begin with, in hex


def comparison(passed: bool, **extra) -> dict:
    row = {"area": "ceiling", "kind": "region", "rect": [13, 0, 51, 5], "channel": "G", "submission": 0.0731,
           "reference": 0.0730, "ratio": 1.001, "standardError": 3e-4, "z": 0.3, "rejected": not passed}
    data = {"passed": passed, "tests": 204, "rejectedCount": 0 if passed else 9, "criticalZ": 5.14,
            "familyAlpha": 5.6e-5, "submissionUnits": 256, "meanSquaredBlockZ": 0.97,
            "closenessTests": 192, "rejected": [] if passed else [row], "worst": [row], "regions": [row],
            "header": {"spp": 256, "notImplemented": f"A1.3 {SECRET}", "buildId": SECRET, "seed": SECRET}}
    data.update(extra)
    return data


class SealedCaseTests(unittest.TestCase):
    def verdict(self, data: dict):
        return evaluate.judge(data, ("A1.1",), 256)

    def test_the_words_are_the_grader_s_and_name_no_value_of_the_image(self):
        for data in (comparison(True), comparison(False),
                     comparison(False, tooClose=True, meanSquaredBlockZ=1.1e-7, replayFloor=0.1),
                     {"passed": False, "imageProblems": [f"render.exr is {SECRET}x1, expected 64x64"], "header": {}}):
            verdict = self.verdict(data)
            text = sealed_cases.sealed_summary(verdict)
            with self.subTest(kind=verdict.kind):
                self.assertNotIn(SECRET, text)
                self.assertNotIn("0.0731", text)  # the render's own value, in the unsealed rows
                self.assertNotIn("yours", text)
                kept = sealed_cases.sealed_statistics(verdict.statistics)
                self.assertEqual(set(kept) - {"tests", "rejectedCount", "criticalZ", "familyAlpha", "submissionUnits"},
                                 set())
        self.assertIn("9 of 204 tests rejected", sealed_cases.sealed_summary(self.verdict(comparison(False))))

    def test_the_pictures_are_withdrawn_and_the_own_program_s_shown(self):
        with tempfile.TemporaryDirectory() as folder:
            case = pathlib.Path(folder)
            (case / "confirmation").mkdir()
            (case / "own").mkdir()
            for name in sealed_cases.RENDER_PICTURES:
                (case / name).write_text("sealed")
                (case / "confirmation" / name).write_text("sealed")
                (case / "own" / name).write_text("own")
            (case / "reference.png").write_text("reference")
            sealed_cases.withdraw_pictures(case)
            self.assertEqual(sorted(p.name for p in case.glob("*.png")), ["reference.png"])
            self.assertEqual(list((case / "confirmation").glob("*.png")), [])
            sealed_cases.show_own_pictures(case)
            for name in sealed_cases.RENDER_PICTURES:
                self.assertEqual((case / name).read_text(), "own")


if __name__ == "__main__":
    unittest.main()
