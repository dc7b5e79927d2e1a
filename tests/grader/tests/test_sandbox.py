#!/usr/bin/env python3
"""Tests of sandbox.py: every misbehaviour of a submission, contained, in every mode this
machine offers (bubblewrap; the unprivileged user where it runs as root; limits only).

    python3 test_sandbox.py [--work DIR] [unittest arguments, e.g. BubblewrapTests]

Each mode's class builds tests/grader/tests/sandbox_misbehave.cpp inside its own sandbox (the
"normal run" test: the compiler works there), then runs it misbehaving. unittest, not
pytest: Debian's python3 has no pytest. A mode this machine lacks is skipped, saying why.
"""
import dataclasses
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import uuid
from types import SimpleNamespace
from unittest import mock
from pathlib import Path

HERE = Path(__file__).resolve().parent
import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
from sandbox import GraderInterrupted, Limits, Mount, RunResult, Sandbox, SandboxError, protect, read_output  # noqa: E402
from private_paths import private_paths  # noqa: E402
from sandbox_users import reachable_folder  # noqa: E402
import sandbox as sandbox_module  # noqa: E402
import sandbox_cgroup  # noqa: E402
from running_processes import processes_naming  # noqa: E402
import sandbox_users  # noqa: E402
import sandbox_watch  # noqa: E402

WORK = None  # --work: the build tree's folder for these tests (a test writes only there, or
# where the build tree lies in a 0700 home, in a temporary folder it removes: reachable_folder)
ROOT = os.geteuid() == 0
FAST = Limits(cpu_seconds=5, wall_seconds=10, memory_bytes=1 << 30, output_bytes=64 << 10, file_bytes=1 << 20,
              processes=64)


