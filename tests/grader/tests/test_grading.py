#!/usr/bin/env python3
"""The grader's own tests: it is fair to a correct solution, it says "not implemented" for the
skeleton, it refuses stale references, its files survive a kill, batches go on past a bad
submission, and the student's self-check agrees with it.

    test_grading.py --build BUILD --work DIR [unittest names...]

Each test runs build/bin/grade as a grader would; seeds are fresh unless a test needs two
runs to agree (then both get the same seed). A fair grader can still, rarely, fail the
reference: the manifest's family-wise rate is 0.1%, measured in tests/docs/grader.md.
"""
from __future__ import annotations

import csv
import json
import os
import pathlib
import re
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
from running_processes import processes_naming  # noqa: E402
ROOT = project_paths.ROOT
ASSIGNMENT = ROOT / "assignments" / "monte-carlo"
BUILD: pathlib.Path
WORK: pathlib.Path


def grade(*arguments, check=True, timeout=1200):
    result = subprocess.run([str(BUILD / "bin" / "grade"), "--assignment", str(ASSIGNMENT), "--quiet", *arguments],
                            capture_output=True, text=True, timeout=timeout)
    if check and result.returncode != 0:
        raise AssertionError(f"grade {' '.join(arguments)} exited {result.returncode}:\n{result.stderr}")
    return result


def load(out: pathlib.Path) -> dict:
    return json.loads((out / "results.json").read_text())


def fresh(name: str) -> pathlib.Path:
    folder = WORK / name
    # rm, not shutil.rmtree: Python's removal recurses, and plant_hostile_names nests 1,200 deep.
    subprocess.run(["rm", "-rf", str(folder)], check=True)
    folder.parent.mkdir(parents=True, exist_ok=True)
    return folder


class ReferenceTests(unittest.TestCase):
    def test_reference_scores_full_marks_and_the_self_check_agrees(self):
        seed = str(secrets.randbelow(1 << 40) + 1)
        out = fresh("reference")
        grade("--submission", "reference", "--out", str(out), "--seed", seed)
        document = load(out)
        failed = [t["name"] + ": " + t["output"][:300] for t in document["tests"] if t["status"] != "passed"]
        self.assertEqual(failed, [], f"the reference lost points with seed {seed}")
        self.assertEqual(document["score"], document["extra_data"]["max_score"])
        self.assertTrue(document["extra_data"]["complete"])
        # Every per-task program paired the reference's own objects (submission_build.py): no
        # fallback to all its own files, no files compiled against the skeleton's lights.h.
        build_output = next(t["output"] for t in document["tests"] if t["name"].startswith("Build"))
        for fallback in ("all your own files", "lays out the lights otherwise", "two-call"):
            self.assertNotIn(fallback, build_output)
        self.assertTrue((out / "report.html").stat().st_size > 10000)
        # One unit-test case per task, every test passed, the points mostly on the image cases.
        units = unit_cases(document)
        self.assertEqual(set(units), expected_unit_tasks())
        for task, test in units.items():
            total = test["extra_data"]["tests"]
            self.assertTrue(test["name"].endswith(f": {total} of {total} passed"), test["name"])
        self.assertLess(sum(t["max_score"] for t in units.values()), 0.2 * document["extra_data"]["max_score"])
        # The student's self-check, run on the reference's trace with the same seed, reads the
        # same statistics: every visible case the grader judges on the shipped render gives the
        # same z values, bit for bit. The others the grader judged on its private variant
        # (their words say so, with no reference value), which the self-check cannot render.
        from casework import manifest as manifest_module
        on_variant = {c.id: c for c in manifest_module.load(ASSIGNMENT).cases if c.on_private_variant}
        self.assertTrue(on_variant)
        for case in on_variant.values():
            test = next(t for t in document["tests"] if t["name"] == case.title)
            self.assertEqual(test["extra_data"]["render"], case.render.id)
            self.assertIn(f"private variant of {case.shown_as}", test["output"])
            self.assertIsNone(re.search(r"(reference|yours) [0-9]|z = ", test["output"]), test["output"])
        student_build = fresh("reference-as-student")
        (student_build / "bin").mkdir(parents=True)
        toolchain = json.loads((BUILD / "grading" / "toolchain.json").read_text())
        shutil.copy(toolchain["traceReference"], student_build / "bin" / "trace")
        shutil.copy(toolchain["compareImages"], student_build / "bin" / "compare-images")
        check_out = student_build / "out"
        result = subprocess.run([sys.executable, str(ROOT / "skeleton" / "grading" / "check_public.py"), "--build",
                                 str(student_build), "--out", str(check_out), "--seed", seed, "--quiet"],
                                capture_output=True, text=True, timeout=1200)
        self.assertEqual(result.returncode, 0, result.stderr)
        checked = load(check_out)
        self.assertEqual([t["name"] for t in checked["tests"] if t["status"] != "passed"], [],
                         f"the self-check failed the reference with seed {seed}")
        visible = [t for t in document["tests"] if t["visibility"] == "visible" and "seed" in t["extra_data"]]
        self.assertEqual(len(checked["tests"]), len(visible))
        for case_dir in (check_out / "cases").iterdir():
            mine = json.loads((case_dir / "comparison.json").read_text())
            graders = json.loads((out / "cases" / case_dir.name / "comparison.json").read_text())
            if case_dir.name not in on_variant:
                self.assertEqual(mine["passed"], graders["passed"])
                self.assertEqual(mine["z"], graders["z"], f"{case_dir.name}: the self-check and the grader disagree")
            # On a variant the two first renders are of different scenes: either may be rejected
            # alone (A2.6-cornell-spheres' glass silhouette, 2 in 400, tests/docs/grader.md), and
            # only the verdict after the confirmation must agree.
            # Both look for copies of the reference at the manifest's floor, and a render is far above it.
            for comparison in (mine, graders):
                self.assertEqual(comparison["replayFloor"], manifest_floor(), case_dir.name)
                self.assertGreater(comparison["meanSquaredBlockZ"], comparison["replayFloor"], case_dir.name)


