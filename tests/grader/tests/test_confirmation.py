#!/usr/bin/env python3
"""A rejected case is rendered again, and fails only if the second render confirms it.

evaluate.judge_case with stand-in render and compare steps (no build, no render): which
renders are made, with which seeds, and the verdict each outcome of the second render
gives. The statistics of the confirmation itself (one-sided, same test, same direction,
Sidak over the first's rejections) are tested in test_image_statistics.cpp; its measured
effect on fairness and power is in tests/docs/grader.md and tests/docs/mutants.md.
"""
import pathlib
import sys
import tempfile
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT
from casework import evaluate, manifest as manifest_module  # noqa: E402

ASSIGNMENT = ROOT / "assignments" / "monte-carlo"


def row(z: float, rejected: bool, first_z: float | None = None) -> dict:
    data = {"area": "block (6, 3)", "kind": "block", "rect": [48, 24, 56, 32], "channel": "G",
            "submission": 0.128, "reference": 0.130, "ratio": 0.128 / 0.130, "standardError": 3.6e-4, "z": z,
            "rejected": rejected}
    if first_z is not None:
        data["firstZ"] = first_z
    return data


def comparison(rejected: list, header: dict | None = None, confirmation: dict | None = None) -> dict:
    data = {"passed": not rejected, "tests": 204, "rejectedCount": len(rejected), "criticalZ": 5.5,
            "familyAlpha": 5.6e-5, "submissionUnits": 8, "rejected": rejected,
            "worst": rejected or [row(1.0, False)], "regions": [], "z": [], "header": header or {"spp": 128}}
    if confirmation is not None:
        data["confirmation"] = confirmation
    return data


def confirmation(second_z: float, critical: float = 3.2) -> dict:
    confirmed = second_z < -critical
    return {"confirmed": confirmed, "tests": 1, "confirmedCount": int(confirmed), "criticalZ": critical,
            "confirmAlpha": 0.001, "rows": [row(second_z, confirmed, first_z=-5.9)]}


class Steps:
    """Stand-ins for the grader's render and compare: they record what was asked."""

    def __init__(self, comparisons: list, crash_second: bool = False):
        self.comparisons, self.crash_second = list(comparisons), crash_second
        self.seeds, self.confirm_of = [], []

    def render(self, seed: int, folder: pathlib.Path):
        self.seeds.append(seed)
        if self.crash_second and len(self.seeds) == 2:
            return None, evaluate.failed_run("crashed", "your program was killed: time limit", [])
        return folder / "render.exr", None

    def compare(self, image: pathlib.Path, folder: pathlib.Path, first):
        self.confirm_of.append(first)
        return self.comparisons.pop(0)


class ConfirmationTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.manifest = manifest_module.load(ASSIGNMENT, include_hidden=False)
        cls.case = next(c for c in cls.manifest.cases if c.id == "A2.6-cornell-spheres")

    def judge(self, steps: Steps):
        seeds = (self.manifest.case_seed(7, self.case), self.manifest.confirm_seed(7, self.case))
        with tempfile.TemporaryDirectory() as folder:
            verdict = evaluate.judge_case(self.case, seeds, pathlib.Path(folder), steps.render, steps.compare)
        return verdict, seeds

    def test_a_passing_first_render_is_the_verdict_alone(self):
        steps = Steps([comparison([])])
        verdict, seeds = self.judge(steps)
        self.assertTrue(verdict.passed)
        self.assertEqual(steps.seeds, [seeds[0]])

    def test_a_rejection_the_second_render_does_not_repeat_passes_and_says_why(self):
        steps = Steps([comparison([row(-5.9, True)]), comparison([], confirmation=confirmation(-0.5))])
        verdict, seeds = self.judge(steps)
        self.assertTrue(verdict.passed, verdict.summary)
        self.assertEqual(verdict.kind, "passed")
        self.assertTrue(verdict.summary.startswith("passed on a second render"), verdict.summary)
        self.assertIn("z = -5.9", verdict.summary)
        self.assertEqual(steps.seeds, list(seeds))
        self.assertIsNone(steps.confirm_of[0])
        self.assertEqual(steps.confirm_of[1].name, "comparison.json")  # the first's verdict, for the second
        self.assertFalse(verdict.statistics["confirmation"]["confirmed"])
        self.assertEqual(verdict.statistics["confirmation"]["seed"], str(seeds[1]))

    def test_a_confirmed_rejection_fails_with_both_renders_reported(self):
        steps = Steps([comparison([row(-5.9, True)]), comparison([row(-6.5, True)], confirmation=confirmation(-6.5))])
        verdict, _ = self.judge(steps)
        self.assertFalse(verdict.passed)
        self.assertEqual(verdict.kind, "wrong")
        self.assertTrue(verdict.summary.startswith("FAILED"), verdict.summary)
        self.assertTrue(any(line.startswith("Confirmed by a second render") for line in verdict.details))

    def test_a_second_render_that_crashes_keeps_the_failure(self):
        steps = Steps([comparison([row(-5.9, True)])], crash_second=True)
        verdict, _ = self.judge(steps)
        self.assertFalse(verdict.passed)
        self.assertIn("did not finish", verdict.details[-1])

    def test_a_second_render_the_grader_refuses_keeps_the_failure(self):
        refused = {"passed": False, "imageProblems": ["render.exr has 3 NaN values (first at pixel (1, 2) G)"],
                   "header": {}}
        verdict, _ = self.judge(Steps([comparison([row(-5.9, True)]), refused]))
        self.assertFalse(verdict.passed)
        self.assertIn("NaN", verdict.details[-1])

    def test_not_implemented_is_never_rendered_twice(self):
        steps = Steps([comparison([row(-50.0, True)], header={"notImplemented": "A2.6", "spp": 128})])
        verdict, _ = self.judge(steps)
        self.assertEqual(verdict.kind, "not implemented")
        self.assertEqual(len(steps.seeds), 1)

    def test_a_case_on_a_private_variant_says_where_and_which_way_but_no_value(self):
        import dataclasses
        private = dataclasses.replace(self.case, shown_as="cornell-spheres.photon")
        for outcome in ([comparison([row(-5.9, True)]), comparison([row(-6.5, True)], confirmation=confirmation(-6.5))],
                        [comparison([row(-5.9, True)]), comparison([], confirmation=confirmation(-0.5))]):
            with tempfile.TemporaryDirectory() as folder:
                steps = Steps(outcome)
                verdict = evaluate.judge_case(private, (1, 2), pathlib.Path(folder), steps.render, steps.compare)
            words = "\n".join([verdict.summary] + verdict.details)
            self.assertNotIn("0.13", words)  # the reference's value (and yours, 0.128)
            self.assertNotIn("z = ", words)
            self.assertNotIn("%", words)
            if not verdict.passed:
                self.assertIn("Block: block (6, 3) (pixels 48-55, 24-31), G: too dark", words)

    def test_a_copy_of_the_reference_scores_0_and_is_never_rendered_twice(self):
        copy = comparison([])
        copy.update(passed=False, tooClose=True, meanSquaredBlockZ=3e-13, closenessTests=192, replayFloor=0.1)
        steps = Steps([copy])
        verdict, _ = self.judge(steps)
        self.assertFalse(verdict.passed)
        self.assertEqual(verdict.kind, "too close")
        self.assertIn("copy of the reference image", verdict.summary)
        self.assertIn("3e-13 over 192 block tests", verdict.summary)
        self.assertEqual(len(steps.seeds), 1)

    def test_a_task_s_unit_test_points_need_one_of_its_own_visible_image_cases_passed(self):
        import unit_tests

        def entry(score=1.0):
            return {"score": score, "passed": score == 1.0, "output": "passed: all 3 unit tests of A2.6",
                    "extra_data": {}}
        cases = {c.id: c for c in self.manifest.cases}
        own, end_to_end = cases["A2.6-cornell-spheres"], cases["A2-end-to-end"]
        forged = entry()  # a stub (or a replay) with a report that says all passed
        unit_tests.withhold_without_an_image(forged, "A2.6", {own.id: (own, "not implemented"),
                                                              end_to_end.id: (end_to_end, "passed")})
        self.assertEqual((forged["score"], forged["passed"], forged["extra_data"]["withheld"]), (0.0, False, 1.0))
        self.assertIn("none did (A2.6-cornell-spheres: not implemented)", forged["output"])
        kept = entry()
        unit_tests.withhold_without_an_image(kept, "A2.6", {own.id: (own, "passed")})
        self.assertEqual(kept["score"], 1.0)
        alone = entry()  # none of the task's image cases graded in this run (--cases): nothing to go by
        unit_tests.withhold_without_an_image(alone, "A2.6", {end_to_end.id: (end_to_end, "wrong")})
        self.assertEqual(alone["score"], 1.0)

    def test_the_second_seed_is_fresh_fixed_and_not_a_reference_seed(self):
        for grading_seed in (1, 7, 1000102):
            first = self.manifest.case_seed(grading_seed, self.case)
            second = self.manifest.confirm_seed(grading_seed, self.case)
            self.assertNotEqual(first, second)
            self.assertEqual(second, self.manifest.confirm_seed(grading_seed, self.case))
            self.assertLess(second, manifest_module.REFERENCE_SEED_BASE)


if __name__ == "__main__":
    unittest.main()
