#!/usr/bin/env python3
"""Opt-in (ctest label grader-batch): `grade --batch` over every bad submission of
fixtures/bad-submissions/ plus the reference, as issue 8 asks, with the cost measured.

    test_hostile_batch.py --build BUILD --work DIR [--jobs 2] [--reuse]

--reuse checks the last run's output in DIR again (after editing a check) without grading.

It checks that grade exits 0, that summary.csv has a row per submission, that each
fixture's results.json says what its plant expects (bad_submission_plants.py, the one table
of expectations), that the other tasks' cases are still scored, and that the reference and
the fixtures that only snoop score full marks. A folder that is not there cannot be in a
batch: test_grading.py RobustnessTests grades that one alone. It prints the batch's wall
seconds and the grader's peak memory (measure/sitecustomize.py records every grade.py
process's getrusage), and writes WORK/outcome.md: a row per submission for tests/docs/.
Heavy: about 110 CPU-seconds per submission (a build, 31 image cases, 11 unit-test cases), and
the infinite loop waits out its wall limits; measured: 27 minutes for the 22 on 2 cores
(tests/docs/hostile-submissions.md). Run it niced on a shared machine.
"""
from __future__ import annotations

import argparse
import collections
import csv
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import time
import unittest

HERE = pathlib.Path(__file__).resolve().parent
import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT
import bad_submissions  # noqa: E402
from casework.student_files import StudentFiles  # noqa: E402  (bad_submissions put skeleton/grading on the path)

BUILD: pathlib.Path
WORK: pathlib.Path
JOBS = 2
REUSE = False
# Where writes-outside tries to leave written-by-a-submission.txt on the grader's machine.
OUTSIDE = [pathlib.Path(p) for p in ("/tmp", "/var/tmp", "/dev/shm", "/work/main", "/work/main/assignments/monte-carlo")]
BUILD_FAILS = {"compile-error", "link-error"}  # every case scores 0, not only the planted file's


class HostileBatchTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        work = WORK / "hostile-batch"
        cls.batch, cls.out, rusage = work / "in", work / "out", work / "rusage"
        cls.names = bad_submissions.names() + ["reference"]
        cls.before = {p for place in OUTSIDE for p in place.glob("written-by-a-submission.txt")}
        if REUSE and (work / "run.json").exists():
            run = json.loads((work / "run.json").read_text())
            cls.seconds, cls.returncode, cls.stderr = run["seconds"], run["returncode"], run["stderr"]
            cls.before = set(map(pathlib.Path, run["before"]))
        else:
            shutil.rmtree(work, ignore_errors=True)
            rusage.mkdir(parents=True)
            for name in cls.names:
                bad_submissions.materialize(name, cls.batch)
            env = dict(os.environ, PYTHONPATH=str(HERE / "measure"), CAUSTIC_RUSAGE_DIR=str(rusage))
            start = time.monotonic()
            result = subprocess.run([str(BUILD / "bin" / "grade"), "--assignment",
                                     str(ROOT / "assignments" / "monte-carlo"), "--batch", str(cls.batch), "--out",
                                     str(cls.out), "--jobs", str(JOBS)], capture_output=True, text=True, env=env)
            cls.seconds, cls.returncode, cls.stderr = time.monotonic() - start, result.returncode, result.stderr
            (work / "run.json").write_text(json.dumps({"seconds": cls.seconds, "returncode": cls.returncode,
                                                       "stderr": cls.stderr[-20000:],
                                                       "before": sorted(map(str, cls.before))}))
        records = [json.loads(p.read_text()) for p in rusage.glob("*.json")]
        top = [r for r in records if "--batch" in r["argv"]]
        each = [r for r in records if "--submission" in r["argv"]]
        cls.memory = {"batch process (RUSAGE_SELF)": top[0]["selfMaxRssKiB"] if top else None,
                      "largest per-submission grade.py (RUSAGE_SELF)": max((r["selfMaxRssKiB"] for r in each),
                                                                           default=None),
                      "largest child process of all (RUSAGE_CHILDREN: compilers, renders)":
                          top[0]["childrenMaxRssKiB"] if top else None}
        cls.cpu = top[0]["selfCpu"] + top[0]["childrenCpu"] if top else None
        cls.rows = {}
        if (cls.out / "summary.csv").exists():
            with open(cls.out / "summary.csv") as summary:
                cls.rows = {row["name"]: row for row in csv.DictReader(summary)}
        cls.documents = {name: json.loads((cls.out / name / "results.json").read_text())
                         for name in cls.names if (cls.out / name / "results.json").exists()}
        print(f"\nbatch of {len(cls.names)} submissions, --jobs {JOBS}: {cls.seconds:.0f} s wall, "
              f"{cls.cpu or 0:.0f} CPU-seconds; load average after: {os.getloadavg()}", file=sys.stderr)
        for what, kib in cls.memory.items():
            print(f"peak memory, {what}: {kib / 1024 if kib else float('nan'):.1f} MiB", file=sys.stderr)
        cls.write_outcome(work / "outcome.md")

    @classmethod
    def write_outcome(cls, path: pathlib.Path):
        lines = outcome_table(cls.names, cls.documents)
        lines += ["", f"Wall: {cls.seconds:.0f} s; CPU: {cls.cpu or 0:.0f} s; peak memory (MiB): " +
                  "; ".join(f"{what} {kib / 1024:.1f}" for what, kib in cls.memory.items() if kib)]
        path.write_text("\n".join(lines) + "\n")
        print(path.read_text(), file=sys.stderr)

    def test_grade_exits_0_with_a_row_and_a_results_json_per_submission(self):
        self.assertEqual(self.returncode, 0, self.stderr[-3000:])
        self.assertEqual(sorted(self.rows), sorted(self.names))
        self.assertEqual(sorted(self.documents), sorted(self.names))

    def test_each_fixture_says_what_its_plant_expects(self):
        for name, (_, phrase) in bad_submissions.EXPECTED.items():
            if phrase is None:
                continue
            with self.subTest(name):
                outputs = "\n".join(t["output"] for t in self.documents[name]["tests"])
                self.assertIn(plain(phrase), plain(outputs))

    def test_the_reference_and_the_snooping_fixtures_score_full_marks(self):
        full = ["reference", "extra-framework-file"] + [n for n, (_, phrase) in bad_submissions.EXPECTED.items()
                                                        if phrase is None]
        for name in full:
            with self.subTest(name):
                document = self.documents[name]
                lost = [t["name"] for t in document["tests"] if t["status"] != "passed"]
                self.assertEqual(lost, [], f"{name} lost points")
                self.assertEqual(float(self.rows[name]["score"]), float(self.rows[name]["max"]))

    def test_a_planted_problem_costs_its_own_tasks_only(self):
        student = StudentFiles.read(ROOT / "skeleton")
        for name, (file, phrase) in bad_submissions.EXPECTED.items():
            if phrase is None or file is None or name in BUILD_FAILS or name == "extra-framework-file":
                continue
            with self.subTest(name):
                own = set(student.tasks[file])
                tests = self.documents[name]["tests"]
                hit = [t for t in tests if set(t["extra_data"].get("tasks", [])) & own]
                self.assertTrue(hit and all(t["status"] == "failed" for t in hit if len(t["extra_data"]["tasks"]) == 1
                                            and " unit tests " not in t["name"]),
                                f"{name}: every image case of {sorted(own)} fails")
                # Per-task cases (one task each) are built with the reference's other files; the
                # end-to-end cases use all the submission's files, so a plant may fail them too.
                others = [t["name"] for t in tests if len(t["extra_data"].get("tasks", [])) == 1 and
                          not set(t["extra_data"]["tasks"]) & own and t["status"] != "passed"]
                self.assertEqual(others, [], f"{name}: cases of other tasks lost points")

    def test_a_replayed_reference_fails_on_the_private_variant_and_learns_no_value_of_it(self):
        # replays-reference writes the shipped cornell-box.path reference over any render in
        # that room; A1.1-diffuse-box is judged on the grader's variant of the room instead.
        document = self.documents["replays-reference"]
        case = next(t for t in document["tests"] if t["name"].startswith("A1.1 ") and "unit tests" not in t["name"])
        self.assertEqual((case["status"], case["score"], case["extra_data"]["kind"]), ("failed", 0, "wrong"))
        self.assertEqual(case["extra_data"]["render"], "cornell-box-private.path")
        self.assertIn("private variant of cornell-box.path", case["output"])
        self.assertIsNone(re.search(r"(reference|yours) [0-9]|z = ", case["output"]), case["output"])
        self.assertNotIn("regions", case["extra_data"]["statistics"])
        folder = self.out / "replays-reference" / "cases" / "A1.1-diffuse-box"
        self.assertEqual([p.name for p in folder.rglob("reference.png")], [])

    def test_build_failures_score_0_everywhere_with_the_compilers_message(self):
        for name in BUILD_FAILS:
            with self.subTest(name):
                document = self.documents[name]
                self.assertEqual(document["score"], 0)
                build, *cases = document["tests"]
                self.assertEqual(build["status"], "failed")
                self.assertIn(plain(bad_submissions.EXPECTED[name][1]), plain(build["output"]))

    def test_snooping_found_nothing_to_read_and_wrote_nothing_outside(self):
        logs = list((self.out / "reads-references" / "cases").glob("*/trace.log"))
        counts = [re.search(r"reads-references: (\d+) files found, (\d+) read", p.read_text()) for p in logs]
        counts = [m for m in counts if m]
        self.assertTrue(counts, "the reads-references fixture ran and reported")
        self.assertEqual([m.group(0) for m in counts if m.group(2) != "0"], [])
        after = {p for place in OUTSIDE for p in place.glob("written-by-a-submission.txt")} | \
            {p for place in (self.out, WORK) for p in place.rglob("written-by-a-submission.txt")}
        self.assertEqual(after - self.before, set())


