"""How a list of test cases is graded, one after another: the loop the grader, your
check_public.py and the project's studies all run, so a case means the same thing in each.

For every case: a fresh folder out/cases/ID, the case's seeds derived from the grading
seed (manifest.case_seed and confirm_seed), then evaluate.judge_case: render, compare with
the reference, and render once more if the first image is rejected. What differs between
the callers is only how an image is made (the grader runs your program in a sandbox,
check_public.py runs it directly), so that is the one thing they pass in: `steps`.
"""
from __future__ import annotations

import dataclasses
import pathlib
import shutil
import time

from . import evaluate
from .reference_files import files_of


@dataclasses.dataclass
class GradedCase:
    case: object  # manifest.Case
    folder: pathlib.Path  # out/cases/ID: render.exr, comparison.json, pictures
    seed: int  # the first render's seed
    verdict: evaluate.Verdict
    seconds: float


def compare_step(compare_images: str, manifest, case):
    """compare(image, folder, first) for judge_case: the grader's compare-images against the
    case's reference, at the grading's per-case alpha; `first` is the first render's
    comparison.json when `image` is the confirmation render."""
    exr, stats = files_of(manifest, case.render)

    def compare(image: pathlib.Path, folder: pathlib.Path, first: pathlib.Path | None) -> dict:
        return evaluate.run_compare(compare_images, stats, exr, image, case.render.units, manifest.case_alpha(),
                                    folder, confirm=(first, manifest.confirm_alpha) if first else None,
                                    replay_floor=manifest.replay_floor)

    return compare


def grade_cases(manifest, cases, grading_seed: int, out: pathlib.Path, steps, progress=None, first_step: int = 0):
    """Yields a GradedCase for each case, in order, as soon as it is judged (so a caller can
    save its results after every case). steps(case) returns (render, compare) for
    evaluate.judge_case, or a Verdict when the case cannot be run at all (not built, past
    the grading's time bound); it is called only when the case's turn comes."""
    for index, case in enumerate(cases):
        if progress is not None:
            progress.update(first_step + index, case.id)
        start = time.monotonic()
        folder = out / "cases" / case.id
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
        seed = manifest.case_seed(grading_seed, case)
        how = steps(case)
        if isinstance(how, evaluate.Verdict):
            verdict = how
        else:
            render, compare = how
            verdict = evaluate.judge_case(case, (seed, manifest.confirm_seed(grading_seed, case)), folder, render,
                                          compare)
        yield GradedCase(case, folder, seed, verdict, time.monotonic() - start)
