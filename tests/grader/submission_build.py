"""Builds one submission's trace programs: its own, and one per task over the reference.

Per-task grading must not cascade: a wrong A1.1 must cost A1.1's points only. So for every
group of student files (the files of one task, from skeleton/student-files.txt) the build
makes a program with the submission's files of that group and the reference's files for
everything else; plus the submission's own program (all its files) for the end-to-end
cases. Framework objects and the reference's objects come prebuilt from the grader's build
(tests/grader/grader.cmake), so each submission compiles only its own files (twice: against
its own lights.h and against the reference's) and the reference's files that include its
lights.h (for the A1.2 program), and links small programs.

The build runs in phases, each in the sandbox, each seeing only what it needs:
  1. "own": the submission's files (missing ones from the skeleton) and the framework;
  2. "mixed": the submission's .cpp files again, now beside the reference's lights.h;
  3. "lights": the reference's .cpp files compiled against the submission's lights.h, and
     every link. No phase that compiles submission source can read the reference's sources.
Each student file holds one task, so a task's program needs nothing finer than files: an
A1.3 bug in direct_lighting.cpp is in A1.3's program only, and A1.5's program (material.cpp,
whose shade calls directLighting) runs the reference's direct_lighting.cpp.
Where the A1.2 program cannot be built (a submission that kept the original two-call Light
interface, so the reference's direct_lighting.cpp does not compile against its lights.h),
the reference's two-call variant of direct_lighting.cpp is tried, and then the submission's
own files; the report says which was used.

The same phases link the per-task unit-test programs (unit_tests.py runs them): the Catch2
test cases of skeleton/tests/tasks/ with the objects of that group's trace program (no
trace_main). The test files come prebuilt against the reference's lights.h (grader.cmake);
those that include lights.h are compiled again against the submission's in phase 1, before
any reference source is in the scratch folder, for the A1.2 group and for the fallbacks that
use all of the submission's own files. A test program is linked only from objects that were
already built, so no later phase compiles the submission's code again.
"""
from __future__ import annotations

import dataclasses
import hashlib
import pathlib
import re
import shutil
import time

from casework.student_files import StudentFiles
from cpu_quota import usable_cpus
from sandbox import Limits, Mount, Sandbox
from staging import stage_toolchain
from submission_files import collect_submission

LIGHTS_HEADER = "lights.h"
LIGHTS_SOURCE = "lights.cpp"
# The reference's file that calls the lights' interface (A1.3), and its two-call variant
# (fix (a) of A1.2), which the A1.2 program falls back on.
DIRECT_LIGHTING = "direct_lighting.cpp"
TWO_CALL_SOURCE = "direct_lighting-two-call.cpp"
BUILD_LIMITS = Limits(cpu_seconds=600, wall_seconds=900, memory_bytes=4 << 30, output_bytes=256 << 10,
                      file_bytes=512 << 20)


@dataclasses.dataclass(frozen=True)
class UnitTest:
    name: str  # the Catch2 test case's name; starts with its task id
    task: str
    tags: str  # e.g. "[statistical][A1.2]"
    source: str  # its file in skeleton/tests/tasks/

    @property
    def statistical(self) -> bool:
        return "[statistical]" in self.tags


_TEST_CASE = re.compile(r'TEST_CASE\(\s*"((?:[^"\\]|\\.)*)"\s*,\s*"([^"]*)"\s*\)', re.S)
_TASK_ID = re.compile(r"^A\d+\.\d+$")


def unit_tests(test_dir: pathlib.Path) -> dict[str, list[UnitTest]]:
    """The test cases of test_dir/tasks/*.cpp by task (read from the trusted sources, not
    from a program the submission is linked into). Hidden ones ([.], the slow ones) are left out."""
    by_task: dict[str, list[UnitTest]] = {}
    for source in sorted((test_dir / "tasks").glob("*.cpp")):
        for match in _TEST_CASE.finditer(source.read_text()):
            name, tags = match.group(1), match.group(2)
            task = name.split(" ")[0]
            if _TASK_ID.match(task) and not re.search(r"\[\.", tags):
                by_task.setdefault(task, []).append(UnitTest(name, task, tags, source.name))
    return by_task


