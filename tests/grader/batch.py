"""grade --batch: every sub-folder of a folder is one submission; one crash never stops the rest.

Each submission is graded in a process of its own (grade --submission ...), so a grader
problem with one submission (say, a pathological image that upsets the comparison) costs
that submission only; its row in summary.csv then says what happened. summary.csv is
rewritten after every submission, like results.json is after every test case.
"""
from __future__ import annotations

import concurrent.futures
import csv
import json
import pathlib
import subprocess
import sys
import time

from casework.progress import ProgressLine

GRADE = pathlib.Path(__file__).resolve().parent / "grade.py"


def _shard(folders: list, shard: str | None) -> list:
    if not shard:
        return folders
    try:
        k, n = (int(x) for x in shard.split("/"))
        assert 1 <= k <= n
    except (ValueError, AssertionError):
        raise SystemExit(f"grade: --shard must be k/n with 1 <= k <= n, not {shard!r}")
    return folders[k - 1::n]


def _one(arguments, folder: pathlib.Path, seed: int, out: pathlib.Path) -> dict:
    start = time.monotonic()
    argv = [sys.executable, str(GRADE), "--toolchain", str(arguments.toolchain), "--assignment",
            str(arguments.assignment), "--submission", str(folder), "--out", str(out), "--seed", str(seed), "--quiet",
            "--isolation", arguments.isolation, "--jobs", str(arguments.jobs)]
    if arguments.cases:
        argv += ["--cases", *arguments.cases]
    if arguments.gradescope:
        argv.append("--gradescope")
    result = subprocess.run(argv, capture_output=True, text=True)
    row = {"name": folder.name, "seconds": round(time.monotonic() - start, 1)}
    try:
        document = json.loads((out / "results.json").read_text())
    except (OSError, json.JSONDecodeError):
        document = None
    last_words = (result.stderr or result.stdout).strip().splitlines()[-1:] or ""
    if document is not None and not document["extra_data"].get("complete", True):
        # Interrupted (or the grader died): what it graded is no grade. Never a row that reads as one.
        row.update(score="", max="", incomplete=True,
                   notes=f"NOT COMPLETE, grade it again: {document['extra_data'].get('interrupted') or last_words}")
        return row
    if document is None or result.returncode not in (0, 1):
        row.update(score=0, max="", notes=f"the grader failed on this submission (exit {result.returncode}): "
                   f"{last_words}")
        return row
    row.update(score=document["score"], max=document["extra_data"]["max_score"])
    per_task: dict = {}
    kinds = []
    for test in document["tests"]:
        task = test["name"].split(" ")[0]
        per_task[task] = per_task.get(task, 0) + test["score"]
        if test["status"] != "passed" and test["extra_data"].get("kind") not in (None, "wrong", "passed"):
            kinds.append(f"{task}: {test['extra_data']['kind']}")
    row["tasks"] = per_task
    row["notes"] = "; ".join(sorted(set(kinds)))
    return row


def _write_summary(path: pathlib.Path, rows: list, tasks: list):
    temporary = path.with_name(path.name + ".partial")
    with open(temporary, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(["name", "score", "max"] + tasks + ["seconds", "notes"])
        for row in sorted(rows, key=lambda r: r["name"]):
            writer.writerow([row["name"], row["score"], row["max"]] +
                            [row.get("tasks", {}).get(t, "") for t in tasks] + [row["seconds"], row["notes"]])
    temporary.replace(path)


def grade_batch(toolchain: dict, manifest, arguments, seed: int) -> int:
    folders = sorted(p for p in arguments.batch.iterdir() if p.is_dir()) if arguments.batch.is_dir() else []
    if not arguments.batch.is_dir():
        raise SystemExit(f"grade: --batch {arguments.batch} is not a folder")
    folders = _shard(folders, arguments.shard)
    arguments.out.mkdir(parents=True, exist_ok=True)
    tasks = sorted({case.title.split(" ")[0] for case in manifest.cases})
    rows: list = []
    progress = ProgressLine(len(folders), "submission", enabled=not arguments.quiet)
    with concurrent.futures.ThreadPoolExecutor(max(1, arguments.jobs)) as pool:
        futures = {pool.submit(_one, arguments, folder, seed, arguments.out / folder.name): folder
                   for folder in folders}
        for done, future in enumerate(concurrent.futures.as_completed(futures)):
            rows.append(future.result())
            _write_summary(arguments.out / "summary.csv", rows, tasks)
            progress.update(done + 1, futures[future].name)
    progress.finish()
    if not arguments.quiet:
        for row in sorted(rows, key=lambda r: r["name"]):
            print(f"{row['name']:<32} {row['score']!s:>6} / {row['max']!s:<6} {row['seconds']:>7} s  {row['notes']}")
        print(f"summary: {arguments.out / 'summary.csv'}")
    if any(r.get("incomplete") for r in rows):
        print("grade: some gradings were interrupted (summary.csv: NOT COMPLETE); grade those again", file=sys.stderr)
        return 3
    if arguments.require_full_score and any(r["score"] != r["max"] for r in rows):
        return 1
    return 0
