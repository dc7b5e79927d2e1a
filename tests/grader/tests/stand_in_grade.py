#!/usr/bin/env python3
"""A stand-in for `grade --submission DIR --out OUT`, for the batch's tests (test_batch_rows.py):
it leaves what a real grading would, at once, with no build and no render. What it does depends
on the submission folder's name:

    interrupted-*   results.json NOT COMPLETE (a step ended from outside twice), exit 3
    crash-*         no results.json, exit 1 (as a Python traceback does)
    *-slow          writes its pid to OUT/pid and waits; SIGTERM or Ctrl-C (once, as stop_signals.py)
                    makes it write results.json NOT COMPLETE ("it was sent SIGTERM") and exit 3
    anything else   a complete grading, 6 of 6, exit 0
"""
import json
import os
import pathlib
import signal
import sys
import time

folder = pathlib.Path(sys.argv[sys.argv.index("--submission") + 1])
out = pathlib.Path(sys.argv[sys.argv.index("--out") + 1])
out.mkdir(parents=True, exist_ok=True)


def write(complete: bool, interrupted: str = ""):
    document = {"score": 6, "tests": [{"name": "A1.1 case", "score": 6, "max_score": 6, "status": "passed",
                                       "extra_data": {"kind": "passed"}}],
                "extra_data": {"max_score": 6, "complete": complete}}
    if interrupted:
        document["extra_data"]["interrupted"] = interrupted
    (out / "results.json").write_text(json.dumps(document))


stopped = []


def stop(number, frame):
    if not stopped:  # once only, as stop_signals.py's handler
        stopped.append(signal.Signals(number).name)


if folder.name.startswith("interrupted"):
    write(False, "trace was ended from outside the sandbox twice: it was killed by SIGKILL")
    print("grade: the grader was interrupted", file=sys.stderr)
    sys.exit(3)
if folder.name.startswith("crash"):
    print("Traceback (most recent call last): ...", file=sys.stderr)
    sys.exit(1)
if folder.name.endswith("slow"):
    for number in (signal.SIGTERM, signal.SIGINT):
        signal.signal(number, stop)
    (out / "pid").write_text(str(os.getpid()))
    deadline = time.monotonic() + 60
    while not stopped and time.monotonic() < deadline:
        time.sleep(0.02)
    if stopped:
        write(False, f"the grader was interrupted (it was sent {stopped[0]})")
        sys.exit(3)
write(True)
