#!/usr/bin/env python3
"""staging.stage_toolchain on a fake checkout inside a mode-0700 folder, its files made with
umask 077: the copy is complete, every file of it is reachable and readable by a user who
is neither its owner nor in its group, and the exported targets name the copy's paths.

    test_staging.py --work DIR [unittest arguments]
"""
import os
import shutil
import stat
import sys
import tempfile
import unittest
from pathlib import Path

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
from sandbox_users import unreachable  # noqa: E402
from staging import stage_toolchain  # noqa: E402

WORK = None  # --work: the build tree's folder for these tests
NOBODY = (65534, 65534)  # neither the owner nor the group of anything here


def fake_checkout(home: Path) -> dict:
    """A checkout in `home` (0700) with a build tree inside it, as the grader's toolchain.json names it."""
    source, build = home / "caustic", home / "caustic" / "build"
    files = {
        "skeleton/framework/scene.h": "// scene\n", "skeleton/framework/trace_main.cpp": "int main() {}\n",
        "skeleton/cmake/caustic_dependencies.cmake": "# packages\n",
        "skeleton/student-files.txt": "sampling.cpp A1.1\n",
        "skeleton/tests/solution/test_sampling.cpp": "// tests\n", "skeleton/tests/support/catch_main.cpp": "//\n",
        "build/skeleton/libcaustic_core.a": "!<arch>\n",
        "build/CMakeFiles/reference-objects.dir/reference/sampling.cpp.o": "object",
        "build/tests/grader-test-objects.dir/test_sampling.cpp.o": "object",
    }
    for name, text in files.items():
        (source / name).parent.mkdir(parents=True, exist_ok=True)
        (source / name).write_text(text)
    grading = build / "grading"
    grading.mkdir(parents=True)
    (grading / "reference-objects.txt").write_text(
        f"{build}/CMakeFiles/reference-objects.dir/./reference/sampling.cpp.o\n")
    (grading / "test-objects.txt").write_text(f"{build}/tests/grader-test-objects.dir/test_sampling.cpp.o\n")
    (grading / "caustic-core-targets.cmake").write_text(
        "set_target_properties(caustic_prebuilt::caustic_core PROPERTIES\n"
        f'  INTERFACE_INCLUDE_DIRECTORIES "{source}/skeleton/framework"\n'
        '  INTERFACE_LINK_LIBRARIES "glm::glm;\\$<LINK_ONLY:OpenEXR::OpenEXR>"\n)\n'
        f'set_target_properties(caustic_prebuilt::caustic_core PROPERTIES IMPORTED_LOCATION_RELEASE '
        f'"{build}/skeleton/libcaustic_core.a")\n'
        f'# not ours: "{source}-other/x" "/usr/include/OpenEXR"\n')
    return {"sourceDir": str(source), "binaryDir": str(build), "skeletonDir": str(source / "skeleton"),
            "referenceDir": str(source / "reference"), "coreTargets": str(grading / "caustic-core-targets.cmake"),
            "coreLibrary": str(build / "skeleton" / "libcaustic_core.a"),
            "referenceObjects": str(grading / "reference-objects.txt"), "testDir": str(source / "skeleton" / "tests"),
            "testObjects": str(grading / "test-objects.txt"), "cmake": "/usr/bin/cmake"}


class StageToolchainTests(unittest.TestCase):
    def setUp(self):
        self.root = Path(tempfile.mkdtemp(dir=WORK))
        self.addCleanup(shutil.rmtree, self.root, True)
        home = self.root / "home"
        home.mkdir(mode=0o700)
        old = os.umask(0o077)
        try:
            self.toolchain = fake_checkout(home)
        finally:
            os.umask(old)
        home.chmod(0o700)
        self.assertIsNotNone(unreachable(Path(self.toolchain["coreLibrary"]), *NOBODY))  # the premise
        self.stage = self.root / "build-toolchain"
        self.view = stage_toolchain(self.toolchain, self.stage)

    def test_every_copied_file_is_readable_by_another_user(self):
        # From the copy's folder down (the folders above it are the grader's scratch: 0711).
        files = [self.stage] + list(self.stage.rglob("*"))
        self.assertGreater(len(files), 10)
        for path in files:
            mode = path.stat().st_mode
            self.assertEqual(mode & 0o005, 0o005 if path.is_dir() else 0o004, f"{path}: mode {mode:o}")
            self.assertFalse(mode & 0o022, f"{path} is writable by others")
            self.assertEqual(path.stat().st_uid, os.geteuid())

    def test_the_view_names_copies_and_the_copies_hold_the_files(self):
        for key in ("skeletonDir", "coreLibrary", "coreTargets", "testDir", "testObjects"):
            self.assertTrue(Path(self.view[key]).is_relative_to(self.stage), key)
            self.assertTrue(Path(self.view[key]).exists(), key)
        listed = Path(self.view["testObjects"]).read_text().split()
        self.assertEqual(len(listed), 1)
        self.assertTrue(Path(listed[0]).is_relative_to(self.stage) and Path(listed[0]).read_text() == "object")

    def test_no_reference_object_is_copied(self):
        # The compile steps read the copy: a reference object there could be .incbin'ed.
        self.assertEqual(self.view["referenceObjects"], self.toolchain["referenceObjects"])
        self.assertEqual([p for p in self.stage.rglob("*") if "reference" in p.name], [])
        framework = Path(self.view["skeletonDir"]) / "framework"
        self.assertEqual((framework / "scene.h").read_text(), "// scene\n")
        self.assertTrue((Path(self.view["testDir"]) / "support" / "catch_main.cpp").is_file())
        self.assertEqual(self.view["cmake"], "/usr/bin/cmake")  # the grader's programs stay
        self.assertEqual(self.view["referenceDir"], self.toolchain["referenceDir"])

    def test_the_exported_targets_name_the_copy_and_only_our_paths_move(self):
        text = Path(self.view["coreTargets"]).read_text()
        source = self.toolchain["sourceDir"]
        self.assertIn(f'"{self.stage}{source}/skeleton/framework"', text)
        self.assertIn(f'"{self.stage}{source}/build/skeleton/libcaustic_core.a"', text)  # moved once
        self.assertIn(f'"{source}-other/x"', text)  # a neighbour of the checkout is not ours
        self.assertIn('"/usr/include/OpenEXR"', text)

    def test_the_reference_s_sources_are_not_copied(self):
        self.assertFalse(any("reference/" in str(p.relative_to(self.stage)) and p.suffix == ".cpp"
                             for p in self.stage.rglob("*")))
        for path in self.stage.rglob("*"):
            self.assertTrue(stat.S_ISDIR(path.lstat().st_mode) or stat.S_ISREG(path.lstat().st_mode), path)


if __name__ == "__main__":
    WORK = project_paths.command_line_folders("work", required=False).get("work")
    unittest.main(verbosity=2)
