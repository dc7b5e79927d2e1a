"""Grades one submission: build it, render every test case with the right program, compare.

The submission's code runs only inside the sandbox, in a scratch folder holding a copy of
the scene; it sees no reference, no manifest, no other submission (private_paths.py: what
every sandbox of a grading hides, also as an unprivileged user without bubblewrap). Its
image is copied out (never through a link it planted) and judged by the grader's own
compare-images. After every
test case results.json and report.html are rewritten, so a grader killed half way leaves
valid files holding everything finished.
"""
from __future__ import annotations

import json
import pathlib
import shutil
import sys
import tempfile
import time

from casework import case_loop, evaluate, reference_files, report
from casework.progress import ProgressLine
from casework.results import Results
import private_variants
import sealed_cases
import submission_build
import unit_tests
from cpu_quota import usable_cpus
from private_paths import private_paths
from sandbox import GraderInterrupted, Limits, Mount, Sandbox, read_output
import stop_signals
from stop_signals import GraderStopped
from submission_files import remove_tree

RENDER_OUTPUT_BYTES = 64 << 10
RENDER_FILE_BYTES = 256 << 20
RENDER_MEMORY_BYTES = 4 << 30


def resolve_submission(name: str, toolchain: dict) -> pathlib.Path:
    if name == "reference":
        return pathlib.Path(toolchain["referenceDir"])
    if name == "skeleton":
        return pathlib.Path(toolchain["skeletonDir"]) / "student"
    return pathlib.Path(name)


def _build_output(build) -> tuple[bool, str]:
    lines = []
    if build.taken:
        lines.append("Taken from your submission: " + ", ".join(build.taken))
    if build.missing:
        lines.append("Not in your submission (the skeleton's stubs are used): " + ", ".join(build.missing))
    if build.ignored:
        lines.append("Ignored (only the student files of skeleton/student-files.txt are used): " +
                     ", ".join(build.ignored))
    lines += build.notes + build.limit_messages
    ok = "own" not in build.failed
    if not ok:
        lines.append("Your files do not compile or link with the framework; every test case below scores 0. "
                     "The compiler said:\n" + build.failed["own"])
    lines.append(f"Built in {build.seconds:.1f} s; submission code runs under: {build.isolation}.")
    return ok, "\n".join(lines)


def _render(program: pathlib.Path, case, seed: int, work: pathlib.Path, isolation: str, threads: int,
            hide: list = ()):
    """Runs the submission's trace on the case's scene in the sandbox; returns (RunResult, image or None).
    `hide`: private_paths(), out of the program's reach in every mode."""
    work.mkdir()
    shutil.copyfile(case.render.scene, work / "scene.ray")
    shutil.copyfile(program, work / "trace")
    (work / "trace").chmod(0o755)
    limits = Limits(cpu_seconds=case.time_limit * max(1, threads), wall_seconds=case.time_limit,
                    memory_bytes=RENDER_MEMORY_BYTES, output_bytes=RENDER_OUTPUT_BYTES, file_bytes=RENDER_FILE_BYTES)
    argv = ["./trace", "scene.ray", "-o", "out/render.exr"] + case.render.trace_arguments(seed) + \
        ["--threads", str(threads)]
    (work / "out").mkdir()
    with Sandbox([], scratch=work, mode=isolation, hide=hide) as sandbox:
        result = sandbox.run(argv, cwd=work, limits=limits)
    image, problem = None, None
    try:
        data = read_output(work, "out/render.exr", max_bytes=RENDER_FILE_BYTES)
        image = work.parent / f"{work.name}.exr"
        image.write_bytes(data)
    except FileNotFoundError:
        problem = "wrote no image (out/render.exr is missing)"
    except Exception as error:  # a link, a device, a huge file: never read through it
        problem = f"left an image the grader refuses to read: {error}"
    return result, image, problem


def case_group(student, case) -> tuple[str, ...]:
    """The student files a per-task case takes from the submission (the rest are the reference's)."""
    return tuple(sorted({f for t in case.tasks for f in student.group_of(t)}, key=student.files.index))


