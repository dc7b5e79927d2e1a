"""The per-task unit tests as graded cases: partial credit, read from Catch2's XML report.

For every task, the Catch2 test cases of skeleton/tests/tasks/ whose names start with the
task id (the same tests students run from their copy) are run against that task's group
program: the submission's files of the task over the reference's other files, linked by
submission_build.py from the same objects as the task's trace program, so a bug in A1.1 does
not fail A1.5's unit tests. Each test case runs in its own process in the sandbox (limits,
a scratch folder holding the scenes the tests read), with CAUSTIC_TEST_SEED derived from the
grading seed. Its verdict comes from the XML report it writes into the scratch folder (read
with read_output), and then only if the process also ended normally and reached no stub.

TRUST: unlike the image cases, these verdicts are computed inside the submission's process:
its code can make Catch2 report success. So the points stay small (the manifest's
"unitTests"), and the image cases, judged by the grader's own process, carry the grade.

A statistical test case fails a correct solution with its stated rate (1% each, about 20 of
them); graded as they stand, a correct submission would lose a unit-test point in about one
grading in five. So a statistical test case counts as failed only when it fails at each of
STATISTICAL_ATTEMPTS independent seeds: 1e-6 per test case for a correct solution, and a bug
that fails it with probability p is still caught with probability p^3 (0.997 for p = 0.999).
"""
from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import re
import shutil
import xml.etree.ElementTree as ElementTree

from casework import manifest as manifest_module
from casework.manifest import VISIBILITIES, ManifestError
from sandbox import Limits, Sandbox, read_output

STATISTICAL_ATTEMPTS = 3
REPORT_BYTES = 4 << 20
MESSAGE_CHARS = 400  # one failure message
MESSAGES_PER_TEST = 4
OWN_WORDS = "(in your own program, all your files, the same test with the same seed says:)"
OWN_PASSES = ("(the program graded here links the reference's other files, so its messages are not shown; in your "
              "own program, all your files, the same test with the same seed passes: look at how your files work "
              "together)")
TRUST_NOTE = ("(These tests run inside your program, so they give partial credit only; the image tests above, judged "
              "outside it, carry the grade.)")
_STUB_REACHED = re.compile(r"caustic: TODO\(([^)\s]+)\) is not implemented yet")


@dataclasses.dataclass(frozen=True)
class UnitCase:
    id: str  # "A1.4-unit-tests"
    task: str
    points: float
    visibility: str
    time_limit: float  # per test case process
    task_time_limit: float  # all the task's processes together (a hang costs its own task's time only)


def read_cases(manifest, tests_by_task: dict) -> list[UnitCase]:
    """The manifest's "unitTests": {"points": 1} (every task) or {"points": {"A1.4": 1, ...}}, with
    optional "visibility", "timeLimitSeconds" (per test case) and "taskTimeLimitSeconds" (all
    of a task's test cases, retries included). Absent: no unit-test cases."""
    data = json.loads(manifest.path.read_text()).get("unitTests")
    if data is None:
        return []
    where = manifest.path

    def require(condition, message):
        if not condition:
            raise ManifestError(f"{where}: unitTests: {message}")

    require(isinstance(data, dict), "must be an object")
    unknown = set(data) - {"points", "visibility", "timeLimitSeconds", "taskTimeLimitSeconds", "comment"}
    require(not unknown, f"unknown key(s) {sorted(unknown)}")
    points = data.get("points", 1)
    if isinstance(points, (int, float)):
        points = {task: points for task in tests_by_task}
    require(isinstance(points, dict) and all(isinstance(v, (int, float)) and v >= 0 for v in points.values()),
            "points is a number, or an object of task id -> points (>= 0)")
    missing = sorted(set(points) - set(tests_by_task))
    require(not missing, f"no unit tests for {missing} in skeleton/tests/tasks/")
    visibility = data.get("visibility", "visible")
    require(visibility in VISIBILITIES, f"visibility must be one of {VISIBILITIES}")
    limit, task_limit = data.get("timeLimitSeconds", 60), data.get("taskTimeLimitSeconds", 180)
    require(all(isinstance(x, (int, float)) and x > 0 for x in (limit, task_limit)),
            "timeLimitSeconds and taskTimeLimitSeconds must be positive")
    return [UnitCase(f"{task}-unit-tests", task, float(points[task]), visibility, float(limit), float(task_limit))
            for task in sorted(points)]