def includes_lights(source: pathlib.Path, seen: frozenset = frozenset()) -> bool:
    """Whether a test file includes lights.h, itself or through a header of the tests' own."""
    for header in re.findall(r'^\s*#\s*include\s+"([^"]+)"', source.read_text(), re.M):
        if pathlib.Path(header).name == LIGHTS_HEADER:
            return True
        path = (source.parent / header).resolve()
        if path.is_file() and path not in seen and includes_lights(path, seen | {path}):
            return True
    return False


@dataclasses.dataclass
class BuildResult:
    programs: dict  # build key -> trace program ("own", or the group's files joined by '+')
    failed: dict  # build key -> the compiler's message, trimmed
    notes: list  # sentences for the report
    taken: list  # student files taken from the submission
    missing: list  # student files the submission lacks (the skeleton's are used)
    ignored: list  # other files in the submission folder, not used
    isolation: str
    seconds: float
    limit_messages: list  # a build limit that was hit, in words
    test_programs: dict = dataclasses.field(default_factory=dict)  # program name -> unit-test program
    test_failed: dict = dataclasses.field(default_factory=dict)  # program name -> why no test program

    def program_for(self, group: tuple[str, ...] | None) -> tuple[pathlib.Path | None, str | None]:
        """The program for a group (None: the submission's own), and a note when it is a fallback.

        A submission whose own files do not build gets no program at all: a course grades
        programs that compile, so every case then scores 0 with the compiler's reason."""
        if "own" in self.failed:
            return None, None
        if group is None:
            return self.programs.get("own"), None
        key = group_key(group)
        if key in self.programs:
            return self.programs[key], None
        if "own" in self.programs:
            return self.programs["own"], f"built with all your own files: {self.failed.get(key, 'the mixed build failed')}"
        return None, None

    def test_program_for(self, group: tuple[str, ...]) -> tuple[pathlib.Path | None, str | None]:
        """The unit-test program that goes with the group's trace program (the same objects),
        or None and why not."""
        program, _ = self.program_for(group)
        if program is None:
            return None, "your files do not compile (see the Build test)"
        name = program.name.replace("trace-own", "tests-own-" + _target(group_key(group)), 1) \
            if program.name == "trace-own" else program.name.replace("trace-", "tests-", 1)
        if name in self.test_programs:
            return self.test_programs[name], None
        return None, self.test_failed.get(name, "the unit tests did not build with your files")


def group_key(group: tuple[str, ...]) -> str:
    return "+".join(group)


def _prebuilt_objects(toolchain: dict) -> dict[str, pathlib.Path]:
    """The grader's prebuilt reference objects by source name ("sampling.cpp" -> its object)."""
    paths = map(pathlib.Path, pathlib.Path(toolchain["referenceObjects"]).read_text().split())
    return {p.name.removesuffix(".o"): p for p in paths}


