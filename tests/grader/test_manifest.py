#!/usr/bin/env python3
"""The manifest's views and alsoRuns, and the blame hint they drive (no build, no render).

    python3 test_manifest.py

A case built on a debug view (`"view"` of a photon render) runs one task's functions only;
`alsoRuns` names the task whose code a case runs besides its own. Both are checked when the
manifest is read, and the hint of a failed case must point at the task that has the bug:
at A1.3 when A1.3's own case fails too, and at nothing else when it does not.
"""
from __future__ import annotations

import json
import pathlib
import shutil
import sys
import tempfile
import unittest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "skeleton" / "grading"))
from casework import manifest as manifest_module  # noqa: E402
from casework.results import Results  # noqa: E402
import grading_run  # noqa: E402
import submission_build  # noqa: E402

ASSIGNMENT = ROOT / "assignments" / "monte-carlo"


class EditedManifest:
    """A copy of the assignment's manifest (and its scenes), edited by `change`, to load."""

    def __init__(self, change):
        self.folder = pathlib.Path(tempfile.mkdtemp(prefix="caustic-manifest-"))
        shutil.copytree(ASSIGNMENT / "scenes", self.folder / "scenes")
        data = json.loads((ASSIGNMENT / "grading.json").read_text())
        data.pop("include")
        change(data)
        (self.folder / "grading.json").write_text(json.dumps(data))

    def __enter__(self):
        return self.folder

    def __exit__(self, *exc):
        shutil.rmtree(self.folder, ignore_errors=True)


class ViewTests(unittest.TestCase):
    def test_the_shipped_manifest_isolates_the_tasks_that_share_a_file(self):
        cases = {c.id: c for c in manifest_module.load(ASSIGNMENT).cases}
        self.assertEqual(cases["A1.3-direct-light"].render.photon.get("view"), "direct")
        self.assertEqual(cases["A2.2-global-map"].render.photon.get("view"), "radiance-estimate")
        self.assertEqual(cases["A2.3-glass-caustic"].render.photon.get("view"), "caustics")
        self.assertIn("--view", cases["A2.4-radiance-estimate"].render.trace_arguments(1))
        for case in cases.values():
            if "A1.5" in case.tasks and case.build == "task":
                self.assertEqual(case.also_runs, ("A1.3",), case.id)

    def assert_refused(self, change, *words: str):
        with EditedManifest(change) as folder, self.assertRaises(manifest_module.ManifestError) as caught:
            manifest_module.load(folder)
        for word in ("grading.json",) + words:
            self.assertIn(word, str(caught.exception))

    def test_a_view_that_is_not_an_estimate_is_refused_naming_the_file(self):
        def dots(data):
            data["renders"]["cornell-box.estimate"]["view"] = "global-photons"
        self.assert_refused(dots, "view must be one of")

    def test_a_view_on_a_path_traced_render_is_refused(self):
        def on_path(data):
            data["renders"]["cornell-box.path"]["view"] = "direct"
        self.assert_refused(on_path, "photon mapping only")

    def test_also_runs_may_not_name_the_case_s_own_task(self):
        def own(data):
            next(c for c in data["testCases"] if c["id"] == "A1.5-diffuse-box")["alsoRuns"] = ["A1.5"]
        self.assert_refused(own, "alsoRuns")


class BlameHintTests(unittest.TestCase):
    def hints(self, failed: set[str], split: bool = False) -> dict[str, str]:
        """The hint each case's output gets when the cases in `failed` are the ones that failed;
        `split`: whether the alsoRuns cases' programs took those tasks' functions from the reference."""
        manifest = manifest_module.load(ASSIGNMENT, include_hidden=False)
        student = submission_build.StudentFiles.read(ROOT / "skeleton")
        with tempfile.TemporaryDirectory() as scratch:
            results = Results(pathlib.Path(scratch) / "results.json", gradescope=False, extra={})
            done = {}
            for case in manifest.cases:
                kind = "wrong" if case.id in failed else "passed"
                results.add(case.title, 0, case.points, kind == "passed", "verdict", case.visibility, {})
                done[case.id] = (case, kind, split and bool(case.also_runs))
            grading_run._blame_hints(manifest, done, results, student)
            return {case.id: test["output"].partition("Hint: ")[2]
                    for case, test in zip(manifest.cases, results.tests)}

    def test_an_a1_3_bug_is_blamed_on_a1_3_in_a1_5_s_cases(self):
        hints = self.hints({"A1.3-direct-light", "A1.5-diffuse-box", "A1.5-glass-caustic"})
        self.assertIn("fix A1.3 first", hints["A1.5-diffuse-box"])
        self.assertIn("material.cpp", hints["A1.5-diffuse-box"])
        self.assertEqual(hints["A1.3-direct-light"], "")

    def test_no_hint_blames_a1_3_where_a1_5_s_program_had_the_reference_s_a1_3_functions(self):
        # Then A1.5's failure is A1.5's own (the split link is the usual case; the hint is
        # for the fallback where the link failed).
        hints = self.hints({"A1.3-direct-light", "A1.5-diffuse-box"}, split=True)
        self.assertEqual(hints["A1.5-diffuse-box"], "")

    def test_an_a1_5_bug_alone_gets_no_hint_pointing_elsewhere(self):
        hints = self.hints({"A1.5-diffuse-box", "A1.5-glass-caustic"})
        self.assertEqual(hints["A1.5-diffuse-box"], "")
        self.assertEqual(hints["A1.5-glass-caustic"], "")

    def test_an_end_to_end_failure_points_at_the_failed_per_task_case(self):
        hints = self.hints({"A2.4-radiance-estimate", "A2-end-to-end"})
        self.assertIn("A2.4", hints["A2-end-to-end"])


if __name__ == "__main__":
    unittest.main()