class ModeTests:
    """The cases, run by one subclass per mode."""
    mode = None

    @classmethod
    def setUpClass(cls):
        # The sandbox's user must reach its scratch: in the build tree unless that lies in a 0700 home.
        cls.work = reachable_folder(Path(WORK or tempfile.gettempdir()), f"{cls.mode}-")
        cls.addClassCleanup(shutil.rmtree, cls.work, True)
        cls.scratch = cls.work / "scratch"
        cls.scratch.mkdir()
        (cls.scratch / "misbehave.cpp").write_bytes((HERE / "sandbox_misbehave.cpp").read_bytes())
        cls.sandbox = Sandbox([], cls.scratch, mode=cls.mode)
        try:
            cls.sandbox.isolation
        except SandboxError as error:
            raise unittest.SkipTest(f"mode {cls.mode} does not work here: {error}")
        start = time.monotonic()
        cls.build = cls.sandbox.run(["g++", "-O0", "-o", "misbehave", "misbehave.cpp"], cwd=cls.scratch,
                                    limits=Limits(wall_seconds=60))
        cls.build_seconds = time.monotonic() - start
        cls.program = str(cls.scratch / "misbehave")

    @classmethod
    def tearDownClass(cls):
        cls.sandbox.close()

    def run_program(self, *args, limits=FAST, sandbox=None) -> RunResult:
        return (sandbox or self.sandbox).run([self.program, *map(str, args)], cwd=self.scratch, limits=limits)

    def assertNoSurvivors(self, token):
        for _ in range(50):  # a killed process may take a moment to leave /proc
            if not processes_naming(token):
                return
            time.sleep(0.02)
        self.fail(f"processes survived the run: {processes_naming(token)}")

    # -- a normal run, crashes --------------------------------------------------------------
    def test_a_normal_build_and_run(self):
        self.assertTrue(self.build.ok, self.build.describe() + self.build.stderr)
        result = self.run_program("hello")
        self.assertEqual((result.returncode, result.signal_name, result.limits_hit), (0, None, []))
        self.assertEqual((result.stdout, result.stderr), ("hello on stdout\n", "hello on stderr\n"))
        self.assertEqual(result.describe(), "completed normally")
        self.assertEqual(result.isolation, self.sandbox.isolation)
        self.assertEqual(self.run_program("exit", 3).describe(), "exited with status 3")

    def test_segfault(self):
        result = self.run_program("segfault")
        self.assertEqual((result.returncode, result.signal_name), (None, "SIGSEGV"))
        self.assertEqual(result.describe(), "killed by SIGSEGV (segmentation fault)")

    def test_abort(self):
        self.assertEqual(self.run_program("abort").signal_name, "SIGABRT")

    # -- killed from outside: run again once, then the grader's fault ------------------------
    def test_a_run_killed_from_outside_once_is_run_again(self):
        marker = self.scratch / "killed-once"
        marker.unlink(missing_ok=True)
        # SIGKILL is what an operator, the OOM killer or a uid-wide kill sends; no limit of
        # ours sends it without saying so (the wall limit, the CPU hard limit are named).
        script = 'if [ -e killed-once ]; then echo second run; else : > killed-once; kill -9 $$; fi'
        result = self.sandbox.run(["sh", "-c", script], cwd=self.scratch, limits=FAST)
        self.assertTrue(result.ok, result.describe())
        self.assertEqual(result.stdout, "second run\n")

    def test_a_run_killed_from_outside_twice_interrupts_the_grading(self):
        with self.assertRaisesRegex(GraderInterrupted, "sh was ended from outside the sandbox twice: it was killed "
                                                       "by SIGKILL"):
            self.sandbox.run(["sh", "-c", "kill -9 $$"], cwd=self.scratch, limits=FAST)
        # A limit of ours is the program's own doing, never an interruption.
        result = self.run_program("spin", limits=dataclasses.replace(FAST, wall_seconds=1))
        self.assertIsNone(result.interrupted)
        self.assertTrue(result.limits_hit)

    def test_uncaught_exception(self):
        result = self.run_program("throw")
        self.assertEqual(result.signal_name, "SIGABRT")
        self.assertEqual(result.describe(), "ended by an uncaught C++ exception (std::runtime_error: planted failure)")

    def test_a_missing_program(self):
        result = self.sandbox.run(["./no-such-program"], cwd=self.scratch, limits=FAST)
        self.assertEqual(result.returncode, 127)
        self.assertIn("could not be started", result.describe())

    # -- limits -----------------------------------------------------------------------------
    def test_infinite_loop_hits_the_cpu_limit(self):
        result = self.run_program("spin", limits=Limits(cpu_seconds=1, wall_seconds=60))
        self.assertEqual(result.limits_hit, ["cpu time 1 s"])  # the CPU limit, not the wall limit, stopped it
        self.assertIn("CPU-time limit of 1 s", result.describe())

    def test_sleeping_forever_hits_the_wall_limit(self):
        result = self.run_program("sleep", limits=Limits(wall_seconds=0.5))
        self.assertEqual(result.limits_hit, ["wall time 0.5 s"])
        self.assertEqual(result.describe(), "ran past its wall-time limit of 0.5 s and was stopped")
        self.assertLess(result.wall_seconds, 10)  # stopped, not slept out (generous: the machine may be loaded)

    def test_a_child_that_ignores_sigterm_and_leaves_the_group_dies(self):
        token = uuid.uuid4().hex
        result = self.run_program("orphan", token)  # the child outlives its parent
        self.assertEqual(result.returncode, 0)
        self.assertNoSurvivors(token)
        result = self.run_program("orphan", token, "stay", limits=Limits(wall_seconds=0.5))
        self.assertEqual(result.limits_hit, ["wall time 0.5 s"])
        self.assertNoSurvivors(token)

    def test_unbounded_memory_hits_the_memory_limit(self):
        result = self.run_program("allocate", limits=Limits(memory_bytes=256 << 20))
        self.assertEqual(result.signal_name, "SIGABRT")
        self.assertEqual(result.limits_hit, ["memory 256 MiB"])
        self.assertEqual(result.describe(), "ran out of memory (limit: 256 MiB of address space)")

    def test_gigabytes_on_stdout_are_cut_short(self):
        result = self.run_program("flood")
        self.assertEqual(result.limits_hit, ["output 64 KiB"])
        self.assertTrue(result.output_truncated)
        self.assertLess(len(result.stdout), (64 << 10) + (16 << 10) + 200)  # the head, a mark, the tail
        self.assertIn("bytes of output not kept (limit 64 KiB)", result.stdout)
        self.assertLess(result.wall_seconds, FAST.wall_seconds)  # the cap stopped it, not the wall limit

    def test_a_huge_output_file_hits_the_file_size_limit(self):
        result = self.run_program("big-file", self.scratch / "huge.bin")
        self.assertEqual(result.signal_name, "SIGXFSZ")
        self.assertEqual(result.limits_hit, ["file size 1 MiB"])
        self.assertLessEqual((self.scratch / "huge.bin").stat().st_size, 1 << 20)
        (self.scratch / "huge.bin").unlink()

    def test_many_small_files_hit_the_disk_limit(self):
        folder = self.scratch / "many"
        folder.mkdir(exist_ok=True)
        result = self.sandbox.run([self.program, "many-files"], cwd=folder, limits=Limits(disk_bytes=2 << 20))
        self.assertEqual(result.limits_hit, ["disk 2 MiB"])
        self.assertIn("disk limit of 2 MiB", result.describe())
        shutil.rmtree(folder)

    def test_a_fork_bomb_is_bounded_and_leaves_nothing(self):
        if self.mode == "none":
            self.skipTest("limits only: RLIMIT_NPROC would count every process of the grader's user")
        token = uuid.uuid4().hex
        result = self.run_program("fork-bomb", token, limits=Limits(wall_seconds=2, processes=16))
        self.assertIn("wall time 2 s", result.limits_hit)
        self.assertIn("processes 16", result.limits_hit)  # "fork: Resource temporarily unavailable"
        self.assertNoSurvivors(token)

    def test_a_busy_neighbour_takes_no_more_than_one_run_s_share_of_the_cpu(self):
        # A submission whose children each start a session of their own once took most of the
        # CPU from the gradings beside it (their renders ran past their limits). With a cgroup
        # per run the kernel shares the CPU by run: a correct neighbour's fixed work of 0.5
        # CPU-seconds took 0.65 s of wall time here beside 40 busy processes, and 4.9 s with the
        # groups taken away (bubblewrap, 2 cores; the user mode without them killed it by uid).
        # The busy run lives 6 s, so an unfair share cannot finish the work within the 3 s
        # allowed (2/41 of the CPU for 4.5 s is 0.2 CPU-seconds); 3 s leaves room for the rest
        # of a loaded machine.
        if "CPU shared equally" not in self.sandbox.isolation:
            self.skipTest(f"the CPU is not shared by run here: {self.sandbox.isolation}")
        token = uuid.uuid4().hex  # two runs at once (in one sandbox here: each run has its own group)
        busy = threading.Thread(target=self.run_program, args=("busy-children", token, 40),
                                kwargs={"limits": Limits(wall_seconds=6, processes=64)})
        busy.start()
        try:
            time.sleep(1.5)  # its children are spinning
            self.assertGreaterEqual(len(processes_naming(token)), 40)
            start = time.monotonic()
            work = self.run_program("cpu-work", 0.5)
            seconds = time.monotonic() - start
        finally:
            busy.join()
        self.assertEqual(work.returncode, 0, work.describe())
        self.assertLess(seconds, 3.0, f"0.5 CPU-seconds of work took {seconds:.1f} s beside 40 busy processes")
        self.assertNoSurvivors(token)

    def test_shared_memory_and_lock_files_are_gone_when_the_sandbox_closes(self):
        # They outlive every process: a daemon once left both behind in the user mode.
        if self.mode == "none":
            self.skipTest("limits only: the grader's own user, whose files are its own")
        name = f"caustic-test-{uuid.uuid4().hex}"
        with Sandbox([], self.scratch, mode=self.mode) as sandbox:
            result = self.run_program("leave-ipc-and-lock", name, sandbox=sandbox)
            uid = sandbox.user[1] if sandbox.user else os.geteuid()
        self.assertEqual(result.returncode, 0, result.describe())
        self.assertNotIn("segment -1", result.stdout)
        self.assertFalse(Path("/run/lock", name).exists(), "a lock file of the sandbox's user was left")
        rows = Path("/proc/sysvipc/shm").read_text().splitlines()[1:]
        self.assertFalse([r for r in rows if r.split()[7] == str(uid)], "a shared-memory segment was left")

    def test_ending_a_run_kills_nothing_outside_it_with_the_same_uid(self):
        # Another grading (a chroot's or container's) may run as the same uid: a bubblewrap
        # sandbox's processes are its pid namespace's, a run's are its cgroup's, and only
        # those die with it.
        slot = getattr(self.sandbox, "_slot", None)
        if slot is None:
            self.skipTest("no sandbox user here (the grader is not root)")
        if slot.kill_by_uid:
            self.skipTest(f"this machine gives no cgroup per run: {self.sandbox.isolation}")
        token = uuid.uuid4().hex
        neighbour = subprocess.Popen([sandbox_module._python(), "-c", "import time; time.sleep(120)", token],
                                     user=slot.uid, group=slot.gid, extra_groups=[], cwd="/")
        self.addCleanup(neighbour.wait)
        self.addCleanup(neighbour.kill)
        result = self.run_program("orphan", token)  # its own orphan must still die
        self.assertEqual(result.returncode, 0)
        time.sleep(0.2)
        self.assertIsNone(neighbour.poll(), "the run's end killed a process of the same uid outside it")
        self.assertEqual(processes_naming(token), [neighbour.pid])

    # -- what it may see and touch ----------------------------------------------------------
    def test_a_protected_file_cannot_be_read(self):
        if self.mode == "none" or not ROOT:
            self.skipTest("the program runs as the grader's own user: protect() keeps out only another "
                          "(without root, bubblewrap's hide= does it: see test_only_the_mounts_are_visible...)")
        secret = self.work / "references"
        secret.mkdir()
        (secret / "reference.exr").write_text("reference")
        protect(secret)
        self.assertEqual(secret.stat().st_mode & 0o777, 0o700)
        with Sandbox([Mount(self.work)], self.scratch, mode=self.mode) as sandbox:  # even when mounted
            result = self.run_program("read", secret / "reference.exr", sandbox=sandbox)
        self.assertIn("reference.exr: not readable", result.stdout)

    def test_the_grader_s_private_paths_cannot_be_read(self):
        # What grading_run gives every sandbox as hide= (private_paths.py), for a checkout
        # laid out as the real one, here under the work folder (user mode protect()s them).
        if self.mode == "none":
            self.skipTest("limits only: the program reads whatever the grader's user can")
        source = self.work / "checkout"
        files = ["assignments/a/grading.json", "assignments/a/references/grading/r.exr", "reference/material.cpp",
                 "tests/grader/hidden/test-cases.json", "tests/grader/hidden/references/h.exr",
                 "build/bin/trace-reference"]
        for name in files + ["assignments/a/scenes/s.ray"]:
            (source / name).parent.mkdir(parents=True, exist_ok=True)
            (source / name).write_text("secret")
        for folder in [source] + [p for p in source.rglob("*") if p.is_dir()]:
            folder.chmod(0o755)
        manifest = SimpleNamespace(path=source / "assignments/a/grading.json", directory=source / "assignments/a",
                                   hidden_dir=source / "tests/grader/hidden")
        toolchain = {"sourceDir": str(source), "referenceDir": str(source / "reference"),
                     "traceReference": str(source / "build/bin/trace-reference")}
        hide = private_paths(toolchain, manifest)
        with Sandbox([], self.scratch, mode=self.mode, hide=hide) as sandbox:
            result = self.run_program("read", *(source / name for name in files + ["assignments/a/scenes/s.ray"]),
                                      sandbox=sandbox)
        for name in files:
            self.assertIn(f"{source / name}: not readable", result.stdout)
        if self.mode == "user":  # the scenes' folder stays open: students have the scenes
            self.assertIn("s.ray: readable", result.stdout)

    def test_writing_outside_the_scratch_directory_fails(self):
        if self.mode == "none":
            self.skipTest("limits only: the program can write wherever the grader's user can")
        token = uuid.uuid4().hex
        framework = self.work / "framework"
        framework.mkdir(exist_ok=True)
        targets = [HERE / f"written-{token}", framework / "header.h", Path(f"/tmp/written-{token}")]
        with Sandbox([Mount(framework)], self.scratch, mode=self.mode) as sandbox:
            result = self.run_program("write", *targets, sandbox=sandbox)
            for target in targets[:2]:
                self.assertIn(f"{target}: not written", result.stdout)
                self.assertFalse(target.exists())
            if self.mode == "bubblewrap":  # a private /tmp, gone with the sandbox
                self.assertFalse(targets[2].exists())
        self.assertFalse(targets[2].exists(), "close() removes what the sandbox's user left in /tmp")

    def test_an_output_link_is_refused(self):
        (self.scratch / "out.exr").unlink(missing_ok=True)
        os.symlink("/etc/passwd", self.scratch / "out.exr")  # what a program could leave
        with self.assertRaisesRegex(SandboxError, "symbolic link"):
            read_output(self.scratch, "out.exr")
        (self.scratch / "out.exr").unlink()
        (self.scratch / "out.exr").write_bytes(b"image")
        self.assertEqual(read_output(self.scratch, "out.exr"), b"image")