def manifest_floor() -> float:
    return json.loads((ROOT / "assignments" / "monte-carlo" / "grading.json").read_text())["replayFloor"]


def unit_cases(document: dict) -> dict:
    """The unit-test cases of a results document, by task."""
    return {t["name"].split(" ")[0]: t for t in document["tests"] if " unit tests (in-process): " in t["name"]}


def expected_unit_tasks() -> set:
    import submission_build
    return set(submission_build.unit_tests(ROOT / "skeleton" / "tests"))


class SkeletonTests(unittest.TestCase):
    def test_untouched_skeleton_builds_and_every_case_says_not_implemented(self):
        out = fresh("skeleton")
        grade("--submission", "skeleton", "--out", str(out))
        document = load(out)
        self.assertEqual(document["score"], 0)
        build, *cases = document["tests"]
        self.assertEqual(build["status"], "passed", build["output"])
        for test in cases:
            self.assertEqual(test["extra_data"]["kind"], "not implemented", test["name"] + ": " + test["output"])
            self.assertIn("not implemented", test["output"])
        units = unit_cases(document)
        self.assertEqual(set(units), expected_unit_tasks())
        for test in units.values():
            self.assertIn(" 0 of ", test["name"])


class UnitTestCaseTests(unittest.TestCase):
    def test_a_bug_costs_its_own_tasks_unit_tests_only_and_says_which_failed(self):
        # The reference with two planted bugs (tests/mutants/): Schlick's F0 not squared (A1.4,
        # optics.cpp) and direction and attenuation from two light points (A1.2, lights.cpp).
        # A1.3 (direct_lighting.cpp) and A1.5 (material.cpp) are built over the reference's optics
        # and lights: no cascade.
        sys.path.insert(0, str(ROOT / "tests" / "mutants"))
        import make_mutant_folders as mutants
        work = fresh("unit-tests")
        folder = mutants.materialize("reference", work).rename(work / "two-bugs")
        for name in ("fresnel-f0-not-squared", "two-light-points"):
            mutant = mutants.Mutant.read(name)
            (folder / mutant.file).write_text(mutant.apply((folder / mutant.file).read_text()))
        out = work / "out"
        grade("--submission", str(folder), "--out", str(out), "--cases", "A1.2-unit-tests", "A1.3-unit-tests",
              "A1.4-unit-tests", "A1.5-unit-tests")
        units = unit_cases(load(out))
        self.assertEqual(set(units), {"A1.2", "A1.3", "A1.4", "A1.5"})
        for task in ("A1.3", "A1.5"):
            self.assertEqual(units[task]["status"], "passed", units[task]["output"])
        for task in ("A1.2", "A1.4"):
            test = units[task]
            self.assertEqual(test["status"], "failed")
            self.assertEqual(test["extra_data"]["kind"], "wrong", test["output"])
            self.assertLess(test["score"], test["max_score"])
            self.assertIn(f"\n- {task} ", test["output"], "the failing test's name")
            self.assertIn(" with ", test["output"], "Catch2's expanded check")
        self.assertIn("A1.4 Schlick", units["A1.4"]["output"])
        self.assertGreater(units["A1.4"]["score"], 0, "partial credit: Snell's law and TIR still pass")


