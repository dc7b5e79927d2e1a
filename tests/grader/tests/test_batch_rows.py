#!/usr/bin/env python3
"""A batch never records an interrupted grading as a grade (batch.py): its summary.csv row has
no score and says NOT COMPLETE, the other submissions are graded, and the batch exits 3.

Each submission's `grade` process is replaced by a stand-in that writes the results.json a
real one would (complete, or interrupted with exit 3): no build, no render.
"""
from __future__ import annotations

import csv
import json
import pathlib
import subprocess
import sys
import tempfile
import unittest
from types import SimpleNamespace
from unittest import mock

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
import batch  # noqa: E402


def fake_grade(argv, **kwargs):
    """What `grade --submission DIR --out OUT` leaves: "interrupted" submissions stop as interrupted."""
    folder = pathlib.Path(argv[argv.index("--submission") + 1])
    out = pathlib.Path(argv[argv.index("--out") + 1])
    out.mkdir(parents=True, exist_ok=True)
    interrupted = folder.name.startswith("interrupted")
    document = {"score": 6, "tests": [{"name": "A1.1 case", "score": 6, "max_score": 6, "status": "passed",
                                       "extra_data": {"kind": "passed"}}],
                "extra_data": {"max_score": 6, "complete": not interrupted}}
    if interrupted:
        document["extra_data"]["interrupted"] = "trace was ended from outside the sandbox twice: it was killed by SIGKILL"
    (out / "results.json").write_text(json.dumps(document))
    return subprocess.CompletedProcess(argv, 3 if interrupted else 0, "", "grade: the grader was interrupted\n"
                                       if interrupted else "")


class BatchRowTests(unittest.TestCase):
    def run_batch(self, names):
        root = pathlib.Path(tempfile.mkdtemp())
        self.addCleanup(subprocess.run, ["rm", "-rf", str(root)])
        for name in names:
            (root / "in" / name).mkdir(parents=True)
        arguments = SimpleNamespace(batch=root / "in", out=root / "out", shard=None, jobs=2, quiet=True,
                                    toolchain="toolchain.json", assignment="assignment", isolation="auto", cases=None,
                                    gradescope=False, require_full_score=False)
        manifest = SimpleNamespace(cases=[SimpleNamespace(title="A1.1 case")])
        with mock.patch.object(batch.subprocess, "run", side_effect=fake_grade):
            status = batch.grade_batch({}, manifest, arguments, seed=1)
        with open(root / "out" / "summary.csv", newline="") as file:
            rows = {row["name"]: row for row in csv.DictReader(file)}
        return status, rows

    def test_an_interrupted_grading_has_no_score_and_the_batch_exits_3(self):
        status, rows = self.run_batch(["alice", "interrupted-bob"])
        self.assertEqual(status, 3)
        self.assertEqual((rows["alice"]["score"], rows["alice"]["max"]), ("6", "6"))
        self.assertEqual((rows["interrupted-bob"]["score"], rows["interrupted-bob"]["max"]), ("", ""))
        self.assertTrue(rows["interrupted-bob"]["notes"].startswith("NOT COMPLETE, grade it again: trace was ended"))

    def test_a_batch_of_complete_gradings_exits_0(self):
        status, rows = self.run_batch(["alice", "carol"])
        self.assertEqual(status, 0)
        self.assertEqual(len(rows), 2)


if __name__ == "__main__":
    unittest.main(verbosity=2)
