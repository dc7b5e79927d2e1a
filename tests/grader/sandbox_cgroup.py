"""A control group per sandboxed run: what the run started is found, and killed, by it alone.

    group = RunGroups.shared().new()      # None where no cgroup can be made here (and why: .why_not)
    ...start the supervisor, then group.add(pid) before it forks the program...
    group.kill_and_remove()               # every process the run started, and only those

A uid is not a grading's own: a chroot's or a container's grader may give its sandbox the
same uid, and killing "every process of the sandbox's user" once ended a neighbour's builds.
A cgroup is: a process cannot leave it without write access to a cgroup file owned by root,
its children are born in it, and cgroup.kill (Linux 5.14) kills all of them at once, which a
fork bomb cannot outrun. Each run's group lives below the grader's own cgroup (so an
operator's limits on the grader still hold for what it runs), in a folder of this grader
process, caustic-sandbox-PID; the folders of a grader that died are emptied and removed by
the next one.

The groups also share the CPU fairly between runs, where the kernel lets them: a run with 60
busy children gets one run's share, not 60 (it once cost a neighbour's grading points). That
needs the cpu controller: in cgroup v2 where the grader's cgroup offers it to its children,
else in a cgroup v1 cpu hierarchy (a hybrid machine), where each run gets a group of its own
too. Without it (a container whose cgroups are read-only, no root) there are no groups: the
sandbox says so, and falls back to its pid namespace (bubblewrap) or the uid (user mode).
Stdlib only.
"""
from __future__ import annotations

import atexit
import itertools
import os
import re
import signal
import threading
import time
from pathlib import Path

_PREFIX = "caustic-sandbox-"


def _mounts() -> list[tuple[str, str, str, str]]:
    """(mount point, root inside the hierarchy, filesystem type, super options) of each mount."""
    found = []
    try:
        lines = Path("/proc/self/mountinfo").read_text().splitlines()
    except OSError:
        return found
    for line in lines:
        left, _, right = line.partition(" - ")
        fields, tail = left.split(), right.split()
        if len(fields) >= 5 and len(tail) >= 3:
            unescape = lambda text: re.sub(r"\\(\d{3})", lambda m: chr(int(m.group(1), 8)), text)  # noqa: E731
            found.append((unescape(fields[4]), unescape(fields[3]), tail[0], tail[2]))
    return found


def _own_cgroups() -> dict[str, str]:
    """This process's cgroup per hierarchy: {"": v2 path, "cpu,cpuacct": v1 path, ...}."""
    found = {}
    try:
        for line in Path("/proc/self/cgroup").read_text().splitlines():
            _, controllers, path = line.split(":", 2)
            found[controllers] = path
    except (OSError, ValueError):
        pass
    return found


def _below(mount: str, root: str, path: str) -> Path | None:
    """Where the cgroup `path` is under a mount of the hierarchy's `root`, if it is."""
    if root != "/" and not (path == root or path.startswith(root.rstrip("/") + "/")):
        return None
    relative = path[len(root):] if root != "/" else path
    return Path(mount) / relative.lstrip("/")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _write(path: Path, text: str) -> None:
    with open(path, "w") as file:
        file.write(text)


class RunGroup:
    """One run's cgroup (v2), and its cpu group where the CPU is shared in v1."""

    def __init__(self, path: Path, cpu_path: Path | None):
        self.path, self.cpu_path = path, cpu_path

    def add(self, pid: int) -> None:
        """Move `pid` in; its children from now on are born inside. Before it forks anything."""
        _write(self.path / "cgroup.procs", str(pid))
        if self.cpu_path:
            _write(self.cpu_path / "cgroup.procs", str(pid))

    def pids(self) -> list[int]:
        try:
            return [int(x) for x in (self.path / "cgroup.procs").read_text().split()]
        except (OSError, ValueError):
            return []

    def cpu_seconds(self) -> float:
        """CPU time of everything that ran in the group, waited for or not."""
        try:
            for line in (self.path / "cpu.stat").read_text().splitlines():
                if line.startswith("usage_usec "):
                    return int(line.split()[1]) / 1e6
        except (OSError, ValueError):
            pass
        return 0.0

    def populated(self) -> bool:
        try:
            return "populated 1" in (self.path / "cgroup.events").read_text()
        except OSError:
            return bool(self.pids())

    def kill(self, timeout: float = 30.0) -> None:
        """SIGKILL everything in the group, and wait until it is empty."""
        end = time.monotonic() + timeout
        while self.populated():
            if (self.path / "cgroup.kill").exists():
                _write(self.path / "cgroup.kill", "1")
            else:  # before Linux 5.14: frozen, no process can fork while it is killed
                _write(self.path / "cgroup.freeze", "1")
                for pid in self.pids():
                    try:
                        os.kill(pid, signal.SIGKILL)
                    except OSError:
                        pass
                _write(self.path / "cgroup.freeze", "0")
            if time.monotonic() > end:
                raise OSError(f"{self.path}: processes left after {timeout:g} s of SIGKILL")
            time.sleep(0.005)

    def kill_and_remove(self) -> None:
        self.kill()
        for path in (self.path, self.cpu_path):
            if path:
                for _ in range(200):  # a killed process leaves the group a moment after it is reaped
                    try:
                        path.rmdir()
                        break
                    except FileNotFoundError:
                        break
                    except OSError:
                        time.sleep(0.005)


