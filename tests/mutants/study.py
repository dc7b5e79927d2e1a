#!/usr/bin/env python3
"""The mutant study: does the grader fail each planted bug, and blame the right task?

    python3 study.py --build BUILD [--assignment A] [--seeds N] [--first-seed S] [--out DIR]
                     [--seeds-for NAME=N ...] [--control] [NAME ...]

For each mutant (tests/mutants/<name>/, made whole by make_mutant_folders.py) the study
builds the submission ONCE with the grader's own submission_build, then grades it with N
grading seeds through the grader's own grading_run.grade_submission, handing it the build
already made (a stand-in for submission_build.build_submission, set for the call and put
back after it; the grader's files are not changed). Every render and every verdict is the
grader's; only the build is shared across seeds, which the verdicts do not depend on.

Only the test cases that can see the mutant are graded: the per-task cases whose task's
files include the mutated file (the others are built with the reference's copy of it, so
they are the reference's renders), and the end-to-end cases of its assignment part.

Per mutant it reports: the detection rate (the fraction of seeds in which some case lost
points) with a 95% Clopper-Pearson interval; which tasks' per-task cases lost points, in
how many seeds; and in how many seeds the blame landed right: the expected task's per-task
case failed and no other task's per-task case did (end-to-end cases may fail). Each student
file holds one task, so a per-task case of another task never runs the mutated file.

Writes DIR/runs.csv (one row per mutant, seed and case; the study resumes from it when run
again with the same DIR), DIR/study.csv and DIR/study.md (the table).
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import json
import math
import pathlib
import shutil
import sys
import tempfile
import time
import types

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "tests" / "grader"))
sys.path.insert(0, str(ROOT / "tests" / "grader" / "studies"))
sys.path.insert(0, str(ROOT / "skeleton" / "grading"))
from proportion_interval import clopper_pearson  # noqa: E402

import make_mutant_folders as mutants  # noqa: E402
from casework import manifest as manifest_module  # noqa: E402
import grading_run  # noqa: E402
import grade as grade_cli  # noqa: E402
import references  # noqa: E402
import submission_build  # noqa: E402

RETRIES, RETRY_SECONDS = 3, 30
RUN_FIELDS = ["mutant", "seed", "case", "tasks", "build", "kind", "passed", "score", "max_score",
              "firstRejected", "secondConfirmed", "firstWorstZ", "criticalZ"]


# ---- statistics ---------------------------------------------------------------------------

# The exact binomial interval: proportion_interval.clopper_pearson (one home, shared with the fairness study).


# ---- grading with a shared build -------------------------------------------------------------

@contextlib.contextmanager
def prebuilt(build):
    """grading_run's build step answers with `build` (made once) for the calls inside."""
    original = submission_build.build_submission
    submission_build.build_submission = lambda *args, **kwargs: build
    try:
        yield
    finally:
        submission_build.build_submission = original


def relevant_cases(manifest, student: dict, mutant) -> list:
    """The case ids that can see a bug in the mutant's file (all cases for the control)."""
    if mutant is None:
        return [c.id for c in manifest.cases]
    own_tasks = set(student[mutant.file])
    part = mutant.expect.split(".")[0]
    chosen = []
    for case in manifest.cases:
        if case.build == "task" and own_tasks & set(case.tasks):
            chosen.append(case.id)
        elif case.build == "submission" and any(t.split(".")[0] == part for t in case.tasks):
            chosen.append(case.id)
    return chosen


