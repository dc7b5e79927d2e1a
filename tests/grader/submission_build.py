"""Builds one submission's trace programs: its own, and one per task over the reference.

Per-task grading must not cascade: a wrong A1.1 must cost A1.1's points only. So for every
group of student files (the files of one task, from skeleton/student-files.txt) the build
makes a program with the submission's files of that group and the reference's files for
everything else; plus the submission's own program (all its files) for the end-to-end
cases. Framework objects and the reference's objects come prebuilt from the grader's build
(tests/grader/grader.cmake), so each submission compiles only its own files and links
small programs.

No submission text is compiled in view of anything secret, and the reference's files are
never compiled against a submission's header. So the build has two steps, each in the
sandbox:
  1. compile: the submission's files against its own lights.h (and, where needed, against
     the skeleton's, which every student has), the framework files that include lights.h,
     the unit tests that do, and lights_abi_probe.cpp; the programs made of these alone (the
     submission's own). The sandbox sees the framework, its library, the unit tests' sources
     and objects, and the submission: no reference source or object, no hidden case.
  2. link: the reference's prebuilt objects are copied into the scratch, ninja is asked
     what it would do (it must be links only, or the step is refused), and the per-task
     programs are linked; then the copies are deleted, before any program runs. The links
     run with -fno-lto -fno-use-linker-plugin, so nothing in an object is compiled there.
A program that pairs a submission's objects with the reference's is right only if both
were compiled against headers that lay out the lights alike. The probe, compiled against the
submission's lights.h and run in the sandbox, says how that header lays them out; the grader
compares that with the reference's and the skeleton's (lights-abi-*.txt of the grader's build):
  - the A1.2 program (the submission's lights.h, lights.cpp and the framework files compiled
    against them, the reference's other files) needs the same member offsets and vtable
    slots; with the one-call interface declared as the reference declares it, the
    reference's direct_lighting.cpp, otherwise its two-call variant (fix (a) of A1.2);
  - every other task's program uses the submission's file compiled against its own lights.h
    where that header lays out the lights exactly as the reference's or the skeleton's does,
    else the file compiled against the skeleton's lights.h;
  - where neither fits, the task is graded with all the submission's own files, and the
    report says why (the probe's lines that differ).
Each student file holds one task, so a task's program needs nothing finer than files: an
A1.3 bug in direct_lighting.cpp is in A1.3's program only, and A1.5's program (material.cpp,
whose shade calls directLighting) runs the reference's direct_lighting.cpp.

The same steps link the per-task unit-test programs (unit_tests.py runs them): the Catch2
test cases of skeleton/tests/tasks/ with the objects of that group's trace program (no
trace_main). The test files come prebuilt against the reference's lights.h (grader.cmake);
those that include lights.h are compiled again against the submission's, for the A1.2 group
and for the fallbacks that use all of the submission's own files.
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
from submission_files import collect_submission, remove_tree

LIGHTS_HEADER = "lights.h"
LIGHTS_SOURCE = "lights.cpp"
# The reference's file that calls the lights' interface (A1.3); its two-call variant (fix (a)
# of A1.2) is prebuilt too, for the A1.2 program of a submission that kept that interface.
DIRECT_LIGHTING = "direct_lighting.cpp"
TWO_CALL = " (two-call)"  # the programs key of the lights' group linked with the two-call direct lighting
# What the link step may do: link. Anything else it would run is refused (see build_submission).
_LINK_LINE = re.compile(r"^\[\d+/\d+\] Linking CXX executable \S+$")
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

    def program_for(self, group: tuple[str, ...] | None,
                    lights_interface: str | None = None) -> tuple[pathlib.Path | None, str | None]:
        """The program for a group (None: the submission's own), and a note when it is a fallback.
        lights_interface "two-call": the lights' group with the reference's two-call direct
        lighting, which asks the submission's lights getDirection then getAttenuation.

        A submission whose own files do not build gets no program at all: a course grades
        programs that compile, so every case then scores 0 with the compiler's reason."""
        if "own" in self.failed:
            return None, None
        if group is None:
            return self.programs.get("own"), None
        key = group_key(group)
        if lights_interface == "two-call" and key + TWO_CALL in self.programs:
            return self.programs[key + TWO_CALL], None
        if key in self.programs:
            return self.programs[key], None
        if "own" in self.programs:
            return self.programs["own"], f"built with all your own files: {self.failed.get(key, 'the pairing with the reference failed')}"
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


    def own_test_program_for(self, group: tuple[str, ...]) -> pathlib.Path | None:
        """The group's unit tests linked with all the submission's own files (no reference code)."""
        return self.test_programs.get("tests-own-" + _target(group_key(group)))


def group_key(group: tuple[str, ...]) -> str:
    return "+".join(group)


def needed(group: tuple[str, ...], among: set | None) -> bool:
    """Whether a build asked for `among` (None: every group) makes the group's programs."""
    return among is None or group in among


def _prebuilt_objects(toolchain: dict) -> dict[str, pathlib.Path]:
    """The grader's prebuilt reference objects by source name ("sampling.cpp" -> its object),
    and the two-call direct lighting as TWO_CALL_OBJECT."""
    paths = list(map(pathlib.Path, pathlib.Path(toolchain["referenceObjects"]).read_text().split()))
    objects = {p.name.removesuffix(".o"): p for p in paths}
    two_call = pathlib.Path(toolchain["referenceTwoCallObjects"]).read_text().split()
    if len(two_call) != 1:
        raise RuntimeError(f"{toolchain['referenceTwoCallObjects']} should name one object: a grader bug")
    objects[TWO_CALL_OBJECT] = pathlib.Path(two_call[0])
    return objects


TWO_CALL_OBJECT = "direct_lighting-two-call.cpp"


def _quoted(paths) -> str:
    return " ".join(f'"{p}"' for p in paths)


def _target(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", name)


# ---- How a submission's lights.h lays out the lights, and what may be linked with what ----

def read_fingerprint(text: str) -> dict[str, str]:
    """lights_abi_probe's lines ("slot getDirection 2") as {"slot getDirection": "2"}; at most
    64 lines of 200 characters are read (the text is untrusted)."""
    facts = {}
    for line in text.splitlines()[:64]:
        key, _, value = line[:200].strip().rpartition(" ")
        if key:
            facts[key] = value
    return facts


@dataclasses.dataclass(frozen=True)
class Pairing:
    lights: str | None  # the A1.2 program's direct lighting: "one-call", "two-call", or None (own files)
    others_own: bool  # the other tasks' files as compiled against the submission's lights.h
    why: str  # what differs, for the report (empty when all fits)


def pairing(submission: dict, reference: dict, skeleton: dict) -> Pairing:
    """Which programs pair the submission's objects with the reference's (module docstring)."""
    shared = [k for k in reference if k.startswith(("offset PointLight.", "offset AreaLight.", "slot getDirection",
                                                    "slot getAttenuation"))]
    one_call = [k for k in reference if "LightInformation" in k]
    differ = [k for k in shared if submission.get(k) != reference[k]]
    why = "; ".join(f"{k}: {submission.get(k, 'not said')} in your lights.h, {reference[k]} in the reference's"
                    for k in differ)
    if differ:
        lights = None
    elif all(submission.get(k) == reference[k] for k in one_call):
        lights = "one-call"
    else:
        lights = "two-call"
    return Pairing(lights, submission in (reference, skeleton), why)


# ---- The submission's CMake project ------------------------------------------------------------

@dataclasses.dataclass
class Plan:
    """The project's targets, by the step that makes them."""
    text: str
    groups: list
    objects: dict  # program -> the graded_objects targets it needs (all compiled in step 1)
    link_inputs: dict  # reference object name -> its path in the scratch during the link step
    prebuilt: dict  # reference object name -> the grader's prebuilt object, copied there for that step
    tests: dict  # unit-test program -> the owntests_* objects it needs


def _cmake_project(toolchain: dict, student: StudentFiles, src: pathlib.Path, submission_id: str,
                   link_dir: pathlib.Path) -> Plan:
    """The submission's CMake project: object libraries (compiled in step 1), programs."""
    skeleton = pathlib.Path(toolchain["skeletonDir"])
    framework = skeleton / "framework"
    by_name = _prebuilt_objects(toolchain)
    cpps = [f for f in student.files if f.endswith(".cpp")]
    # The framework files compiled per solution (they include student headers): whatever the
    # reference's object library holds besides the student files (skeleton/cmake/caustic_solution.cmake).
    callers = [name for name in by_name if name not in cpps and name != TWO_CALL_OBJECT]
    link_inputs = {name: link_dir / f"{_target(name)}.o" for name in by_name}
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
        '  file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/objects/${name}.txt" CONTENT "$<TARGET_OBJECTS:${name}>")',
        "endfunction()",
        "function(graded_program name)",
        "  add_executable(${name} ${ARGN})",
        "  target_link_libraries(${name} PRIVATE caustic_prebuilt::caustic_core)",
        # Link-time optimisation would compile what an object carries, with the reference's
        # objects in view: never.
        "  target_link_options(${name} PRIVATE -fno-lto -fno-use-linker-plugin)",
        "endfunction()",
        f"set_source_files_properties({_quoted(link_inputs.values())} PROPERTIES GENERATED TRUE EXTERNAL_OBJECT TRUE)",
    ]
    own, public = src / "own", src / "public"
    objects: dict[str, list] = {}

    def program(name: str, parts: list[str]):
        """parts: graded_objects targets, or reference object names (linked from the copies)."""
        items = [f'"{link_inputs[p]}"' if p in link_inputs else f"$<TARGET_OBJECTS:{p}>" for p in parts]
        lines.append(f"graded_program({name} {' '.join(items)})")
        objects[name] = [p for p in parts if p not in link_inputs]

    # Step 1: every student file of the submission (or the skeleton) against its own lights.h,
    # the framework files that include it, and again against the skeleton's lights.h.
    for f in cpps:
        lines.append(f'graded_objects(own_{_target(f)} "{own}" "{own / f}")')
    for c in callers + ["trace_main.cpp"]:
        lines.append(f'graded_objects(own_{_target(c)} "{own}" "${{fw}}/{c}")')
    for f in cpps:
        if f != LIGHTS_SOURCE:
            lines.append(f'graded_objects(public_{_target(f)} "{public}" "{public / f}")')
    lines.append(f'graded_objects(public_trace_main "{public}" "${{fw}}/trace_main.cpp")')
    lines.append(f'add_executable(lights-abi-probe "{toolchain["lightsAbiProbe"]}")')
    lines.append(f'target_include_directories(lights-abi-probe PRIVATE "{own}" "${{fw}}")')
    lines.append("target_link_libraries(lights-abi-probe PRIVATE caustic_prebuilt::caustic_warnings glm::glm)")
    program("trace-own", [f"own_{_target(f)}" for f in cpps + callers + ["trace_main.cpp"]])
    # Step 2: the per-task programs, the group's files from the submission, the rest the reference's.
    groups = sorted({student.group_of(t) for t in student.all_tasks()})
    for group in groups:
        name = f"trace-{_target(group_key(group))}"
        if LIGHTS_HEADER in group:
            for variant, lighting in (("", DIRECT_LIGHTING), ("-two-call", TWO_CALL_OBJECT)):
                parts = [f"own_{_target(f)}" for f in group if f.endswith(".cpp")]
                parts += [f"own_{_target(c)}" for c in callers + ["trace_main.cpp"]]
                parts += [lighting if f == DIRECT_LIGHTING else f for f in cpps if f not in group]
                program(name + variant, parts)
        else:
            for variant, prefix in (("", "own_"), ("-public", "public_")):
                parts = [prefix + _target(f) for f in group]
                parts += [f for f in cpps if f not in group] + callers + ["public_trace_main"]
                program(name + variant, parts)
    tests = _unit_test_programs(toolchain, student, groups, lines, src, cpps, callers, program)
    return Plan("\n".join(lines) + "\n", groups, objects, link_inputs, by_name, tests)


def _unit_test_programs(toolchain: dict, student: StudentFiles, groups: list, lines: list, src: pathlib.Path,
                        cpps: list, callers: list, program) -> dict:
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

    def add(name: str, parts: list, sources: list, own_lights: bool):
        needed = [f"owntests_{_target(s)}" for s in sources if own_lights and s in lights_dependent]
        program(name, parts + needed)
        prebuilt = [prebuilt_tests[s] for s in sources if not (own_lights and s in lights_dependent)]
        prebuilt.append(prebuilt_tests["catch_main.cpp"])
        lines.append(f"target_sources({name} PRIVATE {_quoted(prebuilt)})")
        # Catch2 3 is a library (Catch2 2 only headers): the prebuilt test objects need it.
        lines.append(f"target_link_libraries({name} PRIVATE Catch2::Catch2)")
        plan[name] = needed

    for group in groups:
        tasks = [t for t in student.all_tasks() if student.group_of(t) == group]
        sources = sorted({test.source for t in tasks for test in by_task.get(t, [])})
        if not sources:
            continue
        key = _target(group_key(group))
        add(f"tests-own-{key}", [f"own_{_target(f)}" for f in cpps + callers], sources, True)  # the fallback
        if LIGHTS_HEADER in group:
            for variant, lighting in (("", DIRECT_LIGHTING), ("-two-call", TWO_CALL_OBJECT)):
                parts = [f"own_{_target(f)}" for f in group if f.endswith(".cpp")]
                parts += [f"own_{_target(c)}" for c in callers]
                parts += [lighting if f == DIRECT_LIGHTING else f for f in cpps if f not in group]
                add(f"tests-{key}{variant}", parts, sources, True)
        else:
            for variant, prefix in (("", "own_"), ("-public", "public_")):
                parts = [prefix + _target(f) for f in group] + [f for f in cpps if f not in group] + callers
                add(f"tests-{key}{variant}", parts, sources, False)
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


PROBE_LIMITS = Limits(cpu_seconds=5, wall_seconds=30, memory_bytes=1 << 30, output_bytes=16 << 10, file_bytes=1 << 20)


def build_submission(toolchain: dict, submission: pathlib.Path, scratch: pathlib.Path,
                     isolation: str = "auto", hide: list = (), groups: set | None = None,
                     test_groups: set | None = None) -> BuildResult:
    """`hide`: private_paths(), out of the compiler's reach (an #include of the reference's
    sources by absolute path would otherwise compile them in) in every mode.
    `groups`, `test_groups`: the groups whose per-task programs, and whose unit-test programs,
    the grading will run (None: every group). The submission's own program is always built:
    it decides whether the files compile. A grading of a few cases (`grade --cases`) then
    compiles no unit test it will not run: they are the build's slowest files."""
    start = time.monotonic()
    skeleton = pathlib.Path(toolchain["skeletonDir"])
    student = StudentFiles.read(skeleton)
    # What the sandbox reads comes from a copy beside the scratch (not in it: the scratch
    # becomes the sandbox user's), so that the checkout may lie in a 0700 home (staging.py);
    # from here on the toolchain's paths are the copy's. The copy holds no reference object.
    stage = scratch.with_name(scratch.name + "-toolchain")
    original = toolchain
    toolchain = stage_toolchain(toolchain, stage)
    src = scratch / "src"
    taken, missing, ignored = collect_submission(submission, student, src)
    for f in missing:
        shutil.copyfile(skeleton / "student" / f, src / "own" / f)
    # The submission's .cpp files beside the skeleton's lights.h (the interface every student has).
    (src / "public").mkdir()
    for f in student.files:
        if f.endswith(".cpp") and f != LIGHTS_SOURCE:
            shutil.copyfile(src / "own" / f, src / "public" / f)
    shutil.copyfile(skeleton / "student" / LIGHTS_HEADER, src / "public" / LIGHTS_HEADER)
    digest = hashlib.sha256()
    for f in student.files:
        digest.update(f.encode() + b"\0" + (src / "own" / f).read_bytes())
    submission_id = digest.hexdigest()[:16]
    link_dir = scratch / "link"
    plan = _cmake_project(toolchain, student, src, submission_id, link_dir)
    project, build = scratch / "project", scratch / "build"
    project.mkdir()
    build.mkdir()
    (project / "CMakeLists.txt").write_text(plan.text)
    expected = {side: read_fingerprint(pathlib.Path(original[key]).read_text())
                for side, key in (("reference", "lightsAbiReference"), ("skeleton", "lightsAbiSkeleton"))}

    asked = [g for g in plan.groups if needed(g, groups) or needed(g, test_groups)]  # the groups to make programs of
    mounts = [Mount(stage)]  # the framework, its library, the unit tests' sources and objects, the probe
    notes, failed, limit_messages = [], {}, []
    with Sandbox(mounts, scratch=scratch, mode=isolation, hide=hide) as sandbox:
        def step(argv, what, limits=BUILD_LIMITS):
            result = sandbox.run(argv, cwd=build, limits=limits)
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

        def compiled(targets) -> bool:
            lists = [build / "objects" / f"{t}.txt" for t in targets]
            return all(f.is_file() and all(pathlib.Path(o).is_file() for o in f.read_text().split()) for f in lists)

        # Step 1, compile: the submission's own program, its unit tests with all its own files,
        # the probe; then, unless its lights.h lays out the lights as the reference's or the
        # skeleton's does, its files against the skeleton's lights.h.
        own = step(ninja + ["trace-own"], "building your files")
        if not (build / "trace-own").is_file():
            failed["own"] = _trim(own.stdout + own.stderr) or own.describe()
        own_tests = [f"tests-own-{_target(group_key(g))}" for g in plan.groups if needed(g, test_groups)]
        own_tests = [p for p in own_tests if p in plan.tests]
        test_steps = {}  # test program -> the step that built it (for its error message)
        if "own" not in failed and own_tests:
            result = step(ninja + own_tests, "building the unit tests with your files")
            test_steps.update((p, result) for p in own_tests)
        # Every per-task program but the lights' runs trace_main compiled beside the skeleton's lights.h.
        main = ["public_trace_main"] if any(LIGHTS_HEADER not in g for g in asked) else []
        step(ninja + ["lights-abi-probe"] + main, "building the lights' layout probe")
        fingerprint = {}
        if (build / "lights-abi-probe").is_file():
            probe = step([str(build / "lights-abi-probe")], "running the lights' layout probe", PROBE_LIMITS)
            if probe.ok:
                fingerprint = read_fingerprint(probe.stdout)
        fits = pairing(fingerprint, expected["reference"], expected["skeleton"]) if fingerprint else \
            Pairing(None, False, "the layout probe did not build or run with your lights.h")
        public = None
        if not fits.others_own:
            public = step(ninja + [f"public_{_target(f)}" for f in student.files
                                   if f.endswith(".cpp") and f != LIGHTS_SOURCE and any(f in g for g in asked)],
                          "building your files beside the skeleton's lights.h")

        # Which per-task programs to link: those whose own objects all compiled.
        wanted = []
        for group in asked:
            name = f"trace-{_target(group_key(group))}"
            if LIGHTS_HEADER in group:
                chosen = {"one-call": name, "two-call": name + "-two-call"}.get(fits.lights)
            else:
                chosen = name if fits.others_own else name + "-public"
            if chosen and "own" not in failed and compiled(plan.objects[chosen]):
                wanted.append(chosen)
                if chosen == name and LIGHTS_HEADER in group:  # the pair too, for the two-call cases
                    wanted.append(name + "-two-call")
                tests = chosen.replace("trace-", "tests-", 1)
                if needed(group, test_groups) and tests in plan.tests and compiled(plan.objects[tests]):
                    wanted.append(tests)
        # Step 2, link: the reference's objects come in now, and leave before anything runs.
        if wanted:
            link_dir.mkdir()
            try:
                for name, copy in plan.link_inputs.items():
                    shutil.copyfile(plan.prebuilt[name], copy)
                dry = step(ninja[:3] + ["-n"] + wanted, "checking the link step")
                other = [line for line in dry.stdout.splitlines()
                         if line.startswith("[") and not _LINK_LINE.match(line)]
                if not dry.ok or other:
                    raise RuntimeError("the link step would do more than link (a grader bug: submission_build.py): " +
                                       "; ".join(other[:3]) + dry.stderr[-500:])
                linked = step(ninja + wanted, "linking your files with the reference's")
                test_steps.update((p, linked) for p in wanted if p.startswith("tests-"))
            finally:
                remove_tree(link_dir)
        isolation_used = sandbox.isolation

    programs = {}
    if (build / "trace-own").is_file():
        programs["own"] = build / "trace-own"
    for group in asked:  # a group not asked for has no program, and nothing to explain
        key, name = group_key(group), f"trace-{_target(group_key(group))}"
        # The variant the pairing chose comes first in `wanted` (the lights' two-call program
        # may follow it, for the two-call cases): a chosen program that did not link is no
        # reason to grade with another variant.
        chosen = next((n for n in (name, name + "-two-call", name + "-public") if n in wanted), None)
        found = [build / chosen] if chosen and (build / chosen).is_file() else []
        two_call = build / (name + "-two-call")
        if LIGHTS_HEADER in group and two_call.name in wanted and two_call.is_file():
            programs[key + TWO_CALL] = two_call
        if found:
            programs[key] = found[0]
            if found[0].name.endswith("-two-call"):
                notes.append(f"A1.2 was graded with the reference's two-call {DIRECT_LIGHTING} (getDirection, then "
                             "getAttenuation), because your lights.h does not declare getAllLightInformation as the "
                             "reference does: fine, that is fix (a) of the handout.")
            continue
        if "own" in failed:
            continue
        if LIGHTS_HEADER in group:
            reason = f"your lights.h lays out the lights differently from the reference's ({fits.why})" \
                if fits.lights is None else "it did not link with the reference's files"
        elif public is not None and not compiled(plan.objects[name + "-public"]):
            reason = "beside the skeleton's lights.h they do not compile: " + (
                _trim(public.stdout + public.stderr) or public.describe())[:400]
        else:
            reason = "they did not link with the reference's files"
        failed[key] = (f"your {', '.join(group)} could not be paired with the reference's other files "
                       f"(so this task is graded with all your own files): {reason}")
        notes.append(f"{', '.join(group)}: {failed[key]}")
    if any(p.name.endswith("-public") for p in programs.values()):
        notes.append("Your lights.h lays out the lights otherwise than the reference's lights.h"
                     + (f" ({fits.why})" if fits.why else " (its classes' sizes differ)") +
                     ", so for the per-task programs your other files were compiled against the skeleton's "
                     "lights.h: that is fine as long as they use only what it declares.")
    test_programs, test_failed = {}, {}
    for name in plan.tests:
        if (build / name).is_file() and (name.startswith("tests-own-") or name in wanted):
            test_programs[name] = build / name
        elif name in test_steps:
            result = test_steps[name]
            test_failed[name] = "the unit tests did not build with your files: " + (
                _trim(result.stdout + result.stderr) or result.describe())[:600]
    return BuildResult(programs, failed, notes, taken, missing, ignored, isolation_used,
                       time.monotonic() - start, limit_messages, test_programs, test_failed)
