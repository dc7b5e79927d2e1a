"""What a student may read of a case graded by a program that holds the reference's code.

A per-task program links the submission's files of one task with the reference's objects of
all the others, and runs the submission's code. That code can read the reference's machine
code in its own memory and write it wherever the grader would show it: in the image (whose
pixels become the report's pictures and the rows' numbers), in its stderr (quoted when it
crashes), in its image header, in its Catch2 report's messages. So such a program yields a
verdict and nothing else a student reads: the words are the grader's, made from the verdict's
kind and counts; its pictures are deleted; a failed case's "where and how" comes from the
submission's own program (all its files, none of the reference's code) run on the same scene,
which is what the student's own build shows too. Course staff keep the sealed render's files
in the case folder (trace.log, comparison.json), which the report does not show.
"""
from __future__ import annotations

import pathlib
import shutil

# What compare-images draws from a render: the report shows these (casework/report.py).
RENDER_PICTURES = ("submission.png", "difference.png", "blocks.png")
OWN_FOLDER = "own"


def sealed_summary(verdict) -> str:
    """The verdict in the grader's words: its kind, and counts no submission chooses freely."""
    statistics = verdict.statistics or {}
    tests, rejected, critical = statistics.get("tests"), statistics.get("rejectedCount"), statistics.get("criticalZ")
    counted = isinstance(tests, int) and isinstance(rejected, int) and isinstance(critical, (int, float))
    if verdict.kind == "passed":
        second = "confirmation" in statistics
        return "passed" + (" on a second render with fresh seeds (the first was rejected by chance)" if second else
                           f": none of {tests} block, region and image tests rejected" if counted else "")
    if verdict.kind == "wrong":
        confirmed = (statistics.get("confirmation") or {}).get("confirmed")
        return ((f"FAILED: {rejected} of {tests} tests rejected (|z| > {critical:.2f})" if counted else
                 "FAILED: your image differs from the reference more than noise can explain") +
                (". Confirmed by a second render with fresh seeds." if confirmed else ""))
    if verdict.kind == "too close":
        return ("FAILED: your image is closer to the reference than a render's own noise allows: a copy of the "
                "reference image, not a render, scores 0")
    if verdict.kind == "refused":
        return "FAILED: the image was refused before any statistics"
    if verdict.kind == "crashed":
        return verdict.summary  # made with describe(quote_program=False): the grader's words only
    return verdict.summary  # not implemented, not built, time bound: the grader's words, task ids it checked


# The verdicts a failed sealed case explains with the submission's own program.
SHOWN_BY_THE_OWN_PROGRAM = ("wrong", "too close", "refused", "crashed")


def sealed_statistics(statistics: dict) -> dict:
    """extra_data's statistics of a sealed case: the counts and the threshold, no value of the image."""
    kept = {k: statistics[k] for k in ("tests", "rejectedCount", "criticalZ", "familyAlpha", "submissionUnits")
            if k in (statistics or {})}
    if "confirmation" in (statistics or {}):
        kept["confirmation"] = {k: statistics["confirmation"].get(k) for k in ("seed", "confirmed", "tests",
                                                                                  "confirmedCount", "criticalZ")}
    return kept


def withdraw_pictures(case_dir: pathlib.Path) -> None:
    """The sealed render's pictures (and its second render's), which the report would show."""
    for folder in (case_dir, case_dir / "confirmation"):
        for name in RENDER_PICTURES:
            (folder / name).unlink(missing_ok=True)


def show_own_pictures(case_dir: pathlib.Path) -> None:
    """The own program's pictures of the scene, where the report shows a case's pictures."""
    for name in RENDER_PICTURES:
        picture = case_dir / OWN_FOLDER / name
        if picture.is_file():
            shutil.copyfile(picture, case_dir / name)


WHY = ("(This case's program holds the reference's code for the other tasks, so only its verdict is shown; what "
       "follows is your own program's render of the same scene, all your files, as your own build gives it.)")