def grade_seeds(toolchain, manifest, name: str, folder: pathlib.Path, seeds: list[int], cases: list[str],
                scratch: pathlib.Path, log, save) -> list[dict]:
    """Builds `folder` once and grades it with each seed; hands each seed's rows of runs.csv
    to `save` as they come, and returns them all."""
    scratch.mkdir(parents=True, exist_ok=True)
    scratch.chmod(0o711)  # as grading_run's scratch: the sandbox user may enter, not list
    start = time.monotonic()
    build = submission_build.build_submission(toolchain, folder, scratch / "build")
    log(f"{name}: built in {time.monotonic() - start:.0f} s"
        + (f"; failed: {sorted(build.failed)}" if build.failed else ""))
    by_id = {c.id: c for c in manifest.cases}
    rows = []
    for seed in seeds:
        out = scratch / f"seed-{seed}"
        arguments = types.SimpleNamespace(cases=cases, gradescope=False, isolation="auto", quiet=True, jobs=1)
        for attempt in range(RETRIES + 1):
            try:
                with prebuilt(build):
                    result = grading_run.grade_submission(toolchain, manifest, str(folder), out, seed, arguments)
                break
            except OSError as error:  # the grader's build being replaced under us: wait, then again
                if attempt == RETRIES:
                    raise
                log(f"{name}: seed {seed}: {error}; again in {RETRY_SECONDS} s")
                time.sleep(RETRY_SECONDS)
        first = len(rows)
        by_title = {c.title: c for c in by_id.values()}
        for test in result["document"]["tests"]:
            case = by_title.get(test["name"])
            if case is None:  # the build's own line
                continue
            statistics = test["extra_data"].get("statistics") or {}
            confirmation = statistics.get("confirmation") or {}
            # The first render's comparison, from the case folder: a per-task case's results
            # entry holds counts only (its program holds reference code: sealed_cases.py).
            comparison = out / "cases" / case.id / "comparison.json"
            worst = json.loads(comparison.read_text()).get("worst") or [] if comparison.is_file() else []
            rows.append({"mutant": name, "seed": seed, "case": case.id, "tasks": " ".join(case.tasks),
                         "build": case.build, "kind": test["extra_data"].get("kind"),
                         "passed": int(test["status"] == "passed"), "score": test["score"],
                         "max_score": test["max_score"],
                         # The first render rejected (so a second was made), and how many of its
                         # rejected tests the second confirmed: the power the confirmation costs.
                         "firstRejected": int(bool(confirmation)), "secondConfirmed":
                         confirmation.get("confirmedCount", ""),
                         "firstWorstZ": round(abs(worst[0]["z"]), 2) if worst else "",
                         "criticalZ": round(statistics["criticalZ"], 3) if statistics.get("criticalZ") else ""})
        shutil.rmtree(out, ignore_errors=True)
        save(rows[first:])
        log(f"{name}: seed {seed}: lost {sum(r['max_score'] - r['score'] for r in rows if r['seed'] == seed):g} "
            f"points ({time.monotonic() - start:.0f} s)")
    return rows


# ---- the summary ----------------------------------------------------------------------------

def effect_size(rows: list[dict], case_id: str, thresholds: dict | None = None) -> dict | None:
    """Power as an effect size: over the seeds, the mean and spread of the first render's
    largest |z| in the mutant's own case, its margin over the case's threshold in standard
    deviations, and the miss rate that predicts (the normal tail below the threshold). A
    first render that misses is rendered again, so this is the rate at which a case's first
    render lets a mutant through, before the confirmation. `thresholds`: case -> |z| threshold
    for rows that do not record theirs."""
    import statistics as stats
    from statistics import NormalDist
    mine = [r for r in rows if r["case"] == case_id and r.get("firstWorstZ") not in ("", None)]
    values = [float(r["firstWorstZ"]) for r in mine]
    critical = next((float(r["criticalZ"]) for r in mine if r.get("criticalZ") not in ("", None)),
                    (thresholds or {}).get(case_id))
    if len(values) < 2 or critical is None:
        return None
    mean, spread = stats.mean(values), stats.stdev(values)
    margin = (mean - critical) / spread if spread > 0 else float("inf")
    return {"case": case_id, "seeds": len(values), "meanWorstZ": mean, "sdWorstZ": spread, "threshold": critical,
            "marginSd": margin, "predictedMiss": NormalDist().cdf(-margin) if spread > 0 else 0.0,
            "within2Sd": margin < 2}


