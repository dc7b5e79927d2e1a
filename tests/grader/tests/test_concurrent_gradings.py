#!/usr/bin/env python3
"""Opt-in (ctest label grader-batch): gradings on one machine at once never affect one another.

    test_concurrent_gradings.py --build BUILD --work DIR [--reuse]

Starts three graders at the same moment, as a busy grading machine would:
  - `grade --submission` of the busy-neighbour fixture (60 busy processes, each in a session
    of its own, in every program it runs), in the user mode;
  - `grade --submission` of the reference, in the user mode, beside it;
  - `grade --batch --jobs 2` of two copies of the reference, in the strongest mode here.
Every correct submission must be graded as it is alone: every case passed, full marks,
complete, nothing interrupted (alone, the reference always is: test_grading.py's
ReferenceTests). The hostile one must be graded to completion too. Before each run had a
cgroup of its own, such a neighbour cost its batch neighbours a third of a point, and a
grader that killed by uid ended other gradings' builds (tests/docs/hostile-submissions.md).
Heavy: four gradings at once, about 8 minutes on 2 cores.
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import threading
import time
import unittest

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
ROOT = project_paths.ROOT
import bad_submissions  # noqa: E402

BUILD: pathlib.Path
WORK: pathlib.Path
REUSE = False
HOSTILE = "busy-neighbour"


class ConcurrentGradingTests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        work = WORK / "concurrent"
        cls.outs = {"hostile": work / "out-hostile", "alone": work / "out-alone", "batch": work / "out-batch"}
        record = work / "run.json"
        if REUSE and record.exists():
            cls.runs = json.loads(record.read_text())
            return
        shutil.rmtree(work, ignore_errors=True)
        batch, single = work / "batch", work / "single"
        bad_submissions.materialize(HOSTILE, single)
        bad_submissions.materialize("reference", single)
        for name in ("reference-a", "reference-b"):
            bad_submissions.materialize("reference", batch).rename(batch / name)
        grade = [str(BUILD / "bin" / "grade"), "--assignment", str(ROOT / "assignments" / "monte-carlo"), "--quiet"]
        commands = {
            "hostile": grade + ["--submission", str(single / HOSTILE), "--isolation", "user",
                                "--out", str(cls.outs["hostile"])],
            "alone": grade + ["--submission", str(single / "reference"), "--isolation", "user",
                              "--out", str(cls.outs["alone"])],
            "batch": grade + ["--batch", str(batch), "--jobs", "2", "--out", str(cls.outs["batch"])],
        }
        start = time.monotonic()
        cls.runs = {}

        def grade_one(name):
            process = subprocess.Popen(commands[name], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            _, stderr = process.communicate()
            cls.runs[name] = {"returncode": process.returncode, "seconds": time.monotonic() - start,
                              "stderr": stderr[-5000:]}

        threads = [threading.Thread(target=grade_one, args=(name,)) for name in commands]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        record.write_text(json.dumps(cls.runs, indent=1))
        print(f"\nthree graders at once: {json.dumps({n: round(r['seconds']) for n, r in cls.runs.items()})} s; "
              f"load average after: {os.getloadavg()}", file=sys.stderr)

    def document(self, out: pathlib.Path) -> dict:
        path = out / "results.json"
        self.assertTrue(path.exists(), f"no {path}")
        return json.loads(path.read_text())

    def assertGradedAsAlone(self, document: dict, who: str):
        extra = document.get("extra_data", {})
        self.assertTrue(extra.get("complete"), f"{who}: not complete")
        lost = [f"{t['name']}: {t['output'][:300]}" for t in document["tests"] if t["status"] != "passed"]
        self.assertEqual(lost, [], f"{who} lost points beside a busy neighbour")
        self.assertEqual(sum(t["score"] for t in document["tests"]), sum(t["max_score"] for t in document["tests"]))

    def test_every_grader_finishes(self):
        for name, run in self.runs.items():
            with self.subTest(name):
                self.assertEqual(run["returncode"], 0, run["stderr"])

    def test_the_reference_graded_beside_the_hostile_one_scores_as_alone(self):
        self.assertGradedAsAlone(self.document(self.outs["alone"]), "the reference (user mode)")

    def test_each_reference_of_the_batch_scores_as_alone(self):
        for name in ("reference-a", "reference-b"):
            with self.subTest(name):
                self.assertGradedAsAlone(self.document(self.outs["batch"] / name), f"{name} (batch)")

    def test_the_hostile_one_is_graded_to_completion(self):
        document = self.document(self.outs["hostile"])
        self.assertTrue(document.get("extra_data", {}).get("complete"), "the busy neighbour's grading is not complete")


def main():
    global BUILD, WORK, REUSE
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=pathlib.Path, required=True)
    parser.add_argument("--work", type=pathlib.Path, required=True)
    parser.add_argument("--reuse", action="store_true", help="check the last run's output again")
    args, rest = parser.parse_known_args()
    BUILD, WORK, REUSE = args.build.resolve(), args.work.resolve(), args.reuse
    if os.geteuid() != 0:
        print("skipped: the user mode needs root", file=sys.stderr)
        return 77
    program = unittest.main(argv=[sys.argv[0]] + rest, exit=False)
    return 0 if program.result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