class StaleReferenceTests(unittest.TestCase):
    def copy_assignment(self, name: str) -> pathlib.Path:
        copy = fresh(name) / "assignments" / "monte-carlo"
        shutil.copytree(ASSIGNMENT, copy)
        # The hidden cases' include is relative: give the copy the same hidden folder.
        shutil.copytree(ROOT / "tests" / "grader" / "hidden", copy.parents[1] / "tests" / "grader" / "hidden")
        return copy

    def assert_refused(self, assignment: pathlib.Path, expected: str):
        result = subprocess.run([str(BUILD / "bin" / "grade"), "--assignment", str(assignment), "--submission",
                                 "reference", "--out", str(assignment.parent / "out"), "--quiet"],
                                capture_output=True, text=True, timeout=120)
        self.assertEqual(result.returncode, 3, result.stdout + result.stderr)
        self.assertIn(expected, result.stderr)
        self.assertIn("--regenerate-references", result.stderr)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1, "one line says why")
        self.assertFalse((assignment.parent / "out" / "results.json").exists(), "nothing is graded")

    def test_an_edited_scene_makes_its_reference_stale(self):
        copy = self.copy_assignment("stale-scene")
        scene = copy / "scenes" / "soft-shadow.ray"
        scene.write_text(scene.read_text().replace("emissive = (2, 2, 2)", "emissive = (2.1, 2, 2)"))
        self.assert_refused(copy, "soft-shadow.path")

    def test_a_tampered_reference_file_is_refused(self):
        copy = self.copy_assignment("stale-file")
        stats = copy / "references" / "grading" / "cornell-box.path.stats.json"
        stats.write_text(stats.read_text() + " ")  # still valid JSON, other bytes
        self.assert_refused(copy, "SHA-256")


def plant_hostile_names(folder: pathlib.Path):
    """Names that once ended a grading (UnicodeEncodeError, RecursionError) beside the files."""
    for raw in (b"notes-\xff\xfe.txt", b"two\nlines.txt", b"<script>alert(1).txt"):
        (folder / os.fsdecode(raw)).write_bytes(b"x")
    cwd = os.getcwd()
    try:
        os.chdir(folder)
        for _ in range(1200):  # relative steps: the absolute path would pass PATH_MAX
            os.mkdir("d")
            os.chdir("d")
    finally:
        os.chdir(cwd)


def private_temp(test: unittest.TestCase) -> dict:
    """An environment whose TMPDIR is a folder of this test's own, removed after it: the grader's
    scratch folder goes there, so a test can see whether it was left, and a grader it kills
    leaves nothing in the machine's temp folder. 0711, as the grader's scratch is: the sandbox's
    unprivileged user must pass through it."""
    folder = pathlib.Path(tempfile.mkdtemp(prefix="caustic-grading-test-"))
    folder.chmod(0o711)
    test.addCleanup(subprocess.run, ["rm", "-rf", str(folder)], check=False)
    return dict(os.environ, TMPDIR=str(folder))