def case_steps(toolchain: dict, manifest, case, program: pathlib.Path, scratch: pathlib.Path,
               isolation: str, threads: int, hide: list, runs: list, sealed: bool = False, label: str = ""):
    """(render, compare) for casework.case_loop: the submission's program in the sandbox,
    the grader's compare-images outside it. Each RunResult is appended to `runs` (the first
    render, then the second when one is needed). `sealed`: the program holds the
    reference's code (sealed_cases.py), so nothing it printed is quoted. Public: the
    fairness study grades its cases with these same steps."""

    def render(seed: int, folder: pathlib.Path):
        work = scratch / "runs" / (case.id + label if not runs else f"{case.id}{label}-confirmation")
        run, image, problem = _render(program, case, seed, work, isolation, threads, hide)
        runs.append(run)
        (folder / "trace.log").write_text(run.stdout + run.stderr)
        if not run.ok or image is None:
            what = run.describe(quote_program=not sealed) if not run.ok else f"exited normally but {problem}"
            return None, evaluate.failed_run("crashed", f"your program {what}", [])
        shutil.move(str(image), folder / "render.exr")
        return folder / "render.exr", None

    return render, case_loop.compare_step(toolchain["compareImages"], manifest, case)


def _case_output(verdict, note: str | None, run, sealed: bool = False) -> str:
    """The case's words. A sealed case's (its program holds the reference's code) are the
    grader's alone: the verdict's kind and counts, never a number, a row or a line of output
    that the program made (sealed_cases.py)."""
    lines = [sealed_cases.sealed_summary(verdict)] if sealed else [verdict.summary] + verdict.details
    if note:
        lines.append("Note: " + note)
    if not sealed and run is not None and run.stderr.strip() and verdict.kind in ("crashed", "refused"):
        lines.append("Your program's last words (stderr):\n" + run.stderr.strip()[-1500:])
    return "\n".join(lines)


def _own_view(toolchain, manifest, case, own: pathlib.Path, scratch, isolation, threads, hide, seed: int,
              case_dir: pathlib.Path) -> list[str]:
    """A failed sealed case's "where and how": the submission's own program (all its files,
    no reference code) on the same scene and seed, compared once; its pictures become the
    case's."""
    folder = case_dir / sealed_cases.OWN_FOLDER
    folder.mkdir()
    render, compare = case_steps(toolchain, manifest, case, own, scratch, isolation, threads, hide, [],
                                  label="-own")
    image, failure = render(seed, folder)
    if failure is not None:
        return [sealed_cases.WHY, "Your own program: " + failure.summary]
    verdict = evaluate.judge(compare(image, folder, None), case.tasks, case.render.spp * case.render.passes,
                             case.on_private_variant)
    sealed_cases.show_own_pictures(case_dir)
    return [sealed_cases.WHY, "Your own program: " + verdict.summary] + verdict.details


def _blame_hints(manifest, cases_done: dict, results: Results):
    """Adds to failed end-to-end cases what the per-task cases tell about where the bug is."""
    by_name = {test["name"]: test for test in results.tests}
    for case, kind in cases_done.values():
        test = by_name.get(case.title)
        if test is None or kind == "passed" or case.build != "submission":
            continue
        # A visible case's hint counts visible per-task cases only: a hidden case's outcome
        # must not show through another case's words.
        seen = {other.visibility for other, _ in cases_done.values()} if case.visibility != "visible" else {"visible"}
        failed_tasks = {task for other, other_kind in cases_done.values() if other_kind != "passed"
                        and other.build == "task" and other.visibility in seen for task in other.tasks}
        suspects = sorted(t for t in case.tasks if t in failed_tasks)
        which = "visible per-task case" if case.visibility == "visible" else "per-task case"
        hint = (f"Per-task cases of {', '.join(suspects)} fail too: start there." if suspects else
                f"Every {which} of these tasks passes (each graded with the reference's other files), so "
                "look at how your files work together.")
        test["output"] += "\nHint: " + hint
    results.write()


def time_bound_seconds(manifest, arguments) -> float | None:
    """The whole grading's bound: --time-limit, else the assignment's gradingTimeLimitSeconds."""
    given = getattr(arguments, "time_limit", None)
    return given if given is not None else manifest.grading_time_limit


