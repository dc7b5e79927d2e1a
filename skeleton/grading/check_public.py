#!/usr/bin/env python3
"""Runs the grader's public test cases on your own build, with the grader's statistics.

From skeleton/, after `cmake --build build`:

    python3 grading/check_public.py                 # every visible test case
    python3 grading/check_public.py --cases A1.2-soft-shadow A1.3-direct-light
    python3 grading/check_public.py --seed 42       # the same seed gives the same verdicts

It renders each visible case of ../assignments/monte-carlo/grading.json with build/bin/trace,
compares the image with the shipped reference using build/bin/compare-images (the very
program and thresholds the grader uses) and writes out/public-tests/report.html (pictures
of where and how your image differs) and results.json. As in the grader, a case whose image
is rejected is rendered once more with fresh seeds, and fails only if that second image is
rejected again in one of the same tests (casework/case_loop.py, the grader's own loop):
chance does not repeat itself, a bug does. One difference from the grader: here every
case is rendered with all of your files, while the grader builds each task's cases with
the reference's files for the other tasks. So a case here fails when any task its render
runs is wrong, often an earlier-numbered one than the task with the bug: run the per-task
tests of each failing case's task (ctest --test-dir build -R A1.3) and start with a task
whose own tests fail (../handouts/faq.md, "Checking your work"). The end-to-end cases are
the same.
"""
from __future__ import annotations

import argparse
import pathlib
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from casework import case_loop, evaluate, manifest as manifest_module, report  # noqa: E402
from casework.progress import ProgressLine  # noqa: E402
from casework.reference_files import StaleReference, verify  # noqa: E402
from casework.results import Results  # noqa: E402

SKELETON = pathlib.Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", type=pathlib.Path, default=SKELETON / "build", help="your build folder")
    parser.add_argument("--assignment", type=pathlib.Path, default=SKELETON.parent / "assignments" / "monte-carlo")
    parser.add_argument("--out", type=pathlib.Path, default=SKELETON / "out" / "public-tests")
    parser.add_argument("--seed", type=int, help="grading seed (default: a fresh one, printed)")
    parser.add_argument("--cases", nargs="+", help="only these test case ids")
    parser.add_argument("--quiet", action="store_true")
    arguments = parser.parse_args(argv)
    trace, compare = arguments.build / "bin" / "trace", arguments.build / "bin" / "compare-images"
    for program in (trace, compare):
        if not program.is_file():
            print(f"check_public: {program} is missing: build first (cmake --build {arguments.build})", file=sys.stderr)
            return 2
    try:
        manifest = manifest_module.load(arguments.assignment, include_hidden=False)
    except manifest_module.ManifestError as error:
        print(f"check_public: {error}", file=sys.stderr)
        return 2
    seed = arguments.seed or manifest_module.fresh_grading_seed()
    cases = [c for c in manifest.cases if c.visibility == "visible" and (not arguments.cases or c.id in arguments.cases)]
    if not cases:
        print("check_public: no visible test case matches --cases; the ids are: " +
              " ".join(c.id for c in manifest.cases if c.visibility == "visible"), file=sys.stderr)
        return 2
    out = arguments.out
    out.mkdir(parents=True, exist_ok=True)
    results = Results(out / "results.json", gradescope=False, extra={
        "gradingSeed": str(seed), "familyAlpha": manifest.family_alpha, "caseAlpha": manifest.case_alpha(),
        "note": "public test cases, rendered with all of your own files"})
    case_dirs = {}
    progress = ProgressLine(len(cases), "test case", enabled=not arguments.quiet)
    start = time.monotonic()
    for case in cases:
        try:
            verify(manifest, case.render, fix="the shipped reference does not match its scene or the "
                           "manifest: get a fresh copy of assignments/ from the course")
        except StaleReference as error:
            print(f"check_public: {error}", file=sys.stderr)
            return 2

    def steps(case):
        """How an image is made here: your build's trace, run directly (the grader runs it in
        a sandbox); the comparison is the grader's own."""
        def render(render_seed: int, folder: pathlib.Path):
            image = folder / "render.exr"
            try:
                run = subprocess.run([str(trace), str(case.render.scene), "-o", str(image)] +
                                     case.render.trace_arguments(render_seed), capture_output=True, text=True,
                                     timeout=case.time_limit * 4)
            except subprocess.TimeoutExpired:
                return None, evaluate.failed_run("crashed", f"trace ran past {case.time_limit * 4:g} s", [])
            (folder / "trace.log").write_text(run.stdout + run.stderr)
            if run.returncode != 0 or not image.is_file():
                return None, evaluate.failed_run("crashed", f"trace exited with status {run.returncode}",
                                                 [run.stderr.strip()[-1500:]])
            return image, None

        return render, case_loop.compare_step(str(compare), manifest, case)

    # The grader's own loop (casework/case_loop.py): a rejected case is rendered again with
    # fresh seeds and fails only if the second render confirms the first.
    for graded in case_loop.grade_cases(manifest, cases, seed, out, steps, progress):
        case, verdict = graded.case, graded.verdict
        case_dirs[case.title] = graded.folder
        results.add(case.title, case.points if verdict.passed else 0.0, case.points, verdict.passed,
                    "\n".join([verdict.summary] + verdict.details), case.visibility,
                    {"kind": verdict.kind, "seed": str(graded.seed), "seconds": round(graded.seconds, 2),
                     "statistics": verdict.statistics})
        results.seconds = time.monotonic() - start
        results.write()
        report.write_report(out / "report.html", "caustic: public test cases", results.document(), case_dirs)
    # Every case is done: results.json stops saying "NOT COMPLETE" (what a run stopped half way leaves).
    results.complete = True
    results.write()
    report.write_report(out / "report.html", "caustic: public test cases", results.document(), case_dirs)
    progress.finish()
    if not arguments.quiet:
        print(report.console_table(results.document()))
        print(f"seed {seed}; report: {out / 'report.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
