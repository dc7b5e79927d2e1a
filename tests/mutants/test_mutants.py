#!/usr/bin/env python3
"""The grader fails planted bugs and blames the task that has them (default suite, fast).

    python3 test_mutants.py --build BUILD [--work DIR]

One grading run (one build, one seed) of a submission that carries four mutants at once,
each in its own student file: light-no-cosine (lights.cpp, A1.2), direct-no-inv-pi
(direct_lighting.cpp, A1.3), fresnel-f0-not-squared (optics.cpp, A1.4) and photon-power-missing-pi
(photon_emission.cpp, A2.1). A per-task case is built from its task's files of the
submission and the reference's others, so each of the four cases renders exactly the
program it would render for that mutant alone: the bugs cost one build, not four, and the
run shows the isolation at the same time.
A1.5's case is the control beside the A1.3 bug: A1.5's path tracing (material.cpp) calls
directLighting at every diffuse point, and the file boundary keeps the bug out of it: A1.5's
program takes direct_lighting.cpp from the reference, so it must keep its points, and its
image must be the reference's own image bit for bit (trace-reference, same seed). The unit
tests follow the same boundary: A1.3's fail, A1.5's (a furnace under a point light, which
runs directLighting) pass.

False failures: the control fails a correct program with probability at most the case's
share of the family-wise rate (0.1% / the number of cases, about 6e-5); the four mutants
are gross (each moves a named region of its scene by 10% to 210%, rejected in 40 to 190 of
about 200 tests at seed 7, and confirmed by the second render each rejected case gets) and
the seed is fixed, so the test is deterministic given the build. The full study (label `mutants`, target `mutant-study`) measures every mutant with
many seeds.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "skeleton" / "grading"))
import make_mutant_folders as mutants  # noqa: E402
from casework import manifest as manifest_module  # noqa: E402

MUTANTS = {"light-no-cosine": "A1.2-soft-shadow", "direct-no-inv-pi": "A1.3-direct-light",
           "fresnel-f0-not-squared": "A1.4-glass-caustic", "photon-power-missing-pi": "A2.1-diffuse-box"}
CONTROL = "A1.5-diffuse-box"
# A1.3's unit tests fail with its bug; A1.5's, whose furnace test runs directLighting under
# a point light, are linked like A1.5's image cases (the reference's direct_lighting.cpp)
# and pass.
UNIT_CASES = {"A1.3-unit-tests": False, "A1.5-unit-tests": True}
SEED = 7
BUILD = WORK = None


def combined_submission(destination: pathlib.Path) -> pathlib.Path:
    """The reference's student files with the four mutants' edits, one per file."""
    folder = mutants.materialize("reference", destination).rename(destination / "four-mutants")
    for name in MUTANTS:
        mutant = mutants.Mutant.read(name)
        path = folder / mutant.file
        path.write_text(mutant.apply(path.read_text()))
    return folder


class MutantGradingTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        work = pathlib.Path(tempfile.mkdtemp(prefix="mutants-", dir=WORK))
        submission = combined_submission(work / "submissions")
        cls.out = work / "graded"
        command = [str(BUILD / "bin" / "grade"), "--assignment", str(ROOT / "assignments" / "monte-carlo"),
                   "--submission", str(submission), "--out", str(cls.out), "--seed", str(SEED), "--quiet",
                   "--cases", *MUTANTS.values(), CONTROL, *UNIT_CASES]
        cls.run_result = subprocess.run(command, capture_output=True, text=True)
        if cls.run_result.returncode == 3 and "regenerate" in cls.run_result.stderr:
            raise unittest.SkipTest("a reference is stale or missing: " + cls.run_result.stderr.strip())
        cls.results = json.loads((cls.out / "results.json").read_text()) if cls.run_result.returncode == 0 else None

    def setUp(self):
        self.assertEqual(self.run_result.returncode, 0, self.run_result.stderr)

    def case(self, case_id: str) -> dict:
        title = next((c.title for c in manifest_module.load(ROOT / "assignments" / "monte-carlo").cases
                      if c.id == case_id), None)
        if title is None:  # a unit-test case: "A1.5 unit tests (in-process): N of M passed"
            task = case_id.removesuffix("-unit-tests")
            matching = [t for t in self.results["tests"] if t["name"].startswith(f"{task} unit tests")]
            self.assertEqual(len(matching), 1, f"one graded case of {case_id}")
            return matching[0]
        matching = [t for t in self.results["tests"] if t["name"] == title]
        self.assertEqual(len(matching), 1, f"one graded case of {case_id}")
        return matching[0]

    def test_each_mutant_loses_its_own_tasks_points_as_wrong(self):
        for name, case_id in MUTANTS.items():
            with self.subTest(mutant=name):
                test = self.case(case_id)
                self.assertEqual(test["score"], 0, f"{name}: {test['output'][:400]}")
                self.assertEqual(test["extra_data"]["kind"], "wrong", f"{name}: {test['output'][:400]}")
                # A rejected first render is rendered again; a bug is confirmed by the second.
                confirmation = test["extra_data"]["statistics"].get("confirmation", {})
                self.assertTrue(confirmation.get("confirmed"), f"{name}: {confirmation}")
                self.assertIn("Confirmed by a second render", test["output"])
                # Its program holds the reference's code: the grader's words only, then the
                # submission's own program on the same scene (tests/grader/sealed_cases.py).
                sealed, _, own = test["output"].partition("Your own program: ")
                self.assertTrue(own, f"{name}: no own-program view: {test['output'][:400]}")
                self.assertNotIn("yours", sealed, f"{name}: a value of the sealed render is quoted")

    def test_the_unit_tests_blame_the_task_with_the_bug_and_not_its_caller(self):
        for case_id, passes in UNIT_CASES.items():
            with self.subTest(case=case_id):
                test = self.case(case_id)
                self.assertEqual(test["score"] == test["max_score"], passes, test["output"][:800])

    def test_the_task_that_calls_the_buggy_file_keeps_its_points_and_renders_the_reference_s_image(self):
        test = self.case(CONTROL)
        self.assertEqual(test["status"], "passed", test["output"][:800])
        manifest = manifest_module.load(ROOT / "assignments" / "monte-carlo")
        case = next(c for c in manifest.cases if c.id == CONTROL)
        toolchain = json.loads((BUILD / "grading" / "toolchain.json").read_text())
        theirs = self.out / "cases" / CONTROL / "render.exr"
        ours = theirs.with_name("trace-reference.exr")
        subprocess.run([toolchain["traceReference"], str(case.render.scene), "-o", str(ours)] +
                       case.render.trace_arguments(manifest.case_seed(SEED, case)), check=True,
                       capture_output=True)
        same = subprocess.run([str(BUILD / "tests" / "compare_exr_pixels"), str(theirs), str(ours)],
                              capture_output=True, text=True)
        self.assertEqual(same.returncode, 0, same.stdout + same.stderr)


def main() -> int:
    global BUILD, WORK
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", required=True, type=pathlib.Path, help="the build tree holding bin/grade")
    parser.add_argument("--work", type=pathlib.Path, help="where the submission and the results go")
    arguments, rest = parser.parse_known_args()
    BUILD = arguments.build.resolve()
    if arguments.work:
        arguments.work.mkdir(parents=True, exist_ok=True)
        WORK = arguments.work
    program = unittest.main(argv=[sys.argv[0]] + rest, exit=False)
    result = program.result
    if result.skipped and not result.failures and not result.errors and result.testsRun == len(result.skipped):
        return 77
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
