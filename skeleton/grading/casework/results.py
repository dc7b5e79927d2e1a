"""results.json in Gradescope's format, rewritten whole after every test case.

Gradescope reads `score`, `execution_time`, `output`, `visibility`, `stdout_visibility` and
`tests[]` (each: `name`, `score`, `max_score`, `status`, `output`, `visibility`, `extra_data`).
The file is written to a temporary name and renamed, so a reader (or a grader killed half
way) only ever finds a valid file, holding every case finished so far. Until the grading
has reached every case, `extra_data.complete` is false and the first line of `output` says
the grading is not complete: a file left by a grader that was killed or interrupted never
reads as a finished grading.
"""
from __future__ import annotations

import json
import os
import pathlib


class Results:
    def __init__(self, path: pathlib.Path, *, gradescope: bool, extra: dict):
        self.path, self.gradescope, self.extra = path, gradescope, extra
        self.tests: list[dict] = []
        self.notes: list[str] = []
        self.seconds = 0.0
        self.complete = False  # set by the grading when every case has been graded
        self.interrupted: str | None = None  # why the grading stopped before that (the grader's fault)

    def add(self, name: str, score: float, max_score: float, passed: bool, output: str, visibility: str,
            extra_data: dict):
        if self.gradescope and visibility != "visible":
            # Only the verdict goes to Gradescope for cases students must not see in detail;
            # the full report stays with the course staff (report.html).
            output = output.splitlines()[0] if output else ""
            extra_data = {"kind": extra_data.get("kind"), "seconds": extra_data.get("seconds")}
        self.tests.append({"name": name, "score": round(score, 4), "max_score": max_score,
                           "status": "passed" if passed else "failed", "output": output,
                           "visibility": visibility, "extra_data": extra_data})
        self.write()

    @property
    def score(self) -> float:
        return round(sum(t["score"] for t in self.tests), 4)

    @property
    def max_score(self) -> float:
        return round(sum(t["max_score"] for t in self.tests), 4)

    def document(self) -> dict:
        lines = [self._score_line()] + self.notes
        if self.interrupted:
            lines.insert(0, f"NOT COMPLETE: the grader was interrupted ({self.interrupted}); {len(self.tests)} "
                            "test cases were graded before that. This is not your grade: the course staff "
                            "will grade your submission again.")
        elif not self.complete:
            lines.insert(0, f"NOT COMPLETE: the grading is still running or was stopped; {len(self.tests)} test "
                            "cases graded so far.")
        return {"score": self.score, "execution_time": round(self.seconds, 1), "output": "\n".join(lines),
                "visibility": "visible", "stdout_visibility": "hidden", "tests": self.tests,
                "extra_data": dict(self.extra, max_score=self.max_score, complete=self.complete,
                                   **({"interrupted": self.interrupted} if self.interrupted else {}))}

    def _score_line(self) -> str:
        if not self.gradescope:
            return f"Score {self.score:g} of {self.max_score:g}."
        # What students see before the due date: the visible cases' points alone, so the
        # line tells nothing of how the hidden and later cases went.
        shown = [t for t in self.tests if t["visibility"] == "visible"]
        later = round(sum(t["max_score"] for t in self.tests if t["visibility"] != "visible"), 4)
        return (f"Visible test cases: {round(sum(t['score'] for t in shown), 4):g} of "
                f"{round(sum(t['max_score'] for t in shown), 4):g} points." +
                (f" Another {later:g} points are graded in cases shown later." if later else ""))

    def write(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        temporary = self.path.with_name(self.path.name + ".partial")
        with open(temporary, "w") as out:
            json.dump(self.document(), out, indent=1)
            out.flush()
            os.fsync(out.fileno())
        temporary.replace(self.path)
