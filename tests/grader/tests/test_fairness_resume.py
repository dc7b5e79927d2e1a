#!/usr/bin/env python3
"""The fairness study resumes only what still holds (studies/fairness_study.py): a row kept from
an earlier run counts only if its case is still judged on the same render. A case moved onto a
private variant since (tests/grader/hidden/test-cases.json, "privateVariants") is graded again,
never pooled with rows of the render it left; a half-done grading is graded again too.

Rows are written here by hand: no build, no render.
"""
from __future__ import annotations

import csv
import pathlib
import tempfile
import unittest
from types import SimpleNamespace

import project_paths  # noqa: F401  (puts the studies on sys.path)
import fairness_study  # noqa: E402

FIELDS = ["seed", "case", "render", "passed", "firstPassed", "maxAbsZ", "criticalZ", "tests", "above3", "above4",
          "abovecritical", "secondConfirmed", "secondWorstZ"]


def row(seed, case, render, passed=True):
    return {"seed": seed, "case": case, "render": render, "passed": passed, "firstPassed": passed, "maxAbsZ": 4.0,
            "criticalZ": 5.5, "tests": 200, "above3": 1, "above4": 0, "abovecritical": 0, "secondConfirmed": "",
            "secondWorstZ": ""}


def manifest(**renders):
    return SimpleNamespace(cases=[SimpleNamespace(id=case, render=SimpleNamespace(id=render))
                                  for case, render in renders.items()])


class ResumeTests(unittest.TestCase):
    def setUp(self):
        folder = tempfile.TemporaryDirectory(prefix="caustic-fairness-resume-")
        self.addCleanup(folder.cleanup)
        self.folder = pathlib.Path(folder.name)
        self.csv = self.folder / "fairness.csv"

    def write(self, rows, fields=FIELDS):
        with open(self.csv, "w", newline="") as out:
            writer = csv.DictWriter(out, fieldnames=fields, extrasaction="ignore")
            writer.writeheader()
            writer.writerows(rows)

    def test_rows_of_the_render_a_case_is_judged_on_are_kept(self):
        self.write([row(1, "A", "a.path"), row(1, "B", "b.gather", passed=False), row(2, "A", "a.path")])
        rows, failures = fairness_study._completed_rows(self.csv, manifest(A="a.path", B="b.gather"), [1, 2])
        self.assertEqual([(r["seed"], r["case"]) for r in rows], [("1", "A"), ("1", "B")])  # seed 2 half done
        self.assertEqual(failures, {1: ["B"]})

    def test_a_case_moved_to_a_private_variant_is_graded_again(self):
        self.write([row(1, "A", "a.path"), row(1, "B", "b.gather"), row(2, "A", "a.path"), row(2, "B", "b.gather")])
        rows, failures = fairness_study._completed_rows(self.csv, manifest(A="a.path", B="b-private.gather"), [1, 2])
        self.assertEqual(rows, [])
        self.assertEqual(failures, {})
        # A study of the unmoved case alone keeps its rows.
        rows, _ = fairness_study._completed_rows(self.csv, manifest(A="a.path"), [1, 2])
        self.assertEqual(len(rows), 2)

    def test_rows_written_before_renders_were_kept_are_graded_again(self):
        self.write([row(1, "A", "a.path")], fields=[f for f in FIELDS if f != "render"])
        self.assertEqual(fairness_study._completed_rows(self.csv, manifest(A="a.path"), [1]), ([], {}))


if __name__ == "__main__":
    unittest.main()
