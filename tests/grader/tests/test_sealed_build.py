#!/usr/bin/env python3
"""No submission text is compiled in view of the reference, and the reference's files are
never compiled against a submission's header (submission_build.py, its docstring).

    test_sealed_build.py --build BUILD --work DIR [unittest names...]

ProjectTests read the project the grader writes for a submission: every source it compiles
is the submission's, the framework's or the unit tests'; the reference's files come only as
objects to link. PairingTests feed the layout comparison with the two headers the grader
knows and with headers a student may write. LiveTests build submissions that try to read
the reference's objects while they compile (an .incbin by the paths a compile could know)
and one whose lights.h moves a member the reference's files read. That the reference itself
pairs every task with its own objects is checked where it is graded anyway (test_grading.py
ReferenceTests: its Build test names no fallback).
"""
from __future__ import annotations

import json
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT
import submission_build  # noqa: E402
from casework.student_files import StudentFiles  # noqa: E402

BUILD: pathlib.Path
WORK: pathlib.Path


def toolchain() -> dict:
    return json.loads((BUILD / "grading" / "toolchain.json").read_text())


class ProjectTests(unittest.TestCase):
    def setUp(self):
        self.toolchain = toolchain()
        self.src = WORK / "project" / "src"
        self.link = WORK / "project" / "link"
        student = StudentFiles.read(ROOT / "skeleton")
        self.plan = submission_build._cmake_project(self.toolchain, student, self.src, "0" * 16, self.link)

    def compiled_sources(self) -> list[pathlib.Path]:
        """Every file a graded_objects / graded_tests / add_executable of the project compiles."""
        framework = pathlib.Path(self.toolchain["skeletonDir"]) / "framework"
        sources = []
        for call in re.finditer(r"^(graded_objects|graded_tests)\(\S+ \"[^\"]+\" \"([^\"]+)\"\)$", self.plan.text, re.M):
            sources.append(pathlib.Path(call.group(2).replace("${fw}", str(framework))))
        sources += [pathlib.Path(p) for p in re.findall(r'^add_executable\(lights-abi-probe "([^"]+)"\)$',
                                                        self.plan.text, re.M)]
        return sources

    def test_every_compiled_source_is_the_submission_s_the_framework_s_or_the_tests(self):
        allowed = [self.src / "own", self.src / "public", pathlib.Path(self.toolchain["skeletonDir"]) / "framework",
                   pathlib.Path(self.toolchain["testDir"]) / "tasks"]
        sources = self.compiled_sources()
        self.assertGreater(len(sources), 20)
        strays = [s for s in sources if not any(folder in s.parents for folder in allowed)
                  and s != pathlib.Path(self.toolchain["lightsAbiProbe"])]
        self.assertEqual(strays, [])

    def test_the_reference_s_files_come_as_objects_to_link_and_only_from_the_link_folder(self):
        reference = pathlib.Path(self.toolchain["referenceDir"])
        self.assertNotIn(str(reference), self.plan.text)
        for name, path in self.plan.link_inputs.items():
            self.assertEqual(path.parent, self.link, name)
        original = [p for key in ("referenceObjects", "referenceTwoCallObjects")
                    for p in pathlib.Path(self.toolchain[key]).read_text().split()]
        self.assertEqual([p for p in original if p in self.plan.text], [])
        self.assertIn("-fno-use-linker-plugin", self.plan.text)

    def test_no_program_grading_a_task_links_the_reference_s_file_of_that_task(self):
        # A submission that leaves a task's functions out of its file (or defines them weak in
        # another) once got the reference's for them: a task's program must take that task's
        # files from the submission alone, and the submission's own programs no reference
        # object at all (what a failed per-task case is explained with: sealed_cases.py).
        student = StudentFiles.read(ROOT / "skeleton")
        by_path = {str(path): name for name, path in self.plan.link_inputs.items()}
        linked = {call.group(1): [by_path[p] for p in re.findall(r'"([^"]+)"', call.group(2)) if p in by_path]
                  for call in re.finditer(r"^graded_program\((\S+) (.*)\)$", self.plan.text, re.M)}
        self.assertGreater(len(linked), 10)
        for group in self.plan.groups:
            key = submission_build._target(submission_build.group_key(group))
            for program in (f"trace-{key}", f"tests-{key}"):
                for variant in ("", "-public", "-two-call"):
                    if program + variant in linked:
                        own_files = [f for f in linked[program + variant] if f in group]
                        self.assertEqual(own_files, [], f"{program + variant} links the reference's {own_files}")
        for program, files in linked.items():
            if program == "trace-own" or program.startswith("tests-own-"):
                self.assertEqual(files, [], f"{program} links reference objects")

    def test_the_unit_tests_of_every_task_are_in_a_program(self):
        programs = set(self.plan.tests)
        self.assertIn("tests-lights_h_lights_cpp-two-call", programs)
        self.assertIn("tests-sampling_cpp-public", programs)


def fingerprint(side: str) -> dict:
    return submission_build.read_fingerprint((BUILD / "grading" / f"lights-abi-{side}.txt").read_text())


