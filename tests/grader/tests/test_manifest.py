#!/usr/bin/env python3
"""The manifest's tasks and views, and the blame hint of the end-to-end cases (no build, no render).

    python3 test_manifest.py

Every student file holds one task, so a per-task case (the task's files over the
reference's) runs no other task's code; a case built on a debug view (`"view"` of a photon
render) measures one part of the photon image with less noise. Views are checked when the
manifest is read. A per-task case's failure is its own task's, so only the end-to-end cases
get a hint: the failed per-task cases of their tasks, or, when none failed, the files'
interplay.
"""
from __future__ import annotations

import json
import pathlib
import shutil
import sys
import tempfile
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT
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
    def test_every_task_of_a_per_task_case_has_files_of_its_own(self):
        student = submission_build.StudentFiles.read(ROOT / "skeleton")
        for file, tasks in student.tasks.items():
            self.assertEqual(len(tasks), 1, f"student-files.txt: {file} holds {tasks}; one task per file")
        for case in manifest_module.load(ASSIGNMENT).cases:
            if case.build == "task":
                self.assertEqual(len(case.tasks), 1, case.id)

    def test_the_shipped_manifest_grades_the_photon_tasks_on_their_views(self):
        cases = {c.id: c for c in manifest_module.load(ASSIGNMENT).cases}
        self.assertEqual(cases["A1.3-direct-light"].render.photon.get("view"), "direct")
        self.assertEqual(cases["A2.2-global-map"].render.photon.get("view"), "radiance-estimate")
        self.assertEqual(cases["A2.3-glass-caustic"].render.photon.get("view"), "caustics")
        self.assertIn("--view", cases["A2.4-radiance-estimate"].render.trace_arguments(1))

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


class HiddenOutcomeTests(unittest.TestCase):
    """In what students see, nothing tells how a hidden or later case went."""

    def test_a_visible_hint_does_not_count_a_hidden_cases_failure(self):
        hints = BlameHintTests.hints(self, {"A2.4-glass-caustic", "A2-end-to-end"}, include_hidden=True)
        self.assertNotIn("A2.4", hints["A2-end-to-end"])
        self.assertIn("Every visible per-task case", hints["A2-end-to-end"])

    def test_the_gradescope_score_line_counts_visible_cases_only(self):
        with tempfile.TemporaryDirectory() as scratch:
            def document(gradescope: bool) -> dict:
                results = Results(pathlib.Path(scratch) / "results.json", gradescope=gradescope, extra={})
                results.add("A1.1 visible", 6, 6, True, "passed", "visible", {})
                results.add("A1.4 later", 0, 4, False, "FAILED: 3 tests rejected\nBlock ...", "after_due_date", {})
                results.add("A2.4 hidden", 0, 4, False, "FAILED", "hidden", {})
                results.complete = True  # as the grading sets it after its last case
                return results.document()
            shown = document(gradescope=True)
            self.assertEqual(shown["output"].splitlines()[0],
                             "Visible test cases: 6 of 6 points. Another 8 points are graded in cases shown later.")
            self.assertEqual(shown["tests"][1]["output"], "FAILED: 3 tests rejected")  # the verdict line only
            self.assertEqual(document(gradescope=False)["output"].splitlines()[0], "Score 6 of 14.")

    def test_an_unfinished_grading_says_so_before_its_score(self):
        with tempfile.TemporaryDirectory() as scratch:
            results = Results(pathlib.Path(scratch) / "results.json", gradescope=True, extra={})
            results.add("A1.1 visible", 6, 6, True, "passed", "visible", {})
            self.assertTrue(results.document()["output"].startswith("NOT COMPLETE: the grading is still running"))
            self.assertFalse(results.document()["extra_data"]["complete"])
            results.interrupted = "trace was ended from outside the sandbox twice"
            document = results.document()
            self.assertTrue(document["output"].startswith("NOT COMPLETE: the grader was interrupted (trace was ended"))
            self.assertEqual(document["extra_data"]["interrupted"], results.interrupted)