class BubblewrapTests(ModeTests, unittest.TestCase):
    mode = "bubblewrap"

    def test_no_network(self):
        with socket.socket() as listener:
            listener.bind(("127.0.0.1", 0))
            listener.listen()
            result = self.run_program("connect", listener.getsockname()[1])
        self.assertIn("127.0.0.1: not connected", result.stdout)

    def test_only_the_mounts_are_visible_and_hidden_paths_are_empty(self):
        visible = self.work / "visible"
        (visible / "hidden").mkdir(parents=True, exist_ok=True)
        (visible / "scene.ray").write_text("scene")
        (visible / "hidden" / "case.exr").write_text("hidden")
        for path in (visible, visible / "hidden"):
            path.chmod(0o755)
        with Sandbox([Mount(visible)], self.scratch, mode="bubblewrap", hide=[visible / "hidden"]) as sandbox:
            result = self.run_program("read", visible / "scene.ray", visible / "hidden" / "case.exr",
                                      project_paths.GRADER / "sandbox.py", sandbox=sandbox)
        self.assertIn("scene.ray: readable", result.stdout)
        self.assertIn("case.exr: not readable", result.stdout)
        self.assertIn("sandbox.py: not readable", result.stdout)  # the repository is not mounted

    def test_cmake_ninja_and_python_work_inside(self):
        project = self.scratch / "project"
        project.mkdir(exist_ok=True)
        (project / "CMakeLists.txt").write_text("cmake_minimum_required(VERSION 3.22)\nproject(p CXX)\n"
                                                "add_executable(p p.cpp)\n")
        (project / "p.cpp").write_text("int main() { return 0; }\n")
        result = self.sandbox.run(["sh", "-c", "cmake -S project -B project/build -G Ninja > /dev/null && "
                                   "cmake --build project/build > /dev/null && project/build/p && "
                                   "python3 -c 'print(6 * 7)'"], cwd=self.scratch, limits=Limits(wall_seconds=60))
        self.assertTrue(result.ok, result.describe() + result.stderr)
        self.assertEqual(result.stdout, "42\n")