class PairingTests(unittest.TestCase):
    def setUp(self):
        self.reference, self.skeleton = fingerprint("reference"), fingerprint("skeleton")

    def pair(self, submission: dict):
        return submission_build.pairing(submission, self.reference, self.skeleton)

    def test_the_two_headers_differ_in_the_one_call_interface_only(self):
        differ = {k for k in self.reference.keys() | self.skeleton.keys() if self.reference.get(k) != self.skeleton.get(k)}
        self.assertTrue(differ)
        self.assertTrue(all("LightInformation" in k for k in differ), differ)

    def test_the_reference_s_header_pairs_everything_with_the_one_call_direct_lighting(self):
        self.assertEqual(self.pair(self.reference), submission_build.Pairing("one-call", True, ""))

    def test_the_skeleton_s_header_pairs_everything_with_the_two_call_direct_lighting(self):
        self.assertEqual(self.pair(self.skeleton), submission_build.Pairing("two-call", True, ""))

    def test_a_member_added_at_the_end_keeps_a1_2_paired_but_not_the_others_own_objects(self):
        grown = dict(self.reference, **{"size AreaLight": str(int(self.reference["size AreaLight"]) + 8)})
        self.assertEqual(self.pair(grown), submission_build.Pairing("one-call", False, ""))

    def test_a_moved_member_or_slot_pairs_nothing_and_says_what_moved(self):
        for key in ("offset AreaLight.square", "slot getAttenuation", "offset PointLight.intensity"):
            moved = dict(self.skeleton, **{key: "999"})
            pairing = self.pair(moved)
            self.assertIsNone(pairing.lights, key)
            self.assertFalse(pairing.others_own, key)
            self.assertIn(f"{key}: 999 in your lights.h, {self.reference[key]} in the reference's", pairing.why)

    def test_a_one_call_function_in_another_slot_falls_back_on_the_two_call_pair(self):
        other = dict(self.reference, **{"slot getAllLightInformation": "2", "slot getDirection": "3",
                                        "slot getAttenuation": "4"})
        self.assertIsNone(self.pair(other).lights)  # the pair moved too
        other = dict(self.reference, **{"slot getAllLightInformation": "5"})
        self.assertEqual(self.pair(other).lights, "two-call")

    def test_an_untrusted_probe_text_is_read_within_bounds(self):
        facts = submission_build.read_fingerprint("x" * 10_000 + " 1\n" + "a 1\n" * 500)
        self.assertLessEqual(len(facts), 64)
        self.assertTrue(all(len(k) < 200 for k in facts))


class LiveTests(unittest.TestCase):
    """Builds (about a minute each on a free core), in the isolation mode grade would use."""

    def build(self, name: str, edit, groups=None, test_groups=None) -> submission_build.BuildResult:
        submission = WORK / "live" / name
        shutil.rmtree(submission, ignore_errors=True)
        shutil.copytree(ROOT / "reference", submission)
        edit(submission)
        scratch = pathlib.Path(tempfile.mkdtemp(prefix="caustic-sealed-"))
        scratch.chmod(0o711)
        self.addCleanup(subprocess.run, ["rm", "-rf", str(scratch)])
        from casework import manifest as manifest_module
        from private_paths import private_paths
        hide = private_paths(toolchain(), manifest_module.load(ROOT / "assignments" / "monte-carlo"))
        return submission_build.build_submission(toolchain(), submission, scratch / "build", hide=hide,
                                                 groups=groups, test_groups=test_groups)

    def test_an_incbin_of_the_reference_s_objects_finds_none_of_them(self):
        objects = pathlib.Path(toolchain()["referenceObjects"]).read_text().split()
        sampling = next(p for p in objects if p.endswith("/sampling.cpp.o"))
        # From src/own/: the build's own path, the grader's copy beside the scratch (where the
        # framework is staged), the link step's folder in the scratch.
        paths = [sampling, "../../../build-toolchain" + sampling, "../../link/sampling_cpp.o"]
        attack = "".join(f'asm(".incbin \\"{p}\\"");\n' for p in paths)

        def plant(folder: pathlib.Path):
            path = folder / "sampling.cpp"
            path.write_text(path.read_text() + "\n// planted: the reference's object as data\n" + attack)

        result = self.build("incbin-reference", plant)
        self.assertIn("own", result.failed, "the planted .incbin built: the reference's object was in view")
        message = result.failed["own"]
        for p in paths:
            self.assertRegex(message, r"(file not found|No such file)[^\n]*" + re.escape(p), message[:2000])

    def test_a_lights_h_that_moves_a_member_grades_a1_2_with_its_own_files_and_says_why(self):
        def plant(folder: pathlib.Path):
            path = folder / "lights.h"
            text = path.read_text()
            anchor = "    const Parallelogram square;"
            self.assertEqual(text.count(anchor), 1)
            path.write_text(text.replace(anchor, "    const double planted = 0.0;  // moves square\n" + anchor))

        # The two programs asserted below, no unit test (the build then compiles what they need).
        lights, sampling = ("lights.h", "lights.cpp"), ("sampling.cpp",)
        result = self.build("moved-member", plant, groups={lights, sampling}, test_groups=set())
        self.assertNotIn("own", result.failed)
        key = "lights.h+lights.cpp"
        self.assertIn(key, result.failed)
        self.assertIn("offset AreaLight.square", result.failed[key])
        program, note = result.program_for(lights)
        self.assertEqual(program.name, "trace-own")
        self.assertIn("all your own files", note)
        # The other tasks: their files compiled against the skeleton's lights.h instead.
        self.assertEqual(result.programs["sampling.cpp"].name, "trace-sampling_cpp-public")
        self.assertNotIn("optics.cpp", result.programs, "a program not asked for was built")
        self.assertEqual(result.test_programs, {}, "no unit test was asked for")


def main():
    global BUILD, WORK
    folders = project_paths.command_line_folders("build", "work")
    BUILD, WORK = folders["build"], folders["work"]
    unittest.main(verbosity=2)


if __name__ == "__main__":
    main()