class PrivateVariantTests(unittest.TestCase):
    """A visible render with a private variant is judged on the variant, by the grader only."""

    def test_the_grader_judges_those_visible_cases_on_the_variant_and_the_self_check_on_the_scene(self):
        graded = {c.id: c for c in manifest_module.load(ASSIGNMENT).cases}
        shipped = {c.id: c for c in manifest_module.load(ASSIGNMENT, include_hidden=False).cases}
        on_variant = [c for c in graded.values() if c.on_private_variant]
        self.assertGreaterEqual(sum(c.points for c in on_variant), 50)
        for case in on_variant:
            self.assertEqual(case.visibility, "visible")
            self.assertTrue(case.render.hidden, case.id)
            self.assertEqual(shipped[case.id].render.id, case.shown_as)
            self.assertFalse(shipped[case.id].on_private_variant)
            public = shipped[case.id].render
            self.assertNotEqual(case.render.scene.read_bytes(), public.scene.read_bytes())
            self.assertEqual((case.render.method, case.render.spp, case.render.passes, case.render.photon),
                             (public.method, public.spp, public.passes, public.photon), case.id)

    def test_every_visible_render_has_a_private_variant(self):
        # A visible case judged on a shipped scene is one a student can pass by writing the
        # shipped reference back (tests/docs/hostile-submissions.md): a new visible render
        # ships with its variant ("Add a test case", step 6 of tests/INSTRUCTOR-NOTES.md).
        cases = manifest_module.load(ASSIGNMENT).cases
        self.assertEqual(sorted({c.render.id for c in cases if c.visibility == "visible" and not c.on_private_variant}),
                         [], "visible renders without a private variant")

    def edited(self, change):
        folder = pathlib.Path(tempfile.mkdtemp(prefix="caustic-variants-"))
        self.addCleanup(shutil.rmtree, folder, True)
        shutil.copytree(ASSIGNMENT / "scenes", folder / "scenes")
        shutil.copytree(ROOT / "tests" / "grader" / "hidden" / "scenes", folder / "hidden" / "scenes")
        data = json.loads((ASSIGNMENT / "grading.json").read_text())
        data["include"] = "hidden/test-cases.json"
        (folder / "grading.json").write_text(json.dumps(data))
        hidden = json.loads((ROOT / "tests" / "grader" / "hidden" / "test-cases.json").read_text())
        change(hidden)
        (folder / "hidden" / "test-cases.json").write_text(json.dumps(hidden))
        return folder

    def assert_refused(self, change, *words: str):
        with self.assertRaises(manifest_module.ManifestError) as refused:
            manifest_module.load(self.edited(change))
        message = str(refused.exception)
        self.assertIn("test-cases.json", message)
        for word in words:
            self.assertIn(word, message)

    def test_a_variant_rendered_otherwise_is_refused_naming_what_differs(self):
        def more_samples(hidden):
            hidden["renders"]["cornell-box-private.path"]["spp"] = 512
        self.assert_refused(more_samples, "cornell-box.path", "cornell-box-private.path", "spp")

    def test_a_variant_must_be_the_hidden_files_own_render(self):
        def public_as_variant(hidden):
            hidden["privateVariants"]["cornell-box.path"] = "glass-block.path"
        self.assert_refused(public_as_variant, "glass-block.path", "not a render defined in this file")

    def test_a_variant_stands_for_a_visible_render(self):
        def unknown(hidden):
            hidden["privateVariants"]["no-such.path"] = hidden["privateVariants"].pop("cornell-box.path")
        self.assert_refused(unknown, "no-such.path", "not a render of the visible grading.json")


class UnknownKeyTests(unittest.TestCase):
    """A misspelt key is refused with its name and the known ones, at every level."""

    def assert_refused(self, change, key: str):
        with EditedManifest(change) as folder, self.assertRaises(manifest_module.ManifestError) as caught:
            manifest_module.load(folder)
        message = str(caught.exception)
        self.assertIn("grading.json", message)
        self.assertIn(f"unknown key(s) ['{key}']", message)
        self.assertIn("known:", message)

    def test_a_misspelt_top_level_key(self):
        self.assert_refused(lambda data: data.update(familyAlfa=0.5), "familyAlfa")

    def test_a_misspelt_key_of_a_test_case(self):
        self.assert_refused(lambda data: data["testCases"][0].update(pointz=3), "pointz")

    def test_a_misspelt_default(self):
        self.assert_refused(lambda data: data["defaults"].update(timeLimitSecond=5), "timeLimitSecond")

    def test_a_misspelt_reference_setting(self):
        self.assert_refused(lambda data: data["references"]["photon"].update(pases=4), "pases")

    def test_a_misspelt_render_setting(self):
        self.assert_refused(lambda data: data["renders"]["cornell-box.path"].update(sppp=4), "sppp")

    def test_comments_are_allowed_everywhere(self):
        def comment_everywhere(data):
            data["defaults"]["comment"] = "c"
            data["testCases"][0]["comment"] = "c"
            data["renders"]["cornell-box.path"]["comment"] = "c"
        with EditedManifest(comment_everywhere) as folder:
            self.assertTrue(manifest_module.load(folder).cases)


class BlameHintTests(unittest.TestCase):
    def hints(self, failed: set[str], include_hidden: bool = False) -> dict[str, str]:
        """The hint each case's output gets when the cases in `failed` are the ones that failed."""
        manifest = manifest_module.load(ASSIGNMENT, include_hidden=include_hidden)
        with tempfile.TemporaryDirectory() as scratch:
            results = Results(pathlib.Path(scratch) / "results.json", gradescope=False, extra={})
            done = {}
            for case in manifest.cases:
                kind = "wrong" if case.id in failed else "passed"
                results.add(case.title, 0, case.points, kind == "passed", "verdict", case.visibility, {})
                done[case.id] = (case, kind)
            grading_run._blame_hints(manifest, done, results)
            return {case.id: test["output"].partition("Hint: ")[2]
                    for case, test in zip(manifest.cases, results.tests)}

    def test_a_per_task_case_gets_no_hint_pointing_at_another_task(self):
        # An A1.3 bug lives in direct_lighting.cpp, which A1.5's cases take from the reference.
        hints = self.hints({"A1.3-direct-light", "A1.5-diffuse-box", "A1.5-glass-caustic"})
        for case_id in ("A1.3-direct-light", "A1.5-diffuse-box", "A1.5-glass-caustic"):
            self.assertEqual(hints[case_id], "", case_id)

    def test_an_end_to_end_failure_points_at_the_failed_per_task_case(self):
        hints = self.hints({"A2.4-radiance-estimate", "A2-end-to-end"})
        self.assertIn("A2.4", hints["A2-end-to-end"])
        self.assertNotIn("A2.5", hints["A2-end-to-end"])

    def test_an_end_to_end_failure_alone_points_at_the_files_together(self):
        hints = self.hints({"A1-end-to-end"})
        self.assertIn("work together", hints["A1-end-to-end"])


if __name__ == "__main__":
    unittest.main()