def title(task: str, passed: int, total: int) -> str:
    return f"{task} unit tests (in-process): {passed} of {total} passed"


def test_seed(grading_seed: int, case_id: str, test_name: str, attempt: int) -> int:
    """CAUSTIC_TEST_SEED of one attempt of one test case: fresh with every grading seed."""
    return manifest_module.seed_of(f"{grading_seed}:{case_id}:{test_name}:{attempt}")


def catch_spec(name: str) -> str:
    """A test name as a Catch2 test spec (where , [ ] are syntax), as discover_self_tests.cmake does."""
    return re.sub(r"([,\[\]\\])", r"\\\1", name)


@dataclasses.dataclass
class TestRun:
    verdict: str  # "passed", "failed", "not implemented", "crashed", "no report", "not run"
    messages: list
    stubs: list  # the tasks whose stubs this run reached
    seconds: float
    seed: int
    cpu: float = 0.0


def _messages(case: ElementTree.Element) -> list[str]:
    """Catch2's failures in one <TestCase>: each failed check with its INFO lines, exceptions,
    fatal conditions and FAIL()s, in order."""
    found, info = [], []
    for element in case.iter():
        tag = element.tag
        text = " ".join((element.text or "").split())
        if tag == "Info":
            info.append(text)
        elif tag == "Expression" and element.get("success") == "false":
            original = " ".join((element.findtext("Original") or "").split())
            expanded = " ".join((element.findtext("Expanded") or "").split())
            where = f"{pathlib.Path(element.get('filename', '')).name}:{element.get('line', '?')}"
            line = f"{element.get('type', 'CHECK')}({original}) with {expanded} ({where})"
            found.append("; ".join(info + [line]))
            info = []
        elif tag in ("Exception", "FatalErrorCondition", "Failure"):
            kind = {"Exception": "exception", "FatalErrorCondition": "fatal error", "Failure": "failure"}[tag]
            found.append("; ".join(info + [f"{kind}: {text}"]))
            info = []
    return [m[:MESSAGE_CHARS] + ("..." if len(m) > MESSAGE_CHARS else "") for m in found]


def parse_report(data: bytes, name: str) -> tuple[bool | None, list[str]]:
    """(success, messages) of the test case `name` in Catch2's XML report, None when absent.
    Read incrementally, so a report cut short by a crash still gives what it holds; entity
    declarations are refused (the report is the submission's output)."""
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        return None, ["the XML report declares entities (refused)"]
    parser = ElementTree.XMLPullParser(events=("end",))
    result: tuple[bool | None, list[str]] = (None, [])
    try:
        parser.feed(data)
        parser.close()
    except ElementTree.ParseError:
        pass  # cut short: the events parsed so far still count
    for _, element in parser.read_events():
        if element.tag == "TestCase" and element.get("name") == name and result[0] is None:
            overall = element.find("OverallResult")
            if overall is not None:
                result = (overall.get("success") == "true", _messages(element))
    return result


def _run_one(sandbox: Sandbox, work: pathlib.Path, test, task: str, seed: int, number: int,
             time_limit: float, sealed: bool = False, program: str = "./unit-tests") -> TestRun:
    """One test case in its own process. `sealed`: the program holds the reference's code, so
    its verdict is kept and its messages are not (grade_task shows the own program's)."""
    report = f"out/{number}.xml"
    limits = Limits(cpu_seconds=time_limit * max(1, os.cpu_count() or 1), wall_seconds=time_limit,
                    memory_bytes=4 << 30, output_bytes=64 << 10, file_bytes=64 << 20)
    # No colour option: Catch2 3 renamed it, and the XML report written to a file has none.
    run = sandbox.run([program, catch_spec(test.name), "-r", "xml", "-o", report],
                      cwd=work, limits=limits, env={"CAUSTIC_TEST_SEED": str(seed)})
    stubs = sorted(set(_STUB_REACHED.findall(run.stderr)))
    try:
        success, messages = parse_report(read_output(work, report, max_bytes=REPORT_BYTES), test.name)
    except Exception as error:  # missing, a link, too large: never read through it
        success, messages = None, [f"no readable test report ({error})"]
    result = _classify(run, task, stubs, success, [] if sealed else messages, seed, quote_program=not sealed)
    result.cpu = run.cpu_seconds
    return result


