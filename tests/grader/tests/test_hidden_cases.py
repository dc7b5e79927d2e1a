#!/usr/bin/env python3
"""Hidden means hidden: nothing of a hidden or after-due-date case, or of a private variant,
is in the student copy.

The student copy is skeleton/, handouts/ and assignments/ (what students receive). For every
case that is not "visible", and every visible case the grader judges on a private variant
of its scene (the included file's "privateVariants"): its render is defined in the included
file (tests/grader/hidden/),
its reference files and its scene live there, no file of the copy has the same bytes as one
of them, and no file of the copy names its render (a hidden case on a scene students have
could be recognised by its scene and answered with an image made beforehand). No build, no
render.

    python3 test_hidden_cases.py
"""
from __future__ import annotations

import hashlib
import pathlib
import sys
import tempfile
import types
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT
from casework import manifest as manifest_module, reference_files  # noqa: E402
import references  # noqa: E402

ASSIGNMENT = ROOT / "assignments" / "monte-carlo"
COPY = [ROOT / "skeleton", ROOT / "handouts", ROOT / "assignments"]


def copy_files() -> list[pathlib.Path]:
    return [p for folder in COPY for p in sorted(folder.rglob("*")) if p.is_file() and "__pycache__" not in p.parts]


def digest(path: pathlib.Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


class HiddenCaseTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.manifest = manifest_module.load(ASSIGNMENT)
        cls.hidden = [c for c in cls.manifest.cases if c.visibility != "visible" or c.on_private_variant]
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

    def test_every_hidden_scene_is_outside_the_copy(self):
        for case in self.hidden:
            with self.subTest(case=case.id):
                scene = case.render.scene
                self.assertFalse(any(scene.is_relative_to(folder) for folder in COPY), scene)
                twin = self.digests.get(digest(scene))
                self.assertIsNone(twin, f"{scene.name} has the same bytes as {twin}")

    def test_reference_folders_hold_only_the_manifests_renders(self):
        # A render renamed or moved to the hidden cases leaves its old files behind, and in
        # assignments/ those ship to students.
        folders = {reference_files.files_of(self.manifest, r)[0].parent for r in self.manifest.renders.values()}
        for folder in folders:
            here = references.renders_stored_in(self.manifest, folder)
            with self.subTest(folder=str(folder)):
                self.assertEqual(set(reference_files.read_lock(folder)) - here, set())
                files = {p.name for p in folder.iterdir()} - {reference_files.LOCK_NAME}
                self.assertEqual(files - {i + s for i in here for s in (".exr", ".stats.json")}, set())

    def test_regenerating_drops_a_render_the_manifest_no_longer_names(self):
        with tempfile.TemporaryDirectory() as scratch:
            folder = pathlib.Path(scratch)
            kept, gone = types.SimpleNamespace(id="kept.path"), types.SimpleNamespace(id="gone.photon")
            manifest = types.SimpleNamespace(renders={"kept.path": kept}, reference_dir=lambda render: folder)
            for name in ("kept.path.exr", "kept.path.stats.json", "gone.photon.exr", "gone.photon.stats.json"):
                (folder / name).write_text("x")
            lock = {"kept.path": {}, "gone.photon": {}}
            references._drop_orphans(manifest, folder, lock)
            self.assertEqual(set(lock), {"kept.path"})
            self.assertEqual(sorted(p.name for p in folder.iterdir()), ["kept.path.exr", "kept.path.stats.json"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