def _target(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", name)


def _cmake_project(toolchain: dict, student: StudentFiles, src: pathlib.Path, submission_id: str):
    """The submission's CMake project: object libraries per phase, programs per group."""
    skeleton = pathlib.Path(toolchain["skeletonDir"])
    framework = skeleton / "framework"
    by_name = _prebuilt_objects(toolchain)
    cpps = [f for f in student.files if f.endswith(".cpp")]
    # The framework files compiled per solution (they include student headers): whatever the
    # reference's object library holds besides the student files (skeleton/cmake/caustic_solution.cmake).
    callers = [name for name in by_name if name not in cpps]
    lines = [
        "cmake_minimum_required(VERSION 3.22...3.31)",
        "project(caustic-graded LANGUAGES CXX)",
        f'include("{skeleton}/cmake/caustic_dependencies.cmake")',
        f'include("{toolchain["coreTargets"]}")',
        f'set(fw "{framework}")',
        "function(graded_objects name include)",
        "  add_library(${name} OBJECT ${ARGN})",
        '  target_include_directories(${name} PRIVATE "${include}" "${fw}")',
        "  target_link_libraries(${name} PRIVATE caustic_prebuilt::caustic_core caustic_prebuilt::caustic_warnings)",
        f'  target_compile_definitions(${{name}} PRIVATE CAUSTIC_SOLUTION_NAME="graded" '
        f'CAUSTIC_BUILD_ID="graded-{submission_id}")',
        "endfunction()",
        "function(graded_program name)",
        "  add_executable(${name} ${ARGN})",
        "  target_link_libraries(${name} PRIVATE caustic_prebuilt::caustic_core)",
        "endfunction()",
    ]
    own, mixed, ref = src / "own", src / "mixed", src / "ref"
    # Phase 1, own: every student file of the submission (or the skeleton), its lights.h.
    for f in cpps:
        lines.append(f'graded_objects(own_{_target(f)} "{own}" "{own / f}")')
    for c in callers + ["trace_main.cpp"]:
        lines.append(f'graded_objects(own_{_target(c)} "{own}" "${{fw}}/{c}")')
    own_objects = " ".join(f"$<TARGET_OBJECTS:own_{_target(f)}>" for f in cpps + callers + ["trace_main.cpp"])
    lines.append(f"graded_program(trace-own {own_objects})")
    # Phase 2, mixed: the submission's .cpp files (not lights.cpp) beside the reference's lights.h.
    sources = []
    for f in cpps:
        if f != LIGHTS_SOURCE:
            sources.append(f'"{mixed / f}"')
            lines.append(f'graded_objects(mixed_{_target(f)} "{mixed}" "{mixed / f}")')
    lines.append(f'graded_objects(mixed_trace_main "{mixed}" "${{fw}}/trace_main.cpp")')
    # Phase 3, lights: the reference's .cpp files against the submission's lights.h.
    for f in cpps + [TWO_CALL_SOURCE]:
        if f != LIGHTS_SOURCE:
            sources.append(f'"{ref / f}"')
            lines.append(f'graded_objects(ref_{_target(f)} "{own}" "{ref / f}")')
    lines.append(f"set_source_files_properties({' '.join(sources)} PROPERTIES GENERATED TRUE)")
    # The programs. For a group of files: the group's files from the submission, the rest from
    # the reference (prebuilt, or compiled against the submission's lights.h for the A1.2 group).
    groups = sorted({student.group_of(t) for t in student.all_tasks()})
    for group in groups:
        name = f"trace-{_target(group_key(group))}"
        if LIGHTS_HEADER in group:
            for variant, lighting in (("", DIRECT_LIGHTING), ("-two-call", TWO_CALL_SOURCE)):
                objects = [f"$<TARGET_OBJECTS:own_{_target(f)}>" for f in group if f.endswith(".cpp")]
                objects += [f"$<TARGET_OBJECTS:own_{_target(c)}>" for c in callers + ["trace_main.cpp"]]
                for f in cpps:
                    if f not in group:
                        objects.append(f"$<TARGET_OBJECTS:ref_{_target(lighting if f == DIRECT_LIGHTING else f)}>")
                lines.append(f"graded_program({name}{variant} {' '.join(objects)})")
        else:
            objects = [f"$<TARGET_OBJECTS:mixed_{_target(f)}>" for f in group]
            objects += [f'"{by_name[f]}"' for f in cpps if f not in group]
            objects += [f'"{by_name[c]}"' for c in callers] + ["$<TARGET_OBJECTS:mixed_trace_main>"]
            lines.append(f"graded_program({name} {' '.join(objects)})")
    tests_plan = _unit_test_programs(toolchain, student, groups, lines, src, cpps, callers, by_name)
    return "\n".join(lines) + "\n", groups, tests_plan


def _unit_test_programs(toolchain: dict, student: StudentFiles, groups: list, lines: list, src: pathlib.Path,
                        cpps: list, callers: list, by_name: dict) -> dict:
    """Adds the unit-test programs to the project (lines); returns {program: the owntests_*
    objects it needs}. A group's test program has the objects of its trace program (without
    trace_main) and the test files holding its tasks' test cases; where its objects were
    compiled against the submission's lights.h, so are the test files that include lights.h."""
    if "testObjects" not in toolchain:  # a grader build older than the unit tests
        return {}
    test_dir = pathlib.Path(toolchain["testDir"])
    prebuilt_tests = {p.name.removesuffix(".o"): p for p in
                      map(pathlib.Path, pathlib.Path(toolchain["testObjects"]).read_text().split())}
    by_task = unit_tests(test_dir)
    lights_dependent = {f.name for f in (test_dir / "tasks").glob("*.cpp") if includes_lights(f)}
    own = src / "own"
    lines += [
        "caustic_find_catch2(REQUIRED)",
        "function(graded_tests name include)",
        "  add_library(${name} OBJECT ${ARGN})",
        '  target_include_directories(${name} PRIVATE "${include}" "${fw}")',
        "  target_link_libraries(${name} PRIVATE caustic_prebuilt::caustic_core caustic_prebuilt::caustic_warnings "
        "Catch2::Catch2 Boost::headers)",
        '  target_compile_definitions(${name} PRIVATE CAUSTIC_SOURCE_DIR=".")',
        '  file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/objects/${name}.txt" CONTENT "$<TARGET_OBJECTS:${name}>")',
        "endfunction()",
    ]
    for source in sorted(lights_dependent):
        lines.append(f'graded_tests(owntests_{_target(source)} "{own}" "{test_dir / "tasks" / source}")')
    plan = {}

    def add(program: str, objects: list, sources: list, own_lights: bool):
        needed = [f"owntests_{_target(s)}" for s in sources if own_lights and s in lights_dependent]
        objects = objects + [f"$<TARGET_OBJECTS:{t}>" for t in needed]
        objects += [f'"{prebuilt_tests[s]}"' for s in sources if not (own_lights and s in lights_dependent)]
        objects.append(f'"{prebuilt_tests["catch_main.cpp"]}"')
        lines.append(f"graded_program({program} {' '.join(objects)})")
        # Catch2 3 is a library (Catch2 2 only headers): the prebuilt test objects need it.
        lines.append(f"target_link_libraries({program} PRIVATE Catch2::Catch2)")
        plan[program] = needed

    own_objects = [f"$<TARGET_OBJECTS:own_{_target(f)}>" for f in cpps + callers]
    for group in groups:
        tasks = [t for t in student.all_tasks() if student.group_of(t) == group]
        sources = sorted({test.source for t in tasks for test in by_task.get(t, [])})
        if not sources:
            continue
        key = _target(group_key(group))
        add(f"tests-own-{key}", own_objects, sources, True)  # the fallback: all the submission's files
        if LIGHTS_HEADER in group:
            for variant, lighting in (("", DIRECT_LIGHTING), ("-two-call", TWO_CALL_SOURCE)):
                objects = [f"$<TARGET_OBJECTS:own_{_target(f)}>" for f in group if f.endswith(".cpp")]
                objects += [f"$<TARGET_OBJECTS:own_{_target(c)}>" for c in callers]
                objects += [f"$<TARGET_OBJECTS:ref_{_target(lighting if f == DIRECT_LIGHTING else f)}>"
                            for f in cpps if f not in group]
                add(f"tests-{key}{variant}", objects, sources, True)
        else:
            objects = [f"$<TARGET_OBJECTS:mixed_{_target(f)}>" for f in group]
            objects += [f'"{by_name[f]}"' for f in cpps if f not in group] + [f'"{by_name[c]}"' for c in callers]
            add(f"tests-{key}", objects, sources, False)
    return plan


def _trim(output: str, limit: int = 60) -> str:
    """The compiler's errors without the noise: the first error lines and their context."""
    keep = [line for line in output.splitlines()
            if not line.startswith(("[", "ninja: build stopped", "FAILED: ")) and "Building CXX" not in line]
    interesting = [i for i, line in enumerate(keep) if "error" in line or "undefined reference" in line]
    if interesting:
        start = max(0, interesting[0] - 3)
        keep = keep[start:start + limit]
    return "\n".join(keep[:limit]).strip()


def build_submission(toolchain: dict, submission: pathlib.Path, scratch: pathlib.Path,
                     isolation: str = "auto", hide: list = ()) -> BuildResult:
    """`hide`: private_paths(), out of the compiler's reach (an #include of the reference's
    sources by absolute path would otherwise compile them in) in every mode."""
    start = time.monotonic()
    skeleton = pathlib.Path(toolchain["skeletonDir"])
    reference = pathlib.Path(toolchain["referenceDir"])
    student = StudentFiles.read(skeleton)
    # What the sandbox reads comes from a copy beside the scratch (not in it: the scratch
    # becomes the sandbox user's), so that the checkout may lie in a 0700 home (staging.py);
    # from here on the toolchain's paths are the copy's.
    stage = scratch.with_name(scratch.name + "-toolchain")
    toolchain = stage_toolchain(toolchain, stage)
    src = scratch / "src"
    taken, missing, ignored = collect_submission(submission, student, src)
    for f in missing:
        shutil.copyfile(skeleton / "student" / f, src / "own" / f)
    digest = hashlib.sha256()
    for f in student.files:
        digest.update(f.encode() + b"\0" + (src / "own" / f).read_bytes())
    submission_id = digest.hexdigest()[:16]
    prebuilt = _prebuilt_objects(toolchain)
    project_text, groups, tests_plan = _cmake_project(toolchain, student, src, submission_id)
    project, build = scratch / "project", scratch / "build"
    project.mkdir()
    build.mkdir()
    (project / "CMakeLists.txt").write_text(project_text)

    mounts = [Mount(stage)]  # the framework, its library, the prebuilt objects, the unit tests' sources
    notes, failed, limit_messages = [], {}, []
    with Sandbox(mounts, scratch=scratch, mode=isolation, hide=hide) as sandbox:
        def step(argv, what):
            result = sandbox.run(argv, cwd=build, limits=BUILD_LIMITS)
            if result.limits_hit:
                limit_messages.append(f"{what}: {result.describe()}")
            return result

        configure = step([toolchain["cmake"], "-S", str(project), "-B", str(build), "-G", toolchain["generator"],
                          f"-DCMAKE_MAKE_PROGRAM={toolchain['makeProgram']}",
                          f"-DCMAKE_CXX_COMPILER={toolchain['cxxCompiler']}",
                          f"-DCMAKE_BUILD_TYPE={toolchain['buildType'] or 'Release'}"], "configuring")
        if not configure.ok:
            raise RuntimeError("the grader's build project for this submission does not configure (a grader bug):\n" +
                               configure.stdout[-3000:] + configure.stderr[-3000:])
        # As many compile jobs as the CPU quota allows (not ninja's host cores + 2: memory).
        ninja = [toolchain["makeProgram"], "-C", str(build), "-k", "0", "-j", str(usable_cpus())]
        # Phase 1: the submission's own program.
        own = step(ninja + ["trace-own"], "building your files")
        if not (build / "trace-own").is_file():
            failed["own"] = _trim(own.stdout + own.stderr) or own.describe()
        lights_group = next(g for g in groups if LIGHTS_HEADER in g)
        lights_key = _target(group_key(lights_group))
        test_steps = {}  # test program -> the step that linked it (for its error message)

        def build_tests(programs, what):
            """Links the unit-test programs whose submission objects exist (with the owntests_*
            objects they need: compiled now, in a phase with no reference source in sight)."""
            wanted = [p for p in programs if p in tests_plan and "own" not in failed]
            if wanted:
                result = step(ninja + wanted, what)
                test_steps.update((p, result) for p in wanted)

        def compiled(targets) -> bool:
            lists = [build / "objects" / f"{t}.txt" for t in targets]
            return all(f.is_file() and all(pathlib.Path(o).is_file() for o in f.read_text().split()) for f in lists)

        # Phase 1 still: the A1.2 group's test files against the submission's lights.h.
        build_tests([f"tests-own-{lights_key}"], "building the unit tests with your lights.h")
        # Phase 2: the mixed objects, now with the reference's lights.h beside them.
        (src / "mixed").mkdir()
        for f in student.files:
            if f.endswith(".cpp") and f != LIGHTS_SOURCE:
                shutil.copyfile(src / "own" / f, src / "mixed" / f)
        shutil.copyfile(reference / LIGHTS_HEADER, src / "mixed" / LIGHTS_HEADER)
        mixed_targets = [f"trace-{_target(group_key(g))}" for g in groups if LIGHTS_HEADER not in g]
        mixed = step(ninja + mixed_targets, "building your files beside the reference's")
        build_tests([t.replace("trace-", "tests-", 1) for t in mixed_targets if (build / t).is_file()],
                    "building the unit tests beside the reference's files")
        # A group that does not build beside the reference's files is graded with all the
        # submission's own files: its unit tests too (still before the reference's sources come).
        build_tests([t.replace("trace-", "tests-own-", 1) for t in mixed_targets if not (build / t).is_file()],
                    "building the unit tests with all your own files")
        # Phase 3: the reference's sources, against the submission's lights.h.
        (src / "ref").mkdir()
        for f in student.files:
            if f.endswith(".cpp") and f != LIGHTS_SOURCE:
                shutil.copyfile(reference / f, src / "ref" / f)
        shutil.copyfile(pathlib.Path(toolchain["twoCallDirectLighting"]), src / "ref" / TWO_CALL_SOURCE)
        lights_target = f"trace-{lights_key}"
        lights = step(ninja + [lights_target, lights_target + "-two-call"], "building the reference's files with "
                      "your lights.h")
        # Only from objects already built: the owntests_* of phase 1 (compiled here, they would
        # see the reference's sources) and those of the trace program that did link.
        build_tests([f"tests-{lights_key}{variant}" for variant in ("", "-two-call")
                     if (build / f"{lights_target}{variant}").is_file()
                     and compiled(tests_plan.get(f"tests-{lights_key}{variant}", []))], "linking the A1.2 unit tests")
        isolation_used = sandbox.isolation

    programs = {}
    if (build / "trace-own").is_file():
        programs["own"] = build / "trace-own"
    for group in groups:
        key, target = group_key(group), f"trace-{_target(group_key(group))}"
        if (build / target).is_file():
            programs[key] = build / target
        elif LIGHTS_HEADER in group and (build / (target + "-two-call")).is_file():
            programs[key] = build / (target + "-two-call")
            notes.append(f"A1.2 was graded with the reference's two-call {DIRECT_LIGHTING} (getDirection, then "
                         f"getAttenuation), because the reference's {DIRECT_LIGHTING} does not compile against your "
                         "lights.h: fine, that is fix (a) of the handout.")
        elif "own" not in failed:
            if LIGHTS_HEADER in group:
                # Never the compiler's words here: they would quote the reference's sources.
                message = "the reference's files do not compile against your lights.h"
            else:
                message = _trim(mixed.stdout + mixed.stderr) or "it did not build"
            failed[key] = (f"your {', '.join(group)} did not build beside the reference's other files "
                           f"(so this task is graded with all your own files): {message[:400]}")
            notes.append(f"{', '.join(group)}: {failed[key]}")
    test_programs, test_failed = {}, {}
    for program in tests_plan:
        if (build / program).is_file():
            test_programs[program] = build / program
        elif program in test_steps and program.startswith(f"tests-{lights_key}"):
            # Never the compiler's words from phase 3: they could quote the reference's sources.
            test_failed[program] = "the unit tests did not link with your lights.h and the reference's files"
        elif program in test_steps:
            result = test_steps[program]
            test_failed[program] = "the unit tests did not build with your files: " + (
                _trim(result.stdout + result.stderr) or result.describe())[:600]
    return BuildResult(programs, failed, notes, taken, missing, ignored, isolation_used,
                       time.monotonic() - start, limit_messages, test_programs, test_failed)