def _classify(run, task: str, stubs: list, success, messages: list, seed: int, quote_program: bool = True) -> TestRun:
    seconds = run.wall_seconds
    if task in stubs:
        return TestRun("not implemented", [f"reaches the stub of {task} (still 'not implemented')"], stubs, seconds,
                       seed)
    if run.limits_hit or run.signal_name or run.exec_error:
        return TestRun("crashed", [f"the test program {run.describe(quote_program)}"] + messages[:1], stubs,
                       seconds, seed)
    if stubs:
        return TestRun("failed", [f"needs {' and '.join(stubs)}, whose stub is still in your files"], stubs,
                       seconds, seed)
    if success is None:
        return TestRun("no report", messages or ["the test case is missing from the test report"], stubs, seconds,
                       seed)
    if not success:  # a sealed run's report is read for its verdict alone: no words of it
        return TestRun("failed", messages or (["failed (Catch2 gave no message)"] if quote_program else []), stubs,
                       seconds, seed)
    if run.returncode != 0:
        return TestRun("failed", [f"reported success but the test program {run.describe()}"], stubs, seconds, seed)
    return TestRun("passed", [], stubs, seconds, seed)


def grade_task(program: pathlib.Path, case: UnitCase, tests: list, grading_seed: int, work: pathlib.Path,
               scenes: pathlib.Path, isolation: str, note: str | None = None, hide: list = (),
               own_program: pathlib.Path | None = None) -> dict:
    """Runs the task's test cases; returns name, score, passed, output and extra_data for results.add.
    `hide`: private_paths(), out of the tests' reach in every mode. `own_program`: the
    submission's own test program (all its files, no reference code), where `program` is
    another: `program` then links the reference's objects, so its verdicts count and its
    messages are never shown (sealed_cases.py); a failed test's messages come from running
    it again, same seed, in `own_program`."""
    work.mkdir()
    sealed = own_program is not None and own_program != program
    for name, source in (("unit-tests", program), ("unit-tests-own", own_program if sealed else None)):
        if source:
            shutil.copyfile(source, work / name)
            (work / name).chmod(0o755)
    (work / "out").mkdir()
    # The tests open CAUSTIC_SOURCE_DIR "/assignments/monte-carlo/scenes/...", "." here.
    shutil.copytree(scenes, work / "assignments" / "monte-carlo" / "scenes",
                    ignore=lambda folder, names: [n for n in names if not n.endswith(".ray")])
    runs: dict = {}
    number, spent = 0, 0.0
    with Sandbox([], scratch=work, mode=isolation, hide=hide) as sandbox:
        for test in tests:
            attempts = []
            for attempt in range(STATISTICAL_ATTEMPTS if test.statistical else 1):
                left = case.task_time_limit - spent
                if left < 1:
                    attempts = attempts or [TestRun("not run", [f"not run: the task's unit tests had used up their "
                                                                f"{case.task_time_limit:g} s"], [], 0.0, 0)]
                    break
                number += 1
                outcome = _run_one(sandbox, work, test, case.task, test_seed(grading_seed, case.id, test.name, attempt),
                                   number, round(min(case.time_limit, left), 1), sealed=sealed)
                spent += outcome.seconds
                attempts.append(outcome)
                if outcome.verdict != "failed" or outcome.stubs:  # retried: assertion failures only
                    break
            runs[test.name] = attempts
        final = {name: next((a for a in attempts if a.verdict == "passed"), attempts[-1])
                 for name, attempts in runs.items()}
        if sealed:  # the words of a failed test: from the submission's own program, same seed
            for test in tests:
                run = final[test.name]
                if run.verdict in ("passed", "not implemented", "not run") or case.task_time_limit - spent < 1:
                    continue
                number += 1
                own = _run_one(sandbox, work, test, case.task, run.seed, number,
                               round(min(case.time_limit, case.task_time_limit - spent), 1), program="./unit-tests-own")
                spent += own.seconds
                # The sealed run's own lines are the grader's (a crash, a stub), kept before them.
                run.messages = run.messages + [OWN_WORDS if own.verdict != "passed" else OWN_PASSES] + own.messages
    passed = sum(1 for run in final.values() if run.verdict == "passed")
    total = len(tests)
    not_implemented = any(run.verdict == "not implemented" for run in final.values())
    extra = {"kind": "not implemented" if not_implemented else ("passed" if passed == total else "wrong"),
             "tasks": [case.task], "inProcess": True, "passedTests": passed, "tests": total,
             "testSeconds": round(sum(a.seconds for attempts in runs.values() for a in attempts), 2),
             "testCpuSeconds": round(sum(a.cpu for attempts in runs.values() for a in attempts), 2),
             "runs": {name: [{"verdict": a.verdict, "seed": str(a.seed), "seconds": round(a.seconds, 2),
                              "cpu": round(a.cpu, 2)}
                             for a in attempts] for name, attempts in runs.items()}}
    if not_implemented:
        lines = [f"not implemented: {case.task} still reports 'not implemented' (the stub is in place), so its unit "
                 f"tests cannot pass; see handouts/assignment.md"]
        passed = 0
    elif passed == total:
        lines = [f"passed: all {total} unit tests of {case.task}"]
    else:
        lines = [f"FAILED: {total - passed} of {total} unit tests of {case.task} failed (partial credit: "
                 f"{passed} of {total})"]
    for name, run in final.items():
        if run.verdict == "passed" or run.verdict == "not implemented":
            continue
        tries = len(runs[name])
        lines.append(f"- {name}" + (f" (failed at {tries} seeds)" if tries > 1 else "") + ":")
        lines += [f"    {message}" for message in run.messages[:MESSAGES_PER_TEST]]
    if note:
        lines.append("Note: " + note)
    lines.append(f"Run them yourself: ctest --test-dir build -R {case.task} --output-on-failure")
    lines.append(TRUST_NOTE)
    score = case.points * passed / total if total else 0.0
    return {"name": title(case.task, passed, total), "score": score, "max_score": case.points,
            "passed": passed == total and not not_implemented, "output": "\n".join(lines),
            "visibility": case.visibility, "extra_data": extra}