@unittest.skipUnless(ROOT, "the unprivileged-user mode needs the grader to run as root")
class UserTests(ModeTests, unittest.TestCase):
    mode = "user"


class LimitsOnlyTests(ModeTests, unittest.TestCase):
    mode = "none"


class CgroupTests(unittest.TestCase):
    """sandbox_cgroup.py: where a run's group is made, and what a crashed grader leaves."""

    def test_a_cgroup_path_is_placed_under_the_mount_of_its_hierarchy(self):
        below = sandbox_cgroup._below
        self.assertEqual(below("/sys/fs/cgroup", "/", "/user.slice/a.scope"), Path("/sys/fs/cgroup/user.slice/a.scope"))
        self.assertEqual(below("/sys/fs/cgroup", "/", "/"), Path("/sys/fs/cgroup"))
        self.assertEqual(below("/c", "/docker/x", "/docker/x/y"), Path("/c/y"))  # a container's own subtree
        self.assertIsNone(below("/c", "/docker/x", "/docker/other"))

    def test_the_groups_of_a_grader_that_died_are_emptied_and_removed(self):
        groups = sandbox_cgroup.RunGroups()
        if not groups.usable():
            self.skipTest(f"no cgroup per run here: {groups.why_not}")
        parent = groups.folder.parent
        dead = subprocess.Popen(["true"])
        dead.wait()  # its pid names the folder of a grader that is gone
        stale = parent / f"caustic-sandbox-{dead.pid}"
        (stale / "run-0").mkdir(parents=True)
        token = uuid.uuid4().hex
        left = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)", token])
        self.addCleanup(left.wait)
        self.addCleanup(left.kill)
        (stale / "run-0" / "cgroup.procs").write_text(str(left.pid))
        sandbox_cgroup._remove_stale(parent)  # what the next grader's first group does
        self.assertEqual(left.wait(timeout=10), -9)
        self.assertFalse(stale.exists())
        groups.remove()