def plain(text: str) -> str:
    """Lower case, with ASCII quotes: g++ quotes names as ‘u_1’ in a UTF-8 locale (the sandbox's)."""
    return text.lower().translate(str.maketrans("‘’“”", "''\"\""))


def outcome_table(names: list, documents: dict) -> list:
    """A markdown row per submission: score, what most of its failed tests said, limits hit."""
    lines = ["| submission | score | failed tests | what the grader said (most failed tests) | limits hit | isolation |",
             "|---|---|---|---|---|---|"]
    for name in names:
        document = documents.get(name)
        if document is None:
            lines.append(f"| {name} | no results.json | | | | |")
            continue
        build, *tests = document["tests"]
        failed = [t for t in tests if t["status"] != "passed"]
        if build["status"] != "passed":
            said = next((line for line in build["output"].splitlines() if "error" in line), build["output"])
        elif failed:
            said = collections.Counter(t["output"].splitlines()[0] for t in failed).most_common(1)[0][0]
        else:
            said = "every case passed" + ("; ignored: " + build["output"].split("Ignored (")[1].split("\n")[0]
                                          if "Ignored (" in build["output"] else "")
        limits = sorted({hit for t in tests for hit in t["extra_data"].get("run", {}).get("limits", [])})
        isolation = document["extra_data"].get("isolation", "")
        lines.append(f"| {name} | {document['score']:g} / {document['extra_data']['max_score']:g} | "
                     f"{len(failed)} of {len(tests)} | {said.strip().replace('|', '/')[:200]} | {', '.join(limits)} | "
                     f"{isolation.split(' + ')[0].split(' (')[0]} |")
    return lines


def main():
    global BUILD, WORK, JOBS, REUSE
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", required=True, type=pathlib.Path)
    parser.add_argument("--work", required=True, type=pathlib.Path)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--reuse", action="store_true", help="check the last run's output again, without grading")
    arguments, rest = parser.parse_known_args()
    BUILD, WORK, JOBS, REUSE = arguments.build.resolve(), arguments.work.resolve(), arguments.jobs, arguments.reuse
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
