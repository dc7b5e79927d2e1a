#!/usr/bin/env python3
"""The grader fails planted bugs and blames the task that has them (default suite, fast).

    python3 test_mutants.py --build BUILD [--work DIR]

One grading run (one build, one seed) of a submission that carries three mutants at once,
each in its own student file: light-no-cosine (lights.cpp, A1.2), fresnel-f0-not-squared
(optics.cpp, A1.4) and photon-power-missing-pi (photon_emission.cpp, A2.1). A per-task
case is built from its task's files of the submission and the reference's others, so each
of the three cases renders exactly the program it would render for that mutant alone: the
three bugs cost one build, not three, and the run shows the isolation at the same time.
A1.3's case is the control: material.cpp is the reference's, and the case renders the same
scene as A1.2's, so it must keep its points although lights.cpp is wrong.

False failures: the control fails a correct program with probability at most the case's
share of the family-wise rate (0.1% / the number of cases, about 6e-5); the three mutants
are gross (each moves a named region of its scene by 10% to 70%, rejected in 40 to 190 of
about 200 tests at seed 7) and the seed is fixed, so the test is deterministic given the
build. The full study (label `mutants`, target `mutant-study`) measures every mutant with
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

MUTANTS = {"light-no-cosine": "A1.2-soft-shadow", "fresnel-f0-not-squared": "A1.4-glass-caustic",
           "photon-power-missing-pi": "A2.1-diffuse-box"}
CONTROL = "A1.3-direct-light"
SEED = 7
BUILD = WORK = None


def combined_submission(destination: pathlib.Path) -> pathlib.Path:
    """The reference's student files with the three mutants' edits, one per file."""
    folder = mutants.materialize("reference", destination).rename(destination / "three-mutants")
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
                   "--cases", *MUTANTS.values(), CONTROL]
        cls.run_result = subprocess.run(command, capture_output=True, text=True)
        if cls.run_result.returncode == 3 and "regenerate" in cls.run_result.stderr:
            raise unittest.SkipTest("a reference is stale or missing: " + cls.run_result.stderr.strip())
        cls.results = json.loads((cls.out / "results.json").read_text()) if cls.run_result.returncode == 0 else None

    def setUp(self):
        self.assertEqual(self.run_result.returncode, 0, self.run_result.stderr)

    def case(self, case_id: str) -> dict:
        title = next(c.title for c in manifest_module.load(ROOT / "assignments" / "monte-carlo").cases
                     if c.id == case_id)
        matching = [t for t in self.results["tests"] if t["name"] == title]
        self.assertEqual(len(matching), 1, f"one graded case of {case_id}")
        return matching[0]

    def test_each_mutant_loses_its_own_tasks_points_as_wrong(self):
        for name, case_id in MUTANTS.items():
            with self.subTest(mutant=name):
                test = self.case(case_id)
                self.assertEqual(test["score"], 0, f"{name}: {test['output'][:400]}")
                self.assertEqual(test["extra_data"]["kind"], "wrong", f"{name}: {test['output'][:400]}")

    def test_a_task_in_an_untouched_file_keeps_its_points(self):
        test = self.case(CONTROL)
        self.assertEqual(test["status"], "passed", test["output"][:800])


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
