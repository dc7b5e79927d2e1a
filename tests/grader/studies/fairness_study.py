#!/usr/bin/env python3
"""Fairness study: how often does the grader fail a CORRECT solution?

    fairness_study.py --toolchain BUILD/grading/toolchain.json --assignment assignments/monte-carlo
                      --seeds 200 [--jobs 2] [--out DIR]

Builds the reference once, as the grader builds a submission, then grades it with many
grading seeds (every test case, each with its own seed), and reports:
  - the submissions failed (any case lost points): the measured family-wise false-failure
    rate, with a 95% Clopper-Pearson interval;
  - per test case: failures, the largest |z| seen against its threshold;
  - pooled over all block, region and image tests: how often |z| exceeded 3, 4 and the
    threshold, against the normal law's rate, which tells whether the tails are calibrated
    far beyond what a few hundred gradings can show directly.
Writes DIR/fairness.csv (one row per seed and case) and DIR/fairness.md after every
completed grading; run again with the same DIR, it keeps the gradings already there and
grades only the seeds still missing (a study of hours survives an interruption). A kept row
names the render its case was judged on: a case since moved onto a private variant is graded
again, never pooled with rows of the render it left.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import csv
import dataclasses
import json
import math
import pathlib
import shutil
import sys
import tempfile
import time

HERE = pathlib.Path(__file__).resolve().parent  # tests/grader/studies: beside the grader it measures
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE.parents[2] / "skeleton" / "grading"))
from proportion_interval import clopper_pearson, normal_two_sided_tail  # noqa: E402
from casework import case_loop, manifest as manifest_module, reference_files  # noqa: E402
import submission_build  # noqa: E402
from grading_run import case_group, case_steps  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--toolchain", required=True, type=pathlib.Path)
    parser.add_argument("--assignment", required=True, type=pathlib.Path)
    parser.add_argument("--seeds", type=int, default=200)
    parser.add_argument("--first-seed", type=int, default=1_000_001)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("fairness-study"))
    parser.add_argument("--isolation", default="auto")
    parser.add_argument("--cases", nargs="+", help="only these test cases (each keeps the whole grading's "
                        "threshold): a study of the cases a change touched")
    arguments = parser.parse_args()
    toolchain = json.loads(arguments.toolchain.read_text())
    manifest = manifest_module.load(arguments.assignment)
    if arguments.cases:
        unknown = set(arguments.cases) - {c.id for c in manifest.cases}
        if unknown:
            raise SystemExit(f"no such test case(s): {sorted(unknown)}")
        # case_alpha() is the whole grading's share per case: computed before the cut.
        manifest = dataclasses.replace(manifest, cases=tuple(c for c in manifest.cases if c.id in arguments.cases),
                                       family_alpha=1.0 - (1.0 - manifest.case_alpha()) ** len(arguments.cases))
    for case in manifest.cases:  # a stale reference stops the study before any work
        reference_files.verify(manifest, case.render)
    arguments.out.mkdir(parents=True, exist_ok=True)
    scratch = pathlib.Path(tempfile.mkdtemp(prefix="caustic-fairness-"))
    scratch.chmod(0o711)  # each job's work/ folder below gets its own runs/
    start = time.monotonic()
    student = submission_build.StudentFiles.read(pathlib.Path(toolchain["skeletonDir"]))
    build = submission_build.build_submission(toolchain, pathlib.Path(toolchain["referenceDir"]), scratch / "build",
                                              isolation=arguments.isolation)

    def one(job):
        """One case of one grading, by the grader's own loop and steps (a rejected render is
        rendered again and judged by the confirmation); returns the first comparison too."""
        seed, case = job
        group = case_group(student, case) if case.build == "task" else None
        program, _ = build.program_for(group, case.lights_interface)
        grading = scratch / "gradings" / f"{case.id}-{seed}"
        work = scratch / "work" / f"{case.id}-{seed}"
        work.mkdir(mode=0o711, parents=True)
        (work / "runs").mkdir(mode=0o711)
        runs, comparisons = [], []

        def steps(case):
            render, compare = case_steps(toolchain, manifest, case, program, work, arguments.isolation, 1, [], runs)

            def compare_kept(image, out, first):
                comparisons.append(compare(image, out, first))
                return comparisons[-1]

            return render, compare_kept

        verdict = next(case_loop.grade_cases(manifest, [case], seed, grading, steps)).verdict
        shutil.rmtree(grading, ignore_errors=True)
        shutil.rmtree(work, ignore_errors=True)
        if verdict.kind == "crashed":
            return seed, case, None, None, f"{verdict.summary} ({runs[-1].stderr.strip()[-300:]})"
        return seed, case, verdict, comparisons, None

    seeds = [arguments.first_seed + i for i in range(arguments.seeds)]
    rows, failures_by_seed = _completed_rows(arguments.out / "fairness.csv", manifest, seeds)
    done_seeds = {int(r["seed"]) for r in rows}
    jobs = [(seed, case) for seed in seeds if seed not in done_seeds for case in manifest.cases]
    if done_seeds:
        print(f"resuming: {len(done_seeds)} gradings already in {arguments.out / 'fairness.csv'}", file=sys.stderr)
    def write_files(seeds_done):
        with open(arguments.out / "fairness.csv", "w", newline="") as out:
            writer = csv.DictWriter(out, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        failed = len(failures_by_seed)
        low, high = clopper_pearson(failed, seeds_done)
        first_failed = len({r["seed"] for r in rows if not r["firstPassed"]})
        first_low, first_high = clopper_pearson(first_failed, seeds_done)
        seconds = sum(not r["firstPassed"] for r in rows)
        confirmed = sum(not r["firstPassed"] and not r["passed"] for r in rows)
        # The pooled counts, summed from the rows (resumed rows included).
        tests = sum(int(r["tests"]) for r in rows)
        exceed = {key: sum(int(r[f"above{key}"]) for r in rows) for key in ("3", "4", "critical")}
        lines = [f"# Fairness study: the reference graded with {seeds_done} grading seeds", "",
                 f"- {len(manifest.cases)} test cases per grading, family-wise alpha {manifest.family_alpha} "
                 f"(per case {manifest.case_alpha():.3g}); {time.monotonic() - start:.0f} s on {arguments.jobs} jobs",
                 f"- gradings that lost any point: **{failed} of {seeds_done}** "
                 f"(95% interval {low:.4f} to {high:.4f})",
                 f"- gradings in which some case's first render was rejected (so a second was rendered): "
                 f"{first_failed} of {seeds_done} (95% interval {first_low:.4f} to {first_high:.4f}); "
                 f"second renders that confirmed: {confirmed} of {seconds}",
                 f"- pooled block/region/image tests: {tests}; |z| > 3: {exceed['3']} (normal law: "
                 f"{tests * normal_two_sided_tail(3):.1f}), |z| > 4: {exceed['4']} (normal: "
                 f"{tests * normal_two_sided_tail(4):.2f}), beyond the threshold: {exceed['critical']}", "",
                 "| case | failures | first render rejected | largest abs z (first) | threshold |",
                 "|---|---|---|---|---|"]
        for case in manifest.cases:
            mine = [r for r in rows if r["case"] == case.id]
            lines.append(f"| {case.id} | {sum(not r['passed'] for r in mine)} | "
                         f"{sum(not r['firstPassed'] for r in mine)} | {max(r['maxAbsZ'] for r in mine):.2f} | "
                         f"{mine[0]['criticalZ']:.2f} |")
        if failures_by_seed:
            lines += ["", "Failed gradings: " + "; ".join(f"seed {s}: {', '.join(c)}" for s, c in failures_by_seed.items())]
        (arguments.out / "fairness.md").write_text("\n".join(lines) + "\n")
        return lines

    with concurrent.futures.ThreadPoolExecutor(arguments.jobs) as pool:
        for done, (seed, case, verdict, comparisons, error) in enumerate(pool.map(one, jobs)):
            if error:
                raise SystemExit(f"the reference did not render {case.id} with seed {seed}: {error}")
            first = comparisons[0]
            zs = [abs(z) for z in first["z"]]
            failures_by_seed.setdefault(seed, []).append(case.id) if not verdict.passed else None
            second = comparisons[1].get("confirmation", {}) if len(comparisons) > 1 else {}
            rows.append({"seed": seed, "case": case.id, "render": case.render.id, "passed": verdict.passed,
                         "firstPassed": first["passed"],
                         "maxAbsZ": round(max(zs), 3), "criticalZ": round(first["criticalZ"], 3), "tests": len(zs),
                         "above3": sum(z > 3 for z in zs), "above4": sum(z > 4 for z in zs),
                         "abovecritical": sum(z > first["criticalZ"] for z in zs),
                         "secondConfirmed": second.get("confirmedCount", ""),
                         "secondWorstZ": round(max((abs(r["z"]) for r in second.get("rows", [])), default=0), 3)
                         if second else ""})
            if (done + 1) % len(manifest.cases) == 0:  # a grading complete: the files say so at once
                write_files(len(done_seeds) + (done + 1) // len(manifest.cases))
                print(f"{done + 1} of {len(jobs)} renders, {time.monotonic() - start:.0f} s", file=sys.stderr)
    shutil.rmtree(scratch, ignore_errors=True)
    print("\n".join(write_files(len(seeds))))


def _completed_rows(csv_file: pathlib.Path, manifest, seeds: list[int]) -> tuple[list[dict], dict]:
    """The rows of the gradings a previous run completed (every case of the manifest present;
    a grading cut off half way is graded again), and the failed cases of each seed."""
    if not csv_file.is_file():
        return [], {}
    with open(csv_file, newline="") as source:
        old = list(csv.DictReader(source))
    if not old or "tests" not in old[0] or "render" not in old[0]:
        return [], {}  # written before the counts and renders were kept: start again
    # A row counts only for the render its case is judged on now: a case moved to a private
    # variant (or back) since that row was written is graded again, not mixed with the old one.
    renders = {c.id: c.render.id for c in manifest.cases}
    rows, failures = [], {}
    for seed in seeds:
        # A study of fewer cases (--cases) keeps those cases' rows of a wider one.
        mine = [r for r in old if int(r["seed"]) == seed and renders.get(r["case"]) == r["render"]]
        if {r["case"] for r in mine} != set(renders):
            continue
        if any("firstPassed" not in r and r["passed"] != "True" for r in mine):
            continue  # failed before failures were confirmed by a second render: graded again
        for r in mine:
            r["passed"] = r["passed"] == "True"
            r["firstPassed"] = r.get("firstPassed", "True") == "True"  # absent: written before, and passed
            r.setdefault("secondConfirmed", "")
            r.setdefault("secondWorstZ", "")
            r["maxAbsZ"], r["criticalZ"] = float(r["maxAbsZ"]), float(r["criticalZ"])
            if not r["passed"]:
                failures.setdefault(seed, []).append(r["case"])
        rows += mine
    return rows, failures


if __name__ == "__main__":
    main()