def summarize(rows: list[dict], student: dict, expected: dict, thresholds: dict | None = None) -> list[dict]:
    """One row per mutant (and the control): detection, tasks blamed, blame right or not, and
    the effect size in the expected task's own cases (effect_size)."""
    summary = []
    for name in sorted({r["mutant"] for r in rows}, key=lambda n: (n != "reference", n)):
        mine = [r for r in rows if r["mutant"] == name]
        seeds = sorted({r["seed"] for r in mine})
        expect = expected.get(name)
        detected = right = 0
        failed_tasks: dict[str, int] = {}
        kinds: dict[str, int] = {}
        end_to_end = 0
        for seed in seeds:
            runs = [r for r in mine if r["seed"] == seed]
            failed = [r for r in runs if not int(r["passed"])]
            detected += bool(failed)
            per_task = {t for r in failed if r["build"] == "task" for t in r["tasks"].split()}
            end_to_end += any(r["build"] == "submission" for r in failed)
            for t in per_task:
                failed_tasks[t] = failed_tasks.get(t, 0) + 1
            for r in failed:
                kinds[r["kind"]] = kinds.get(r["kind"], 0) + 1
            if expect:
                right += per_task == {expect}
        n = len(seeds)
        low, high = clopper_pearson(detected, n)
        own_cases = sorted({r["case"] for r in mine if r["build"] == "task" and r["tasks"] == expect})
        effects = [e for e in (effect_size(mine, c, thresholds) for c in own_cases) if e]
        other = sorted(t for t in failed_tasks if t != expect)
        summary.append({
            "mutant": name, "expect": expect or "(none: control)", "seeds": n, "detected": detected,
            "detection_rate": round(detected / n, 4) if n else 0.0, "ci95_low": round(low, 4),
            "ci95_high": round(high, 4), "expected_task_failed": failed_tasks.get(expect, 0) if expect else 0,
            "blame_right": right if expect else "",
            "other_tasks_failed": " ".join(f"{t}:{failed_tasks[t]}" for t in other),
            "end_to_end_failed": end_to_end,
            # Case renders the first render rejected, and how many of them the second render
            # confirmed (a first rejection left unconfirmed is a case the mutant did not fail).
            "first_rejected": sum(int(r.get("firstRejected") or 0) for r in mine),
            "confirmed": sum(int(r.get("firstRejected") or 0) and not int(r["passed"]) for r in mine),
            "kinds": " ".join(f"{k}:{v}" for k, v in sorted(kinds.items())),
            "power": "; ".join(f"{e['case']}: max z {_z_text(e['meanWorstZ'])} sd {e['sdWorstZ']:.1f} vs "
                               f"{e['threshold']:.2f}, {e['marginSd']:.1f} sd, miss {e['predictedMiss']:.0e}"
                               for e in effects),
            "within_2sd": " ".join(e["case"] for e in effects if e["within2Sd"]),
            # Its own cases' renders are independent: it passes them all with the product.
            "predicted_miss": math.prod(e["predictedMiss"] for e in effects) if effects else "",
        })
    return summary


def _z_text(z: float) -> str:
    """A z printed in full where a block the reference leaves black has no noise would be a
    300-digit number: above a million, what it means is said instead."""
    return f"{z:.1f}" if z < 1e6 else "above 1e6 (a block the reference leaves black)"


def _rate(value) -> str:
    return "-" if value == "" else f"{value:.0e}" if value > 0 else "< 1e-300"