class DescribeTests(unittest.TestCase):
    """The one-line reasons, and the choice of mode, without running a program."""

    def test_auto_falls_back_and_says_why_where_bwrap_is_missing(self):
        real_which = shutil.which
        scratch = reachable_folder(Path(WORK or tempfile.gettempdir()), "describe-")
        self.addCleanup(shutil.rmtree, scratch, True)
        with mock.patch("shutil.which", lambda name, *a, **k: None if name == "bwrap" else real_which(name, *a, **k)):
            with Sandbox([], scratch / "s") as sandbox:
                self.assertEqual(sandbox.kind, "user" if ROOT else "none")
                expected = ("unprivileged user 'caustic-grader" if ROOT else "limits only (not root, no bubblewrap)")
                self.assertIn(expected, sandbox.isolation)
                if ROOT:
                    self.assertIn("bwrap is not installed", sandbox.isolation)

    def result(self, **fields):
        base = dict(returncode=0, signal_name=None, limits_hit=[], stdout="", stderr="", output_truncated=False,
                    wall_seconds=0, cpu_seconds=0, isolation="test")
        return RunResult(**{**base, **fields})

    def nested_folders(self, depth: int, name: str) -> tuple[Path, int]:
        """A folder holding `depth` nested folders called `name`, made through descriptors (the
        path may pass PATH_MAX), removed after the test; returns it and the deepest one, open."""
        top = Path(tempfile.mkdtemp(prefix="caustic-deep-", dir=WORK))
        self.addCleanup(subprocess.run, ["rm", "-rf", "--", str(top)], check=False)
        folder = os.open(top, os.O_RDONLY | os.O_DIRECTORY)
        for _ in range(depth):
            os.mkdir(name, dir_fd=folder)
            deeper = os.open(name, os.O_RDONLY | os.O_DIRECTORY, dir_fd=folder)
            os.close(folder)
            folder = deeper
        return top, folder

    def test_the_disk_limit_sees_files_deeper_than_python_recurses_and_than_path_max(self):
        # The deep-folders fixture nests 1,200 folders; os.fwalk, which the check once used,
        # ended that grading with RecursionError. Here 1,200 folders of 200-letter names
        # (a 240 KB path, 60 times PATH_MAX), and 3 MiB at the bottom.
        top, bottom = self.nested_folders(1200, "d" * 200)
        data = os.open("bottom.bin", os.O_WRONLY | os.O_CREAT, 0o600, dir_fd=bottom)
        os.write(data, b"x" * (3 << 20))
        os.close(data)
        os.close(bottom)
        self.assertGreaterEqual(sandbox_watch.disk_usage(top), 3 << 20)
        self.assertEqual(sandbox_watch.disk_usage(top / "not-there"), 0)

    def test_a_scratch_of_1200_nested_folders_is_given_to_the_sandbox_user_but_not_a_hard_link(self):
        # give() (sandbox_users.py) once walked with os.fwalk too: RecursionError in a batch.
        if not ROOT:
            self.skipTest("only root can give a folder to another user")
        top, bottom = self.nested_folders(1200, "d")
        os.close(os.open("bottom.txt", os.O_WRONLY | os.O_CREAT, 0o600, dir_fd=bottom))
        (top / "linked.txt").write_text("a file that another name also holds")
        os.link(top / "linked.txt", top / "second-name.txt")
        uid = 54321
        sandbox_users.give(top, uid, uid)
        self.assertEqual(os.stat("bottom.txt", dir_fd=bottom).st_uid, uid)
        self.assertEqual(os.stat(bottom).st_uid, uid)
        os.close(bottom)
        self.assertEqual((top / "linked.txt").stat().st_uid, 0)

    def test_a_process_named_like_a_zombie_is_not_one(self):
        # "x) Z daemon" once hid a daemon from the user mode's kill: the state follows the last ")".
        self.assertEqual(sandbox_users._state(b"4242 (x) Z daemon) S 1 4242 4242 0"), b"S")
        self.assertEqual(sandbox_users._state(b"4243 (make) Z 1 4243"), b"Z")

    def test_reasons(self):
        self.assertEqual(self.result(returncode=None, signal_name="SIGFPE").describe(),
                         "killed by SIGFPE (arithmetic error, e.g. an integer division by zero)")
        self.assertEqual(self.result(returncode=None, signal_name="SIGKILL", limits_hit=["wall time 300 s"]).describe(),
                         "ran past its wall-time limit of 300 s and was stopped")
        self.assertEqual(self.result(returncode=1, limits_hit=["file size 512 MiB"]).describe(),
                         "wrote a file larger than its limit of 512 MiB")
        self.assertEqual(self.result(returncode=None, signal_name="SIGKILL", limits_hit=["output 1 MiB"]).describe(),
                         "printed far more than its output limit of 1 MiB and was stopped")


if __name__ == "__main__":
    WORK = project_paths.command_line_folders("work", required=False).get("work")
    outcome = unittest.main(exit=False).result
    if not outcome.wasSuccessful():
        sys.exit(1)
    sys.exit(77 if outcome.skipped and outcome.testsRun <= len(outcome.skipped) else 0)  # ctest: all skipped
