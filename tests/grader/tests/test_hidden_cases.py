#!/usr/bin/env python3
"""Hidden means hidden: nothing of a hidden or after-due-date case is in the student copy.

The student copy is skeleton/, handouts/ and assignments/ (what students receive). For every
case that is not "visible": its render is defined in the included file (tests/grader/hidden/),
its reference files live there, no file of the copy has the same bytes as one of them, and
no file of the copy names its render. Its scene lives there too, except where listed in
SHARED_SCENES, a known gap that this test keeps exact. No build, no render.

    python3 test_hidden_cases.py
"""
from __future__ import annotations

import hashlib
import pathlib
import sys
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT
from casework import manifest as manifest_module, reference_files  # noqa: E402

ASSIGNMENT = ROOT / "assignments" / "monte-carlo"
COPY = [ROOT / "skeleton", ROOT / "handouts", ROOT / "assignments"]
# Hidden cases rendered from a scene students have (they lack the render's settings and its
# reference). Closing the gap needs a scene of its own, a new reference and a fairness run.
SHARED_SCENES = {"A2.4-glass-caustic": "glass-caustic.ray"}


def copy_files() -> list[pathlib.Path]:
    return [p for folder in COPY for p in sorted(folder.rglob("*")) if p.is_file() and "__pycache__" not in p.parts]


def digest(path: pathlib.Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


class HiddenCaseTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.manifest = manifest_module.load(ASSIGNMENT)
        cls.hidden = [c for c in cls.manifest.cases if c.visibility != "visible"]
        cls.files = copy_files()
        cls.digests = {digest(p): p for p in cls.files}

    def test_there_are_hidden_cases_to_check(self):
        self.assertGreaterEqual(len(self.hidden), 3)

    def test_the_copys_manifest_holds_only_visible_cases(self):
        visible = manifest_module.load(ASSIGNMENT, include_hidden=False)
        self.assertEqual({c.visibility for c in visible.cases}, {"visible"})
        used = {c.render.id for c in visible.cases}
        self.assertEqual(set(visible.renders) - used, set(), "renders in the copy's manifest that no visible case uses")

    def test_every_hidden_render_and_reference_is_outside_the_copy(self):
        for case in self.hidden:
            with self.subTest(case=case.id):
                self.assertTrue(case.render.hidden, f"{case.render.id} is defined in the visible grading.json")
                for path in reference_files.files_of(self.manifest, case.render):
                    self.assertTrue(path.is_file(), path)
                    self.assertFalse(any(path.is_relative_to(folder) for folder in COPY), path)
                    twin = self.digests.get(digest(path))
                    self.assertIsNone(twin, f"{path.name} has the same bytes as {twin}")

    def test_no_file_of_the_copy_names_a_hidden_render(self):
        names = {c.render.id for c in self.hidden}
        for path in self.files:
            text = path.read_bytes()
            for name in names:
                self.assertNotIn(name.encode(), text, f"{path} names the hidden render {name}")

    def test_hidden_scenes_are_outside_the_copy_but_for_the_known_shared_ones(self):
        shared = {}
        for case in self.hidden:
            scene = case.render.scene
            inside = any(scene.is_relative_to(folder) for folder in COPY) or digest(scene) in self.digests
            if inside:
                shared[case.id] = scene.name
        self.assertEqual(shared, SHARED_SCENES)


if __name__ == "__main__":
    unittest.main(verbosity=2)