class RunGroups:
    """This grader process's folder of run groups, made on first use."""
    _shared: RunGroups | None = None
    _shared_lock = threading.Lock()

    def __init__(self):
        self._lock = threading.Lock()
        self._counter = itertools.count()
        self.folder: Path | None = None
        self.cpu_folder: Path | None = None
        self.cpu_shared = ""  # how the CPU is shared between runs ("" : it is not)
        self.why_not = ""
        self._made = False
        self._pid = os.getpid()  # a forked child makes folders of its own

    @classmethod
    def shared(cls) -> RunGroups:
        with cls._shared_lock:
            if cls._shared is None or cls._shared._pid != os.getpid():
                cls._shared = cls()
            return cls._shared

    def new(self) -> RunGroup | None:
        """A fresh, empty group for one run; None where groups cannot be made (see why_not)."""
        with self._lock:
            if not self._made:
                self._made = True
                self._make_folders()
            if self.folder is None:
                return None
            name = f"run-{next(self._counter)}"
            try:
                (self.folder / name).mkdir()
            except OSError as error:
                self.why_not = f"cannot make a cgroup in {self.folder}: {error.strerror}"
                return None
            cpu = None
            if self.cpu_folder:
                try:
                    (self.cpu_folder / name).mkdir()
                    cpu = self.cpu_folder / name
                except OSError:
                    cpu = None
            return RunGroup(self.folder / name, cpu)

    def usable(self) -> bool:
        """Whether a process can be moved into a run group here (tried once per grader process)."""
        with self._lock:
            tried = getattr(self, "_usable", None)
        if tried is not None:
            return tried
        group, works = self.new(), False
        if group is not None:
            import subprocess
            import sys
            waiting = subprocess.Popen([sys.executable, "-I", "-S", "-c", "import sys; sys.stdin.read()"],
                                       stdin=subprocess.PIPE, cwd="/")
            try:
                group.add(waiting.pid)
                works = group.pids() == [waiting.pid]
                if not works:
                    self.why_not = f"a process moved into {group.path} was not listed there"
            except OSError as error:
                self.why_not = f"cannot move a process into {group.path}: {error.strerror}"
            finally:
                waiting.stdin.close()
                waiting.wait()
                group.kill_and_remove()
            if not works:
                self.remove()
                self.folder, self.cpu_folder, self.cpu_shared = None, None, ""
        with self._lock:
            self._usable = works
        return works

    def describe(self) -> str:
        if self.folder is None:
            return f"no cgroup per run ({self.why_not})"
        shared = f", CPU shared equally between runs ({self.cpu_shared})" if self.cpu_shared else \
            ", CPU not shared by group (no cpu controller here)"
        return f"a cgroup per run{shared}"

    # -- setup -------------------------------------------------------------------------------
    def _make_folders(self) -> None:
        if os.geteuid() != 0:
            self.why_not = "the grader is not root"
            return
        mounts, own = _mounts(), _own_cgroups()
        unified = next(((m, r) for m, r, kind, _ in mounts if kind == "cgroup2"), None)
        if unified is None or "" not in own:
            self.why_not = "no cgroup v2 hierarchy is mounted"
            return
        parent = _below(unified[0], unified[1], own[""])
        if parent is None or not (parent / "cgroup.procs").exists():
            self.why_not = f"this process's cgroup {own['']} is not under the mount {unified[0]}"
            return
        _remove_stale(parent)
        folder = parent / f"{_PREFIX}{os.getpid()}"
        try:
            folder.mkdir(exist_ok=True)
        except OSError as error:
            self.why_not = f"cannot make a cgroup in {parent}: {error.strerror}"
            return
        self.folder = folder
        # cgroup v2's cpu controller, where our parent hands it down (its processes are elsewhere).
        try:
            if "cpu" in (folder / "cgroup.controllers").read_text().split():
                _write(folder / "cgroup.subtree_control", "+cpu")
                self.cpu_shared = "cgroup v2 cpu.weight"
                return
        except OSError:
            pass
        # A hybrid machine: the cpu controller is in a v1 hierarchy of its own.
        for mount, root, kind, options in mounts:
            if kind != "cgroup" or "cpu" not in options.split(","):
                continue
            key = next((k for k in own if "cpu" in k.split(",")), None)
            place = _below(mount, root, own[key]) if key else None
            if place is None:
                continue
            _remove_stale(place)
            try:
                (place / f"{_PREFIX}{os.getpid()}").mkdir(exist_ok=True)
            except OSError:
                continue
            self.cpu_folder = place / f"{_PREFIX}{os.getpid()}"
            self.cpu_shared = "cgroup v1 cpu.shares"
            return

    def remove(self) -> None:
        """At the grader's exit: its folders, once their runs are gone."""
        for folder in (self.folder, self.cpu_folder):
            if folder and folder.is_dir():
                _remove_folder(folder)


def _remove_folder(folder: Path) -> None:
    for run in sorted(p for p in folder.iterdir() if p.is_dir()):
        try:
            RunGroup(run, None).kill_and_remove()
        except OSError:
            pass
    try:
        folder.rmdir()
    except OSError:
        pass


def _remove_stale(parent: Path) -> None:
    """The folders of graders that are no longer running: a crash left them behind."""
    try:
        entries = list(parent.iterdir())
    except OSError:
        return
    for entry in entries:
        match = re.fullmatch(re.escape(_PREFIX) + r"(\d+)", entry.name)
        if match and entry.is_dir() and not _alive(int(match.group(1))):
            _remove_folder(entry)


def _remove_at_exit() -> None:
    if RunGroups._shared is not None and RunGroups._shared._pid == os.getpid():
        RunGroups._shared.remove()


atexit.register(_remove_at_exit)
