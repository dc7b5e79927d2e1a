"""grade --batch: every sub-folder of a folder is one submission; one crash never stops the rest.

Each submission is graded in a process of its own (grade --submission ...), so a grader
problem with one submission (say, a pathological image that upsets the comparison) costs
that submission only; its row in summary.csv then says what happened. summary.csv is
rewritten after every submission, like results.json is after every test case.

A batch sent SIGTERM or Ctrl-C (a scheduler's time limit, `timeout`, a shutdown) passes the
signal on to the gradings it is running, so that each stops as a single grading does (its
results.json says NOT COMPLETE, its scratch folder goes) instead of running on, orphaned;
starts no other; waits for them; and exits 3 with every such row saying it must be graded again.
"""
from __future__ import annotations

import concurrent.futures
import csv
import json
import pathlib
import signal
import subprocess
import sys
import threading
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


class _Gradings:
    """The `grade` processes this batch is running, so that a signal to the batch reaches each.

    `stop` runs as a signal handler, in the main thread, which never takes the lock: it only
    sets `stopped_by` and signals the processes it finds. A process started while it ran is
    signalled by `start` itself, which looks at `stopped_by` again after registering it."""

    def __init__(self):
        self._lock = threading.Lock()
        self._running: set = set()
        self.stopped_by: str | None = None  # "SIGTERM", once the batch was told to stop

    def start(self, argv: list) -> subprocess.Popen | None:
        with self._lock:
            if self.stopped_by:
                return None
            process = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            self._running.add(process)
        if self.stopped_by:
            process.send_signal(signal.Signals[self.stopped_by])  # a second one is harmless (stop_signals.py)
        return process

    def finished(self, process: subprocess.Popen):
        with self._lock:
            self._running.discard(process)

    def stop(self, number, frame):
        self.stopped_by = self.stopped_by or signal.Signals(number).name
        for process in list(self._running):  # list(): one step under the GIL
            if process.poll() is None:
                process.send_signal(number)


def _one(arguments, folder: pathlib.Path, seed: int, out: pathlib.Path, gradings: _Gradings) -> dict:
    start = time.monotonic()
    argv = [sys.executable, str(GRADE), "--toolchain", str(arguments.toolchain), "--assignment",
            str(arguments.assignment), "--submission", str(folder), "--out", str(out), "--seed", str(seed), "--quiet",
            "--isolation", arguments.isolation, "--jobs", str(arguments.jobs)]
    if arguments.cases:
        argv += ["--cases", *arguments.cases]
    if arguments.gradescope:
        argv.append("--gradescope")
    # An earlier batch's results.json in the same --out would be read as this grading's if
    # this one died before writing its own.
    (out / "results.json").unlink(missing_ok=True)
    process = gradings.start(argv)
    if process is None:
        return {"name": folder.name, "seconds": 0.0, "score": "", "max": "", "incomplete": True,
                "notes": f"NOT GRADED: the batch was stopped ({gradings.stopped_by}) before this submission "
                         "started; grade it again"}
    try:
        stdout, stderr = process.communicate()
    finally:
        gradings.finished(process)
    row = {"name": folder.name, "seconds": round(time.monotonic() - start, 1)}
    try:
        document = json.loads((out / "results.json").read_text())
    except (OSError, json.JSONDecodeError):
        document = None
    lines = (stderr or stdout).strip().splitlines()
    last_words = lines[-1] if lines else ""
    if document is not None and not document["extra_data"].get("complete", True):
        # Interrupted (or the grader died): what it graded is no grade. Never a row that reads as one.
        row.update(score="", max="", incomplete=True,
                   notes=f"NOT COMPLETE, grade it again: {document['extra_data'].get('interrupted') or last_words}")
        return row
    if gradings.stopped_by and (document is None or process.returncode not in (0, 1)):
        # Ended by the signal passed on before its own handler was in place: not its fault.
        row.update(score="", max="", incomplete=True,
                   notes=f"NOT COMPLETE, grade it again: the batch was stopped ({gradings.stopped_by})")
        return row
    if document is None or process.returncode not in (0, 1):
        row.update(score=0, max="", notes=f"the grader failed on this submission (exit {process.returncode}): "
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
    gradings = _Gradings()
    previous = {number: signal.signal(number, gradings.stop) for number in (signal.SIGTERM, signal.SIGINT)}
    try:
        with concurrent.futures.ThreadPoolExecutor(max(1, arguments.jobs)) as pool:
            futures = {pool.submit(_one, arguments, folder, seed, arguments.out / folder.name, gradings): folder
                       for folder in folders}
            for done, future in enumerate(concurrent.futures.as_completed(futures)):
                rows.append(future.result())
                _write_summary(arguments.out / "summary.csv", rows, tasks)
                progress.update(done + 1, futures[future].name)
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
    progress.finish()
    if not arguments.quiet:
        for row in sorted(rows, key=lambda r: r["name"]):
            print(f"{row['name']:<32} {row['score']!s:>6} / {row['max']!s:<6} {row['seconds']:>7} s  {row['notes']}")
        print(f"summary: {arguments.out / 'summary.csv'}")
    if gradings.stopped_by:
        print(f"grade: the batch was stopped ({gradings.stopped_by}): the gradings it was running stopped, the "
              "rest were not started (summary.csv: NOT COMPLETE, NOT GRADED); grade those again", file=sys.stderr)
        return 3
    if any(r.get("incomplete") for r in rows):
        print("grade: some gradings were interrupted (summary.csv: NOT COMPLETE); grade those again", file=sys.stderr)
        return 3
    if arguments.require_full_score and any(r["score"] != r["max"] for r in rows):
        return 1
    return 0
