#!/usr/bin/env python3
"""A batch never records an interrupted grading as a grade (batch.py): its summary.csv row has
no score and says NOT COMPLETE, the other submissions are graded, and the batch exits 3. A batch
told to stop (SIGTERM, Ctrl-C) passes the signal on to the gradings it runs, starts no other,
and says which rows must be graded again.

Each submission's `grade` process is a stand-in (stand_in_grade.py) that leaves the
results.json a real one would: no build, no render; the whole file runs in a few seconds.
"""
from __future__ import annotations

import csv
import json
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time
import unittest
from types import SimpleNamespace
from unittest import mock

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
import batch  # noqa: E402
import stop_signals  # noqa: E402
from stop_signals import GraderStopped  # noqa: E402

STAND_IN = pathlib.Path(__file__).resolve().parent / "stand_in_grade.py"
ARGUMENTS = dict(shard=None, jobs=2, quiet=True, toolchain="toolchain.json", assignment="assignment",
                 isolation="auto", cases=None, gradescope=False, require_full_score=False)

# The batch in a process of its own, so that a test can send it a signal as a scheduler would.
DRIVER = f"""
import json, pathlib, sys
from types import SimpleNamespace
sys.path.insert(0, {str(STAND_IN.parent)!r})
import project_paths, batch
batch.GRADE = pathlib.Path({str(STAND_IN)!r})
arguments = SimpleNamespace(**json.loads(sys.argv[1]))
arguments.batch, arguments.out = pathlib.Path(arguments.batch), pathlib.Path(arguments.out)
manifest = SimpleNamespace(cases=[SimpleNamespace(title="A1.1 case")])
sys.exit(batch.grade_batch({{}}, manifest, arguments, seed=1))
"""


class BatchRowTests(unittest.TestCase):
    def folders(self, names) -> pathlib.Path:
        root = pathlib.Path(tempfile.mkdtemp())
        self.addCleanup(subprocess.run, ["rm", "-rf", str(root)])
        for name in names:
            (root / "in" / name).mkdir(parents=True)
        return root

    def rows(self, root: pathlib.Path) -> dict:
        with open(root / "out" / "summary.csv", newline="") as file:
            return {row["name"]: row for row in csv.DictReader(file)}

    def run_batch(self, names, before=None):
        root = self.folders(names)
        if before:
            before(root)
        arguments = SimpleNamespace(batch=root / "in", out=root / "out", **ARGUMENTS)
        manifest = SimpleNamespace(cases=[SimpleNamespace(title="A1.1 case")])
        with mock.patch.object(batch, "GRADE", STAND_IN):
            status = batch.grade_batch({}, manifest, arguments, seed=1)
        return status, self.rows(root)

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

    def test_an_earlier_batchs_results_are_never_read_as_this_gradings(self):
        def earlier_batch(root):  # a complete 6 of 6 left in the same --out by an earlier run
            (root / "out" / "crash-dave").mkdir(parents=True)
            (root / "out" / "crash-dave" / "results.json").write_text(json.dumps(
                {"score": 6, "tests": [], "extra_data": {"max_score": 6, "complete": True}}))
        status, rows = self.run_batch(["crash-dave"], before=earlier_batch)
        self.assertEqual(status, 0)
        self.assertEqual(rows["crash-dave"]["score"], "0")
        self.assertEqual(rows["crash-dave"]["notes"],
                         "the grader failed on this submission (exit 1): Traceback (most recent call last): ...")

    def stop_a_batch(self, number: int, whole_group: bool):
        """Two slow gradings running, two waiting (--jobs 2), then the signal: to the batch alone
        (a scheduler, `timeout`), or to its whole process group (Ctrl-C at a terminal)."""
        root = self.folders(["a-slow", "b-slow", "c", "d"])
        arguments = dict(ARGUMENTS, batch=str(root / "in"), out=str(root / "out"))
        process = subprocess.Popen([sys.executable, "-c", DRIVER, json.dumps(arguments)], stderr=subprocess.PIPE,
                                   text=True, start_new_session=True)
        pids = [root / "out" / name / "pid" for name in ("a-slow", "b-slow")]
        deadline = time.monotonic() + 30
        while not all(p.exists() and p.read_text() for p in pids) and time.monotonic() < deadline:
            time.sleep(0.02)
        self.assertTrue(all(p.exists() for p in pids), "the two slow gradings did not start")
        (os.killpg if whole_group else os.kill)(process.pid, number)
        stderr = process.communicate(timeout=30)[1]
        self.assertEqual(process.returncode, 3, stderr)
        name = signal.Signals(number).name
        self.assertIn(f"grade: the batch was stopped ({name})", stderr)
        for pid in pids:  # each stopped when told, not at the end of its 60 s
            with self.assertRaises(ProcessLookupError, msg=f"grading {pid.parent.name} still runs"):
                os.kill(int(pid.read_text()), 0)
        rows = self.rows(root)
        for slow in ("a-slow", "b-slow"):
            self.assertEqual((rows[slow]["score"], rows[slow]["max"]), ("", ""))
            self.assertEqual(rows[slow]["notes"], f"NOT COMPLETE, grade it again: the grader was interrupted "
                                                  f"(it was sent {name})")
        for waiting in ("c", "d"):
            self.assertEqual((rows[waiting]["score"], rows[waiting]["max"]), ("", ""))
            self.assertEqual(rows[waiting]["notes"], f"NOT GRADED: the batch was stopped ({name}) before this "
                                                     "submission started; grade it again")
            self.assertFalse((root / "out" / waiting / "results.json").exists())

    def test_a_batch_sent_sigterm_stops_its_gradings_starts_no_other_and_exits_3(self):
        self.stop_a_batch(signal.SIGTERM, whole_group=False)

    def test_ctrl_c_reaches_each_grading_twice_and_the_batch_still_exits_3(self):
        self.stop_a_batch(signal.SIGINT, whole_group=True)


class StopHandlerTests(unittest.TestCase):
    """stop_signals' handler, called as the signal would call it."""

    def setUp(self):
        previous = {number: signal.getsignal(number) for number in (signal.SIGTERM, signal.SIGINT)}
        self.addCleanup(lambda: [signal.signal(number, handler) for number, handler in previous.items()])
        stop_signals.stop_when_told()
        self.handler = signal.getsignal(signal.SIGTERM)

    def test_a_second_signal_never_cuts_the_first_ones_clean_up(self):
        with self.assertRaisesRegex(GraderStopped, "it was sent SIGTERM"):
            self.handler(signal.SIGTERM, None)
        self.assertIsNone(self.handler(signal.SIGINT, None))  # the clean-up goes on

    def test_a_signal_after_the_grading_is_complete_leaves_the_grade_as_it_is(self):
        stop_signals.grading_complete()
        self.assertIsNone(self.handler(signal.SIGTERM, None))


if __name__ == "__main__":
    unittest.main(verbosity=2)