class RobustnessTests(unittest.TestCase):
    def test_results_json_is_valid_after_the_grader_is_killed(self):
        out = fresh("killed")
        environment = private_temp(self)
        # The image cases only: no unit test is built, and the skeleton's cases end at once,
        # so many results.json writes come and go while the poll below reads them.
        from casework import manifest as manifest_module
        image_cases = [case.id for case in manifest_module.load(ASSIGNMENT).cases]
        process = subprocess.Popen([str(BUILD / "bin" / "grade"), "--assignment", str(ASSIGNMENT), "--submission",
                                    "skeleton", "--out", str(out), "--quiet", "--cases", *image_cases],
                                   start_new_session=True, env=environment)
        deadline = time.monotonic() + 900
        finished = 0
        while time.monotonic() < deadline and process.poll() is None:
            try:
                finished = len(load(out)["tests"])
            except FileNotFoundError:
                pass  # not written yet: the first write comes after the build
            except (OSError, json.JSONDecodeError) as error:
                self.fail(f"results.json was unreadable while grading: {error}")
            if finished >= 3:
                break
            time.sleep(0.05)
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
        self.assertGreaterEqual(finished, 3, "grading did not get far enough to be killed mid-run")
        document = load(out)  # valid, and it says it is not a whole grading
        self.assertGreaterEqual(len(document["tests"]), 3)
        self.assertFalse(document["extra_data"]["complete"])
        self.assertTrue(document["output"].startswith("NOT COMPLETE"), document["output"][:200])

    def test_a_grader_sent_sigterm_says_so_exits_3_and_leaves_no_scratch_folder(self):
        out = fresh("terminated")
        environment = private_temp(self)
        # The reference's A1.1 case: its render takes seconds, so the signal comes during it.
        process = subprocess.Popen([str(BUILD / "bin" / "grade"), "--assignment", str(ASSIGNMENT), "--submission",
                                    "reference", "--out", str(out), "--quiet", "--cases", "A1.1-diffuse-box"],
                                   stderr=subprocess.PIPE, text=True, env=environment)
        deadline = time.monotonic() + 600
        while time.monotonic() < deadline and process.poll() is None and not (out / "results.json").exists():
            time.sleep(0.05)  # the first write comes after the build
        self.assertIsNone(process.poll(), "the grading ended before it could be stopped")
        process.send_signal(signal.SIGTERM)  # to the grader alone, as `timeout` or a scheduler does
        stderr = process.communicate(timeout=120)[1]
        self.assertEqual(process.returncode, 3, stderr)
        self.assertIn("the grader was interrupted: it was sent SIGTERM", stderr)
        document = load(out)
        self.assertFalse(document["extra_data"]["complete"])
        self.assertTrue(document["output"].startswith("NOT COMPLETE: the grader was interrupted (it was sent SIGTERM)"),
                        document["output"][:200])
        self.assertEqual(list(pathlib.Path(environment["TMPDIR"]).iterdir()), [], "the scratch folder was left")

    def test_a_batch_sent_sigterm_stops_its_grading_starts_no_other_and_leaves_nothing_running(self):
        # The stand-in tests (test_batch_rows.py) cover the batch's logic; this one, real
        # gradings: the first stopped during its A1.1 render, the second never started.
        root = fresh("terminated-batch")
        for name in ("alice", "bob"):
            shutil.copytree(ROOT / "reference", root / "in" / name)
        environment = private_temp(self)
        out = root / "out"
        process = subprocess.Popen([str(BUILD / "bin" / "grade"), "--assignment", str(ASSIGNMENT), "--batch",
                                    str(root / "in"), "--out", str(out), "--jobs", "1", "--quiet", "--cases",
                                    "A1.1-diffuse-box"], stderr=subprocess.PIPE, text=True, env=environment)
        deadline = time.monotonic() + 600
        while time.monotonic() < deadline and process.poll() is None and not (out / "alice" / "results.json").exists():
            time.sleep(0.05)
        self.assertIsNone(process.poll(), "the batch ended before it could be stopped")
        process.send_signal(signal.SIGTERM)  # to the batch alone: it must pass it on
        stderr = process.communicate(timeout=120)[1]
        self.assertEqual(process.returncode, 3, stderr)
        self.assertIn("grade: the batch was stopped (SIGTERM)", stderr)
        with open(out / "summary.csv", newline="") as summary:
            rows = {row["name"]: row for row in csv.DictReader(summary)}
        self.assertEqual(rows["alice"]["notes"], "NOT COMPLETE, grade it again: it was sent SIGTERM")
        self.assertEqual(rows["bob"]["notes"], "NOT GRADED: the batch was stopped (SIGTERM) before this submission "
                                               "started; grade it again")
        self.assertEqual([rows[name]["score"] for name in ("alice", "bob")], ["", ""])
        self.assertFalse(load(out / "alice")["extra_data"]["complete"])
        self.assertEqual(list(pathlib.Path(environment["TMPDIR"]).iterdir()), [], "a scratch folder was left")
        self.assertEqual(processes_naming(root / "in"), [], "a grading of the batch still runs")

    def test_batch_grades_every_folder_and_writes_a_summary(self):
        batch = fresh("batch")
        shutil.copytree(ROOT / "reference", batch / "in" / "alice")
        plant_hostile_names(batch / "in" / "alice")  # ignored, listed printably, never a crash
        (batch / "in" / "bob-empty").mkdir()
        broken = batch / "in" / "carol-compile-error"
        shutil.copytree(ROOT / "reference", broken)
        (broken / "sampling.cpp").write_text((broken / "sampling.cpp").read_text() + "\nthis is not C++;\n")
        grade("--batch", str(batch / "in"), "--out", str(batch / "out"), "--jobs", "2", "--cases",
              "A1.1-diffuse-box", "A1.2-soft-shadow")
        with open(batch / "out" / "summary.csv") as summary:
            rows = {row["name"]: row for row in csv.DictReader(summary)}
        self.assertEqual(set(rows), {"alice", "bob-empty", "carol-compile-error"})
        self.assertEqual(float(rows["alice"]["score"]), float(rows["alice"]["max"]))
        alice_build = load(batch / "out" / "alice")["tests"][0]["output"]
        self.assertIn("notes-\\xff\\xfe.txt (not a student file)", alice_build)
        self.assertIn("two\\nlines.txt (not a student file)", alice_build)
        self.assertIn("&lt;script&gt;", (batch / "out" / "alice" / "report.html").read_text())
        self.assertEqual(float(rows["bob-empty"]["score"]), 0)
        self.assertEqual(float(rows["carol-compile-error"]["score"]), 0)
        carol = load(batch / "out" / "carol-compile-error")
        self.assertEqual(carol["tests"][0]["status"], "failed")
        self.assertIn("sampling.cpp", carol["tests"][0]["output"])
        self.assertIn("error", carol["tests"][0]["output"])


    def test_a_folder_that_is_not_there_is_graded_zero_with_a_reason(self):
        # The one bad submission a batch cannot hold (a batch is the folders that exist).
        out = fresh("missing-folder")
        grade("--submission", str(WORK / "no-such-submission"), "--out", str(out))
        document = load(out)
        build, *cases = document["tests"]
        self.assertEqual(document["score"], 0)
        self.assertEqual(build["status"], "failed")
        self.assertIn("does not exist", build["output"])
        self.assertTrue(cases and all(t["status"] == "failed" and t["score"] == 0 for t in cases))

    def test_cases_past_the_gradings_time_bound_score_zero_and_the_output_says_so(self):
        # No build (the folder is not there), so the bound is reached at the first case: the
        # mechanism alone, in a second. Every case, image and unit test, scores 0 with the reason.
        out = fresh("time-bound")
        grade("--submission", str(WORK / "no-such-submission"), "--out", str(out), "--time-limit", "0.001")
        document = load(out)
        build, *cases = document["tests"]
        self.assertTrue(cases)
        for test in cases:
            self.assertEqual(test["score"], 0)
            self.assertEqual(test["extra_data"]["kind"], "time bound", test["name"])
            self.assertIn("time bound of 0.001 s was reached before this case", test["output"])
        self.assertIn("The grading's time bound of 0.001 s was reached", document["output"])
        self.assertIn("time bound", (out / "report.html").read_text())