class TimeBound:
    """The bound on a whole grading (build, renders, unit tests). Checked before each case:
    a case that starts in time runs to its own limits, so a grading ends at most one case's
    limits past the bound; every case after it scores 0 with this reason, and the grading's
    output says so once."""

    def __init__(self, start: float, seconds: float | None):
        self.start, self.seconds, self.said = start, seconds, False

    def reached(self, results) -> bool:
        if self.seconds is None or time.monotonic() - self.start < self.seconds:
            return False
        if not self.said:
            results.notes.append(f"The grading's time bound of {self.seconds:g} s was reached after "
                                 f"{time.monotonic() - self.start:.0f} s: the cases after that were not graded "
                                 f"(each scores 0). Your programs' renders and tests took that long; the "
                                 f"reference's whole grading takes about 90 s on one core.")
            self.said = True
        return True

    def reason(self) -> str:
        return (f"the grading's time bound of {self.seconds:g} s was reached before this case (your earlier "
                f"cases took that long)")


def grade_submission(toolchain: dict, manifest, submission_name: str, out: pathlib.Path, seed: int,
                     arguments) -> dict:
    start = time.monotonic()
    out.mkdir(parents=True, exist_ok=True)
    cases = [c for c in manifest.cases if not arguments.cases or c.id in arguments.cases]
    for case in cases:  # a stale reference stops the grading before any work
        reference_files.verify(manifest, case.render)
        if case.on_private_variant:  # and the shipped one it stands in for, which students check with
            reference_files.verify(manifest, manifest.renders[case.shown_as])
    submission = resolve_submission(submission_name, toolchain)
    student = submission_build.StudentFiles.read(pathlib.Path(toolchain["skeletonDir"]))
    tests_by_task = submission_build.unit_tests(pathlib.Path(toolchain["testDir"])) if "testDir" in toolchain else {}
    unit_cases = [c for c in unit_tests.read_cases(manifest, tests_by_task)
                  if not arguments.cases or c.id in arguments.cases]
    results = Results(out / "results.json", gradescope=arguments.gradescope, extra={
        "submission": str(submission_name), "gradingSeed": str(seed), "familyAlpha": manifest.family_alpha,
        "caseAlpha": manifest.case_alpha(), "assignment": manifest.assignment})
    case_dirs: dict = {}
    hide = private_paths(toolchain, manifest)
    progress = ProgressLine(len(cases) + len(unit_cases) + 1, "test case", enabled=not arguments.quiet)

    def save():
        results.seconds = time.monotonic() - start
        results.write()
        report.write_report(out / "report.html", f"caustic grading report: {submission_name}", results.document(),
                            case_dirs)

    scratch = pathlib.Path(tempfile.mkdtemp(prefix="caustic-grade-"))
    # Searchable but not listable: the sandbox's unprivileged user reaches its own folders
    # below, and cannot list what else is here.
    scratch.chmod(0o711)
    (scratch / "runs").mkdir(mode=0o711)
    try:
        progress.update(0, "building")
        build = None
        if not submission.is_dir():
            reason = (f"the submission folder {submission} does not exist" if not submission.exists() else
                      f"the submission {submission} is not a folder")
            results.add("Build: your files compile with the framework", 0, 0, False, reason +
                        "; nothing could be graded.", "visible", {"kind": "not built"})
        else:
            groups, test_groups = None, None
            if arguments.cases:  # build what the chosen cases run, no more
                groups = {case_group(student, c) for c in cases if c.build == "task"}
                test_groups = {student.group_of(c.task) for c in unit_cases}
            build = submission_build.build_submission(toolchain, submission, scratch / "build",
                                                      isolation=arguments.isolation, hide=hide, groups=groups,
                                                      test_groups=test_groups)
            results.extra["isolation"] = build.isolation
            ok, text = _build_output(build)
            if not build.taken:
                text = "Your submission holds none of the student files.\n" + text
            results.add("Build: your files compile with the framework", 0, 0, ok, text, "visible",
                        {"kind": "build", "seconds": round(build.seconds, 1), "failed": sorted(build.failed)})
        save()
        # One thread a render when submissions are graded side by side; else what the
        # container's CPU quota allows (cpu_quota.py), not a thread per host core.
        threads = 1 if getattr(arguments, "jobs", 1) > 1 else usable_cpus()
        bound = TimeBound(start, time_bound_seconds(manifest, arguments))
        cases_done, plans = {}, {}

        def steps(case):
            """Which program renders the case, or why none can."""
            group = case_group(student, case) if case.build == "task" else None
            program, note = build.program_for(group, case.lights_interface) if build else (None, None)
            own, _ = build.program_for(None) if build else (None, None)
            plan = plans[case.id] = dict(note=note, own=own, runs=[],
                                         sealed=program is not None and program != own)  # it links reference objects
            if bound.reached(results):
                return evaluate.failed_run("time bound", f"not graded: {bound.reason()}", [])
            if program is None:
                reason = "the submission folder is missing" if build is None else \
                    "your files do not compile (see the Build test)"
                return evaluate.failed_run("not built", f"not graded: {reason}", [])
            return case_steps(toolchain, manifest, case, program, scratch, arguments.isolation, threads, hide,
                              plan["runs"], sealed=plan["sealed"])

        for graded in case_loop.grade_cases(manifest, cases, seed, out, steps, progress, first_step=1):
            case, verdict, case_dir = graded.case, graded.verdict, graded.folder
            plan = plans[case.id]
            runs, sealed, own = plan["runs"], plan["sealed"], plan["own"]
            extra = {"seed": str(graded.seed), "render": case.render.id, "tasks": list(case.tasks),
                     "kind": verdict.kind, "seconds": round(graded.seconds, 2), "statistics": verdict.statistics}
            for key, run in zip(("run", "confirmationRun"), runs):
                extra[key] = {"wall": round(run.wall_seconds, 2), "cpu": round(run.cpu_seconds, 2),
                              "limits": run.limits_hit, "isolation": run.isolation}
            run = runs[-1] if runs else None
            case_dirs[case.title] = case_dir
            output = _case_output(verdict, plan["note"], run, sealed)
            if sealed:
                sealed_cases.withdraw_pictures(case_dir)
                extra["statistics"] = sealed_cases.sealed_statistics(verdict.statistics)
                timed_out = run is not None and any(h.startswith(("wall", "cpu")) for h in run.limits_hit)
                if not verdict.passed and verdict.kind in sealed_cases.SHOWN_BY_THE_OWN_PROGRAM and own and \
                        not timed_out and not bound.reached(results):  # a time limit's words are the grader's
                    output += "\n" + "\n".join(_own_view(toolchain, manifest, case, own, scratch,
                                                          arguments.isolation, threads, hide, graded.seed, case_dir))
            if case.on_private_variant:
                output += "\n" + private_variants.note(case)
                private_variants.withhold(case_dir, extra)
            results.add(case.title, case.points if verdict.passed else 0.0, case.points, verdict.passed,
                        output, case.visibility, extra)
            cases_done[case.id] = (case, verdict.kind)
            save()
        _blame_hints(manifest, cases_done, results)
        save()
        # The unit tests, after the image cases: partial credit, computed in the submission's process.
        for index, case in enumerate(unit_cases):
            progress.update(len(cases) + index + 1, case.id)
            case_start = time.monotonic()
            tests = tests_by_task[case.task]
            program, why = build.test_program_for(student.group_of(case.task)) if build else \
                (None, "the submission folder is missing")
            if bound.reached(results):
                entry = unit_tests.failed_task(case, len(tests), bound.reason(), kind="time bound")
            elif program is None:
                entry = unit_tests.failed_task(case, len(tests), why)
            else:
                _, note = build.program_for(student.group_of(case.task))  # all your own files, and why
                entry = unit_tests.grade_task(program, case, tests, seed, scratch / "runs" / case.id,
                                              manifest.directory / "scenes", arguments.isolation, note, hide,
                                              own_program=build.own_test_program_for(student.group_of(case.task)))
            entry["extra_data"]["seconds"] = round(time.monotonic() - case_start, 2)
            unit_tests.withhold_without_an_image(entry, case.task, cases_done)
            results.add(entry["name"], entry["score"], entry["max_score"], entry["passed"], entry["output"],
                        entry["visibility"], entry["extra_data"])
            save()
        results.complete = True
        save()
        stop_signals.grading_complete()  # a stop from here on would only leave the scratch folder
    except (GraderInterrupted, GraderStopped) as error:
        # Something outside the sandbox killed a step twice (sandbox.py), or the grader was told
        # to stop: no verdict on the submission can come from that. What was graded stays,
        # marked as not complete, and the scratch folder goes (below).
        results.interrupted = str(error)
        save()
        raise
    finally:
        progress.finish()
        remove_tree(scratch)
    document = results.document()
    if not arguments.quiet:
        print(report.console_table(document))
        print(f"results: {out / 'results.json'}\nreport:  {out / 'report.html'}")
    return {"score": results.score, "max_score": results.max_score, "document": document}