def withhold_without_an_image(entry: dict, task: str, cases_done: dict) -> None:
    """A task's unit-test points count only where one of its own visible image cases passed.

    These verdicts come from the submission's process, which can forge them (a Catch2 report
    written by the program itself); an image case's verdict comes from the grader's. So a task
    left as a stub, or whose images are copies of the reference, earns nothing here whatever
    its tests report. Visible cases only: a hidden case's outcome must not show in a visible
    score. `cases_done`: case id -> (case, verdict kind), the image cases graded in this run
    (a task none of whose own cases was graded, e.g. under --cases, keeps its points)."""
    own = [(case, kind) for case, kind in cases_done.values() if tuple(case.tasks) == (task,)
           and case.visibility == "visible"]
    if not own or any(kind == "passed" for _, kind in own) or entry["score"] == 0:
        return
    entry["extra_data"]["withheld"] = entry["score"]
    entry["score"] = 0.0
    entry["passed"] = False
    entry["output"] += (f"\nNo points: unit tests count only where one of {task}'s own image cases passes, and none "
                        f"did ({', '.join(f'{case.id}: {kind}' for case, kind in own)}). A test inside your program "
                        f"can be made to report success; an image the grader compares cannot.")


def failed_task(case: UnitCase, total: int, reason: str, kind: str = "not built") -> dict:
    """The case of a task whose unit tests could not be built or run (or were not run: `kind`)."""
    return {"name": title(case.task, 0, total), "score": 0.0, "max_score": case.points, "passed": False,
            "output": f"not graded: {reason}", "visibility": case.visibility,
            "extra_data": {"kind": kind, "tasks": [case.task], "inProcess": True, "passedTests": 0,
                           "tests": total}}