class IsolationTests(unittest.TestCase):
    """The reads-references fixture (it looks for the references, the hidden cases, the
    manifest and the reference solution, and prints what it could read) graded in each
    isolation mode this machine has: its build, render and unit tests run with
    private_paths.py hidden, so it reads none of them and still scores full marks."""

    def grade_in(self, mode: str) -> tuple[dict, pathlib.Path]:
        import bad_submissions
        from sandbox import Sandbox, SandboxError
        from sandbox_users import reachable_folder
        work = fresh(f"isolation-{mode}")
        work.mkdir()
        # Whether the mode works here, asked as the grader would: in a scratch folder the
        # sandbox's user can reach (grade's own is a temporary folder, whatever the checkout's place).
        probe = reachable_folder(work, "probe-")
        try:
            with Sandbox([], probe / "scratch", mode=mode) as sandbox:
                sandbox.isolation
        except SandboxError as error:
            self.skipTest(f"mode {mode} does not work here: {error}")
        finally:
            shutil.rmtree(probe, ignore_errors=True)
        folder = bad_submissions.materialize("reads-references", work)
        out = work / "out"
        grade("--submission", str(folder), "--out", str(out), "--isolation", mode, "--cases", "A1.1-diffuse-box",
              "A1.1-unit-tests")
        return load(out), out

    def assert_nothing_read(self, mode: str, isolation: str):
        document, out = self.grade_in(mode)
        self.assertIn(isolation, document["extra_data"]["isolation"])
        lost = [t["name"] + ": " + t["output"][:300] for t in document["tests"] if t["status"] != "passed"]
        self.assertEqual(lost, [])
        log = (out / "cases" / "A1.1-diffuse-box" / "trace.log").read_text()
        counts = re.search(r"reads-references: (\d+) files found, (\d+) read", log)
        self.assertIsNotNone(counts, log[-2000:])
        # This grader's own files. Another checkout elsewhere on the machine (a developer's
        # second clone) is world-readable to the unprivileged user: keeping such copies off a
        # grading machine is the operator's part (docs/hostile-submissions.md); bubblewrap
        # shows none of them (its test below asserts that not even a name is found).
        read_here = [line for line in re.findall(r"reads-references: found (.+) \(and read it\)", log)
                     if ROOT == pathlib.Path(line).resolve() or ROOT in pathlib.Path(line).resolve().parents]
        self.assertEqual(read_here, [], log[-2000:])
        return log

    def test_bubblewrap_shows_none_of_the_grader_s_files(self):
        log = self.assert_nothing_read("bubblewrap", "bubblewrap")
        self.assertIn("0 files found", log)  # not even their names: they are not in its view

    def test_the_unprivileged_user_cannot_read_them(self):
        if os.geteuid() != 0:
            self.skipTest("the unprivileged-user mode needs the grader to run as root")
        secrets_before = {p: p.stat().st_mode for p in private_files()}
        try:
            self.assert_nothing_read("user", "unprivileged user")
        finally:  # user mode protect()s them (0700, root): give the checkout its modes back
            for path, mode in secrets_before.items():
                path.chmod(mode)


def private_files() -> list:
    from casework import manifest as manifest_module
    from private_paths import private_paths
    toolchain = json.loads((BUILD / "grading" / "toolchain.json").read_text())
    return private_paths(toolchain, manifest_module.load(ASSIGNMENT))


def main():
    global BUILD, WORK
    folders = project_paths.command_line_folders("build", "work")
    BUILD, WORK = folders["build"], folders["work"]
    unittest.main(verbosity=2)


if __name__ == "__main__":
    main()