def write_tables(summary: list[dict], out: pathlib.Path):
    with open(out / "study.csv", "w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=list(summary[0]))
        writer.writeheader()
        writer.writerows(summary)
    lines = ["| mutant | expect | seeds | detected | rate (95% CI) | expected task failed | blame right | "
             "other tasks failed | end-to-end failed | first renders rejected: confirmed | effect size in its "
             "own cases | within 2 sd | predicted miss |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summary:
        lines.append(f"| {s['mutant']} | {s['expect']} | {s['seeds']} | {s['detected']} | {s['detection_rate']:.2f} "
                     f"({s['ci95_low']:.2f}-{s['ci95_high']:.2f}) | {s['expected_task_failed']} | {s['blame_right']} | "
                     f"{s['other_tasks_failed'] or '-'} | "
                     f"{s['end_to_end_failed']} | {s['confirmed']} of {s['first_rejected']} | {s['power'] or '-'} | "
                     f"{s['within_2sd'] or '-'} | {_rate(s['predicted_miss'])} |")
    (out / "study.md").write_text("\n".join(lines) + "\n")


def read_runs(path: pathlib.Path) -> list[dict]:
    if not path.is_file():
        return []
    with open(path, newline="") as file:
        return [dict(row, seed=int(row["seed"])) for row in csv.DictReader(file)]


def append_runs(path: pathlib.Path, rows: list[dict]):
    write_header = not path.is_file()
    with open(path, "a", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=RUN_FIELDS)
        if write_header:
            writer.writeheader()
        writer.writerows(rows)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", type=pathlib.Path, help="a build tree holding grading/toolchain.json")
    parser.add_argument("--toolchain", type=pathlib.Path, help="a toolchain.json (instead of --build)")
    parser.add_argument("--assignment", type=pathlib.Path, default=ROOT / "assignments" / "monte-carlo")
    parser.add_argument("--seeds", type=int, default=5, help="grading seeds per mutant (default 5)")
    parser.add_argument("--seeds-for", nargs="*", default=[], metavar="NAME=N", help="more seeds for some mutants")
    parser.add_argument("--first-seed", type=int, default=1000, help="the seeds are first-seed, first-seed + 1, ...")
    parser.add_argument("--control", action="store_true", help="grade the unedited reference too (all cases)")
    parser.add_argument("--check", action="store_true",
                        help="exit 1 unless every mutant (but the equivalent ones) was detected, and blamed "
                             "right, in every seed")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("mutant-study"))
    parser.add_argument("names", nargs="*", help="mutants (default: all)")
    arguments = parser.parse_args(argv)
    toolchain_file = arguments.toolchain or (arguments.build / "grading" / "toolchain.json" if arguments.build else None)
    if toolchain_file is None:
        parser.error("give --build or --toolchain")
    toolchain = grade_cli.load_toolchain(toolchain_file)
    manifest = manifest_module.load(arguments.assignment)
    student = mutants.student_files(pathlib.Path(toolchain["skeletonDir"]))
    names = (["reference"] if arguments.control else []) + (arguments.names or mutants.names())
    more = dict(item.split("=") for item in arguments.seeds_for)
    out = arguments.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    runs_file = out / "runs.csv"
    rows = read_runs(runs_file)
    done = {(r["mutant"], r["seed"]) for r in rows}
    expected = {}

    def log(message):
        print(f"[{time.strftime('%H:%M:%S')}] {message}", flush=True)

    with tempfile.TemporaryDirectory(prefix="caustic-mutants-") as scratch_name:
        scratch = pathlib.Path(scratch_name)
        scratch.chmod(0o711)  # the sandbox's user must reach the build folders below
        for name in names:
            mutant = None if name == "reference" else mutants.Mutant.read(name)
            if mutant:
                expected[name] = mutant.expect
            count = int(more.get(name, arguments.seeds))
            seeds = [s for s in range(arguments.first_seed, arguments.first_seed + count) if (name, s) not in done]
            if not seeds:
                continue
            cases = relevant_cases(manifest, student, mutant)
            try:
                for case_id in cases:
                    case = next(c for c in manifest.cases if c.id == case_id)
                    references.verify(manifest, case.render)
            except references.StaleReference as error:
                log(f"{name}: skipped, a reference is not usable now: {error}")
                continue
            folder = mutants.materialize(name, scratch / "submissions", pathlib.Path(toolchain["referenceDir"]))
            rows += grade_seeds(toolchain, manifest, name, folder, seeds, cases, scratch / "work" / name, log,
                                lambda new: append_runs(runs_file, new))
            shutil.rmtree(scratch / "work" / name, ignore_errors=True)
    for name in {r["mutant"] for r in rows} - set(expected) - {"reference"}:
        expected[name] = mutants.Mutant.read(name).expect
    if rows:
        summary = summarize(rows, student, expected)
        write_tables(summary, out)
        print((out / "study.md").read_text())
        if arguments.check:
            equivalent = {s["mutant"] for s in summary if s["mutant"] != "reference" and
                          mutants.Mutant.read(s["mutant"]).equivalent}
            missed = [s["mutant"] for s in summary if s["mutant"] not in equivalent | {"reference"} and
                      (s["detected"] < s["seeds"] or s["blame_right"] < s["seeds"])]
            if missed:
                print("not detected or not blamed right in every seed: " + ", ".join(missed))
                return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
