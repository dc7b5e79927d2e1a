"""Runs untrusted submission code (its build, its renders) isolated and within limits.

    with Sandbox([Mount(framework_build), Mount(scenes)], scratch=work) as sandbox:
        result = sandbox.run(["./trace", "s.ray", "-o", "out.exr"], cwd=work, limits=Limits(wall_seconds=60))
        if not result.ok:
            print(result.describe())           # "killed by SIGSEGV (segmentation fault)"
        image = read_output(work, "out.exr")   # never follow a link the submission planted

Isolation, strongest first; mode "auto" takes the first that works here (probed once):
  bubblewrap  fresh mount, pid, network, IPC and UTS namespaces (Debian's bwrap): the program
              sees read-only /usr and a few files of /etc, the given mounts (read-only unless
              writable), its scratch directory and a private /tmp; no network; its whole
              process tree dies with it. As root, it also runs as an unprivileged user.
  user        root only: an unprivileged user per live Sandbox ("caustic-grader", then
              "caustic-grader1", ... when several are alive at once, so that one submission
              cannot reach another's scratch), which owns the scratch (mode 0700); each run's
              processes are killed by its cgroup when it ends (by uid only where no cgroup
              can be made, which the isolation line says). It CANNOT prevent reading
              world-readable files (so protect() the references, the manifest, the reference
              solution, other submissions and the grader's outputs), writing world-writable
              places (/tmp, /var/tmp, /dev/shm: its files there are deleted at close()),
              network access, or seeing other processes' command lines.
  none        limits only, as the grader's own user (development without root or bwrap).

Where the grader is root and may make cgroups, every run (in either mode) has one of its
own (sandbox_cgroup.py): what it started is killed by it, never by a uid another grading may
share, and the CPU is shared by run, so a run with many busy processes slows its neighbours
no more than one run would.

Limits, for every process the program starts: RLIMIT_CPU (per process: the wall limit bounds
the tree), RLIMIT_AS, RLIMIT_FSIZE, RLIMIT_NPROC (only where it counts this sandbox alone:
inside bwrap, or as the sandbox's own user), no core files; the files under the scratch
directory together (measured every second; bwrap's /tmp is a tmpfs of file_bytes). stdout
and stderr are read as they come; the first output_bytes are kept (and the last 8 KiB of
each stream), the rest is counted, and a program that prints OUTPUT_STOP_FACTOR times that
is stopped.
Stdlib only: the grader must run on a bare Debian or Gradescope image.
"""
from __future__ import annotations

import dataclasses
import errno
import math
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time
import weakref
from dataclasses import dataclass
from pathlib import Path

from sandbox_cgroup import RunGroups
from sandbox_users import SandboxError, acquire_slot, clear_leftovers, give, kill_user, release_slot, unreachable
from sandbox_watch import OUTPUT_STOP_FACTOR, Outcome, Watch, kill_now, read_all, signal_text, size_text

__all__ = ["GraderInterrupted", "Limits", "Mount", "RunResult", "Sandbox", "SandboxError", "protect",
           "read_output", "OUTPUT_STOP_FACTOR"]


class GraderInterrupted(SandboxError):
    """A run was ended from outside twice (Sandbox.run): the grader's fault, not the submission's."""


class _NotStarted(SandboxError):
    """The supervisor never said it started the program."""
# The supervisor runs from its source text (python3 -c), so that bwrap need not see this folder.
_SUPERVISOR = (Path(__file__).resolve().parent / "sandbox_supervisor.py").read_text()


@dataclass(frozen=True)
class Limits:
    cpu_seconds: float = 120  # per process (RLIMIT_CPU); SIGXCPU, then SIGKILL a second later
    wall_seconds: float = 300  # the whole tree, enforced by the parent
    memory_bytes: int = 4 << 30  # address space (RLIMIT_AS)
    output_bytes: int = 1 << 20  # captured stdout+stderr kept (the rest is discarded, counted, and marked)
    file_bytes: int = 512 << 20  # RLIMIT_FSIZE for files the process writes
    processes: int = 256  # RLIMIT_NPROC where it works (per-uid: only meaningful for the unprivileged user)
    disk_bytes: int = 2 << 30  # all files under the scratch and writable mounts (measured every second)


@dataclass
class Mount:
    source: Path
    target: Path | None = None  # where the program sees it; None: at the same path
    writable: bool = False


@dataclass
class RunResult:
    returncode: int | None  # None when killed by a signal
    signal_name: str | None  # "SIGSEGV", ...
    limits_hit: list[str]  # e.g. ["wall time 300 s", "memory 4 GiB"]
    stdout: str
    stderr: str
    output_truncated: bool
    wall_seconds: float
    cpu_seconds: float  # user + system, of every process that was waited for
    isolation: str
    max_rss_bytes: int = 0  # the largest resident set of any one process
    exec_error: str | None = None  # the program could not be started at all
    # Ended by a signal that no limit of ours sent (a SIGKILL, to it, to a compiler it ran,
    # or to its supervisor): something outside killed it. Sandbox.run runs it again once.
    interrupted: str | None = None

    @property
    def ok(self) -> bool:
        return self.returncode == 0 and not self.limits_hit

    def describe(self, quote_program: bool = True) -> str:
        """One line a student can act on. quote_program=False: nothing the program printed
        (the type and message of an uncaught exception) is quoted, for a program that holds
        the reference's code (grading_run.py, sealed cases)."""
        if self.limits_hit:
            return "; ".join(_describe_limit(hit) for hit in self.limits_hit)
        if self.exec_error:
            return f"could not be started: {self.exec_error}"
        if self.signal_name:
            if not quote_program:
                return f"killed by {self.signal_name} ({_signal_meaning(self.signal_name)})"
            thrown = re.search(r"terminate called after throwing an instance of '([^']+)'(?:\s+what\(\):\s+(.*))?",
                               self.stderr)
            if thrown and self.signal_name == "SIGABRT":
                what = f": {thrown.group(2).strip()}" if thrown.group(2) else ""
                return f"ended by an uncaught C++ exception ({thrown.group(1)}{what})"
            return f"killed by {self.signal_name} ({_signal_meaning(self.signal_name)})"
        if self.returncode:
            return f"exited with status {self.returncode}"
        return "completed normally"


def _describe_limit(hit: str) -> str:
    kind, _, amount = hit.partition(" ")
    if hit.startswith("wall time"):
        return f"ran past its wall-time limit of {hit[len('wall time '):]} and was stopped"
    if hit.startswith("cpu time"):
        return f"used more than its CPU-time limit of {hit[len('cpu time '):]} and was stopped"
    texts = {"memory": f"ran out of memory (limit: {amount} of address space)",
             "output": f"printed far more than its output limit of {amount} and was stopped",
             "file": f"wrote a file larger than its limit of {hit[len('file size '):]}",
             "disk": f"filled more than its disk limit of {amount} (all its files together) and was stopped",
             "processes": f"tried to start more than {amount} processes"}
    return texts.get(kind, hit)


_MEANINGS = {"SIGSEGV": "segmentation fault", "SIGABRT": "aborted: abort(), a failed assert or a fatal error",
             "SIGFPE": "arithmetic error, e.g. an integer division by zero", "SIGBUS": "bus error",
             "SIGILL": "illegal instruction", "SIGKILL": "killed", "SIGTERM": "terminated",
             "SIGXCPU": "CPU time limit exceeded", "SIGXFSZ": "file size limit exceeded",
             "SIGPIPE": "wrote to a closed pipe"}


def _signal_meaning(name: str) -> str:
    if name in _MEANINGS:
        return _MEANINGS[name]
    try:
        return signal.strsignal(signal.Signals[name]) or name
    except (KeyError, ValueError):
        return name


def protect(path: Path) -> Path:
    """Make `path` (a directory or a file) reachable only by the grader's own user: mode 0700
    (0600 for a file), owned by it. Where the grader is root, a sandboxed program (another
    user) can then neither list nor read it, in every mode but "none"."""
    path = Path(path)
    if os.geteuid() == 0:
        os.chown(path, 0, 0, follow_symlinks=False)
    os.chmod(path, 0o700 if path.is_dir() else 0o600)
    return path


def read_output(scratch: Path, relative: str | os.PathLike, max_bytes: int = 1 << 30) -> bytes:
    """Read a file the program wrote under `scratch`, refusing links on the way: a program
    may leave `out.exr` as a symbolic link to a reference image, for the grader to read."""
    parts = Path(relative).parts
    if not parts or Path(relative).is_absolute() or ".." in parts:
        raise SandboxError(f"{relative}: not a plain path inside the scratch directory")
    flags = os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC
    fd = os.open(scratch, flags | os.O_DIRECTORY)
    try:
        for part in parts[:-1]:
            try:
                next_fd = os.open(part, flags | os.O_DIRECTORY, dir_fd=fd)
            except OSError as error:
                raise SandboxError(f"{relative}: {part} is not a directory of the program's own ({error.strerror})")
            os.close(fd)
            fd = next_fd
        try:
            file_fd = os.open(parts[-1], flags | os.O_NONBLOCK, dir_fd=fd)
        except OSError as error:
            if error.errno == errno.ELOOP:
                raise SandboxError(f"{relative} is a symbolic link, not a file the program wrote")
            raise
    finally:
        os.close(fd)
    with os.fdopen(file_fd, "rb") as file:
        info = os.fstat(file.fileno())
        if not stat.S_ISREG(info.st_mode) or info.st_nlink != 1:
            raise SandboxError(f"{relative} is not a plain file of its own (a link, a device or a pipe)")
        if info.st_size > max_bytes:
            raise SandboxError(f"{relative} is {size_text(info.st_size)}, more than {size_text(max_bytes)}")
        return file.read(max_bytes + 1)[:max_bytes]


# ---- bubblewrap --------------------------------------------------------------------------
_ETC = ("alternatives", "ld.so.cache", "ld.so.conf", "ld.so.conf.d", "passwd", "group", "nsswitch.conf",
        "localtime", "python3")


def _system_binds(temporary_bytes: int, root_made: bool = False) -> list[str]:
    """Read-only system directories that g++, cmake, ninja and python3 need; nothing of /etc
    beyond the files those read (no secrets, no machine configuration). The private /tmp,
    /var/tmp and /dev/shm are memory: each gets a size (bwrap's --size)."""
    args = []
    for top in ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"):
        if os.path.islink(top):
            args += ["--symlink", os.readlink(top), top]
        elif os.path.isdir(top):
            args += ["--ro-bind", top, top]
    # /etc itself made 0755 first where bwrap is started by root (`root_made`), which would
    # create it 0700 (_mount_point_parents).
    args += ["--perms", "0755", "--dir", "/etc"] if root_made and _bwrap_has("--perms") else []
    names = list(_ETC) + sorted(p.name for p in Path("/etc").glob("python3.*"))
    for name in names:
        args += ["--ro-bind-try", f"/etc/{name}", f"/etc/{name}"]
    args += ["--proc", "/proc", "--dev", "/dev"]
    for place in ("/tmp", "/var/tmp", "/dev/shm"):
        args += (["--size", str(temporary_bytes)] if _bwrap_sizes() else []) + ["--tmpfs", place]
    return args


_help_text: list[str] = []


def _bwrap_has(option: str) -> bool:
    """Whether this bwrap has `option` (--size: 0.8 has it; --perms: 0.5; an older one would
    fail the probe with it)."""
    if not _help_text:
        _help_text.append(subprocess.run(["bwrap", "--help"], capture_output=True, text=True).stdout)
    return option in _help_text[0]


def _bwrap_sizes() -> bool:
    return _bwrap_has("--size")


def _mount_point_parents(targets: list[Path], system: list[str]) -> list[str]:
    """The folders above the bind targets that bwrap would create in its new root: every one
    not inside a system folder or another target, parents first. bwrap started by root (the
    "root" variant, no user namespace) creates them mode 0700, owned by root, so the
    unprivileged user could not pass through them to its scratch (seen with bwrap 0.11 in a
    Debian 13 chroot); made with --dir and --perms 0755 first, they can be passed."""
    covered = [Path(p) for p in system] + targets
    parents = {parent for target in targets for parent in target.parents
               if parent != Path("/") and not any(parent == c or c in parent.parents for c in covered)}
    return sorted(map(str, parents), key=lambda p: (len(Path(p).parts), p))


_probe_cache: dict[tuple, str | None] = {}
_probe_lock = threading.Lock()


def _supervised(command: list[str], gate_fd: int = -1) -> list[str]:
    # It may be root: its children only; with a run group (gate_fd), the grader kills the rest.
    scope = "group" if gate_fd >= 0 else "children"
    return [_python(), "-I", "-S", "-c", _SUPERVISOR, "-1", str(gate_fd), "", scope] + command


def _python() -> str:
    """The system's python3 (a virtual environment's is not inside bwrap's view)."""
    return "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable


class Sandbox:
    """One submission's sandbox. Its runs share one unprivileged user (where the grader is
    root), so a build's outputs are readable by the runs that follow; run() may be called
    from several threads at once. close() (or `with`) frees the user for another Sandbox."""

    def __init__(self, mounts: list[Mount], scratch: Path, mode: str = "auto", hide: list[Path] = ()):
        if mode not in ("auto", "bubblewrap", "user", "none"):
            raise ValueError(f"mode must be auto, bubblewrap, user or none, not {mode!r}")
        self.mounts = [dataclasses.replace(m, source=Path(m.source).absolute()) for m in mounts]
        self.scratch = Path(scratch).absolute()
        self.hide = [Path(p).absolute() for p in hide]  # paths inside mounts bwrap covers with nothing
        self.mode = mode
        self._lock = threading.Lock()
        self._active = 0
        self._kind = None  # "bubblewrap" | "user" | "none", decided on first use
        self._variant = None  # bubblewrap as "user" (the sandbox's user makes the namespaces) or "root" + setpriv
        self._slot = None
        self._groups = None  # RunGroups where each run gets a cgroup of its own (sandbox_cgroup.py)
        self._why_no_bwrap = ""
        self._finalizer = None

    # -- setup -----------------------------------------------------------------------------
    def _setup(self) -> None:
        with self._lock:
            if self._kind:
                return
            root = os.geteuid() == 0
            if self.mode == "user" and not root:
                raise SandboxError("mode 'user' needs the grader to run as root (it switches to an unprivileged user)")
            if root and self.mode != "none" and not self._slot:  # kept if the setup below fails
                self._slot = acquire_slot()
                self._finalizer = weakref.finalize(self, release_slot, self._slot)
            self.scratch.mkdir(parents=True, exist_ok=True)
            self._prepare_scratch()
            if root and self.mode != "none" and RunGroups.shared().usable():
                self._groups = RunGroups.shared()
            if self.mode in ("auto", "bubblewrap"):
                for variant in (("user", "root") if root else ("user",)):
                    problem = self._probe(variant)
                    if problem is None:
                        self._kind, self._variant = "bubblewrap", variant  # its pid namespace holds its processes
                        return
                    self._why_no_bwrap = self._why_no_bwrap or problem
                if self.mode == "bubblewrap":
                    raise SandboxError(f"bubblewrap does not work here: {self._why_no_bwrap}")
            self._kind = "user" if (root and self.mode != "none") else "none"
            self._why_no_bwrap = self._why_no_bwrap or f"mode {self.mode}"
            moved = [str(m.source) for m in self.mounts if m.target and Path(m.target) != m.source]
            if moved:
                raise SandboxError(f"mounts at another path need bubblewrap ({self.isolation}): {', '.join(moved)}")
            if self._kind == "user":
                # Its runs' cgroups find what they started; without them, nothing but the uid does.
                self._slot.kill_by_uid = self._groups is None
                self._slot.user_mode = True
                clear_leftovers(self._slot)
                for path in self.hide:  # what bwrap would cover, the user must not reach
                    protect(path)

    def _probe(self, variant: str) -> str | None:
        if not shutil.which("bwrap"):
            return "bwrap is not installed (Debian package bubblewrap)"
        key = (variant, self._slot.uid if self._slot else os.geteuid())
        with _probe_lock:
            if key not in _probe_cache:
                read_fd, write_fd = os.pipe()
                command = _supervised(self._bwrap_command(variant, ["true"], self.scratch, "", write_fd, probe=True))
                try:
                    done = subprocess.run(command, capture_output=True, timeout=30, pass_fds=(write_fd,),
                                          env={"PATH": "/usr/bin:/bin"}, cwd="/", **self._popen_user(variant))
                except subprocess.TimeoutExpired:
                    done = None
                finally:
                    os.close(write_fd)
                report = read_all(read_fd)  # closes it
                if done is None:
                    _probe_cache[key] = "bwrap did not finish within 30 s"
                else:
                    _probe_cache[key] = None if "exit 0" in report else (
                        done.stderr.decode(errors="replace").strip().splitlines() or [f"status {done.returncode}"])[-1]
            return _probe_cache[key]

    def _prepare_scratch(self) -> None:
        if not self._slot:
            return
        uid, gid = self._slot.uid, self._slot.gid
        for path, writable in [(self.scratch, True)] + [(m.source, m.writable) for m in self.mounts]:
            if not path.exists():
                raise SandboxError(f"{path} does not exist (a mount of the sandbox)")
            if writable:
                give(path, uid, gid)
            problem = unreachable(path, uid, gid, write=writable)
            if problem:
                raise SandboxError(f"the sandbox's user {self._slot.name} cannot reach {path}: {problem} "
                                   "(put it where that user may pass, as the grader does: its scratch in a "
                                   "temporary folder, mode 0711, and a copy of what a build reads, staging.py)")

    @property
    def isolation(self) -> str:
        self._setup()
        groups = f", {self._groups.describe()}" if self._groups else ""
        if self._kind == "bubblewrap":
            who = f" as unprivileged user '{self._slot.name}'" if self._slot else ""
            return f"bubblewrap (no network, read-only framework, private /tmp){who}{groups} + limits"
        if self._kind == "user":
            found = groups or ", processes found by uid (" + RunGroups.shared().describe() + ")"
            return f"unprivileged user '{self._slot.name}'{found} + limits (no bubblewrap: {self._why_no_bwrap})"
        if os.geteuid() == 0:
            return "limits only (as root: mode none, no protection of files)"
        return "limits only (not root, no bubblewrap)" if self.mode == "auto" else "limits only (mode none)"

    @property
    def kind(self) -> str:
        self._setup()
        return self._kind

    @property
    def user(self) -> tuple[str, int, int] | None:
        """(name, uid, gid) of the unprivileged user the programs run as; None: the grader's own."""
        self._setup()
        return (self._slot.name, self._slot.uid, self._slot.gid) if self._slot else None

    def close(self) -> None:
        if self._finalizer:
            self._finalizer()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- commands --------------------------------------------------------------------------
    def _popen_user(self, variant: str | None) -> dict:
        """Popen's arguments that start the sandbox as its user (bwrap "root": setpriv does it inside)."""
        if self._slot and variant != "root":
            return {"user": self._slot.uid, "group": self._slot.gid, "extra_groups": []}
        return {}

    def _bwrap_command(self, variant, argv, cwd, limits_arg, status_fd, probe=False,
                       temporary_bytes: int = 64 << 20) -> list[str]:
        command = ["bwrap", "--die-with-parent", "--new-session"]
        if variant == "root":  # no user namespace: root makes the others, setpriv drops to the user
            command += ["--unshare-ipc", "--unshare-pid", "--unshare-net", "--unshare-uts", "--unshare-cgroup-try",
                        "--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID"]
        else:
            command += ["--unshare-all", "--unshare-net", "--cap-drop", "ALL"]
        command += ["--hostname", "caustic-sandbox"] + _system_binds(temporary_bytes, root_made=variant == "root")
        binds = [] if probe else [(m.target or m.source, m.source, m.writable) for m in self.mounts]
        binds.append((self.scratch, self.scratch, True))
        if variant == "root" and _bwrap_has("--perms"):  # as the user (a user namespace) they are its own
            system = ["/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32", "/etc", "/proc", "/dev"]
            for parent in _mount_point_parents([Path(b[0]) for b in binds], system):
                command += ["--perms", "0755", "--dir", parent]
        for target, source, writable in sorted(binds, key=lambda b: len(Path(b[0]).parts)):  # parents first
            command += ["--bind" if writable else "--ro-bind", str(source), str(target)]
        for path in ([] if probe else self.hide):
            command += ["--tmpfs", str(path), "--remount-ro", str(path)] if path.is_dir() else \
                       ["--ro-bind", "/dev/null", str(path)]
        command += ["--remount-ro", "/", "--chdir", str(cwd), "--"]  # the root's tmpfs: no writing there
        if variant == "root" and self._slot:
            command += ["setpriv", f"--reuid={self._slot.uid}", f"--regid={self._slot.gid}", "--clear-groups",
                        "--inh-caps=-all", "--bounding-set=-all", "--no-new-privs", "--"]
        # Inside bwrap's pid namespace, as the sandbox's user: it may kill all it can reach.
        return command + [_python(), "-I", "-S", "-c", _SUPERVISOR, str(status_fd), "-1", limits_arg, "user"] + list(argv)

    def _limits_arg(self, limits: Limits) -> str:
        import resource
        cpu = max(1, math.ceil(limits.cpu_seconds))
        items = [(resource.RLIMIT_CPU, cpu, cpu + 1), (resource.RLIMIT_AS, limits.memory_bytes, limits.memory_bytes),
                 (resource.RLIMIT_FSIZE, limits.file_bytes, limits.file_bytes), (resource.RLIMIT_CORE, 0, 0)]
        if self._counts_processes():
            items.append((resource.RLIMIT_NPROC, limits.processes, limits.processes))
        return ",".join(f"{which}:{soft}:{hard}" for which, soft, hard in items)

    def _counts_processes(self) -> bool:
        # RLIMIT_NPROC counts every process of the real user (in its user namespace): only
        # the sandbox's own user, or bwrap's fresh namespace, makes it a limit on this sandbox.
        return self._kind == "bubblewrap" or self._slot is not None

    def _environment(self, extra: dict | None) -> dict:
        temporary = "/tmp" if self._kind == "bubblewrap" else str(self.scratch / ".sandbox-tmp")
        if self._kind != "bubblewrap":
            os.makedirs(temporary, exist_ok=True)
            if self._slot:
                os.chown(temporary, self._slot.uid, self._slot.gid, follow_symlinks=False)
        env = {"PATH": "/usr/local/bin:/usr/bin:/bin", "HOME": str(self.scratch), "TMPDIR": temporary,
               "LANG": "C.UTF-8", "LC_ALL": "C.UTF-8"}
        env.update(extra or {})
        return env

    # -- running ---------------------------------------------------------------------------
    def run(self, argv: list[str], cwd: Path, limits: Limits = Limits(), env: dict | None = None,
            stdin=None) -> RunResult:
        """Run `argv` in `cwd` (the scratch directory or a mount). `env` is added to a minimal
        environment (PATH, HOME=scratch, TMPDIR, LANG), never the grader's own. `stdin`: None
        (empty) or bytes.

        A run that did not start, or that something outside the sandbox killed (a SIGKILL no
        limit of ours sent: an operator, the machine's OOM killer, another grading that kills
        by uid), is run once more; if that happens again, GraderInterrupted: the grading must
        stop and say so, never score the submission for it (grading_run.py). A program that
        SIGKILLs itself looks the same, and only stops its own grading."""
        self._setup()
        with self._lock:
            self._active += 1
        try:
            self._prepare_scratch()
            why = ""
            for attempt in (1, 2):
                try:
                    result = self._run(list(map(str, argv)), Path(cwd).absolute(), limits, env, stdin)
                except _NotStarted as error:
                    why = str(error)
                    continue
                if result.interrupted is None:
                    return result
                why = result.interrupted
            raise GraderInterrupted(f"{Path(str(argv[0])).name} was ended from outside the sandbox twice: {why}")
        finally:
            with self._lock:
                self._active -= 1
                last = self._active == 0
            if last and self._slot and self._slot.kill_by_uid:
                kill_user(self._slot.uid)  # whatever escaped its supervisor (user mode)

    def _run(self, argv, cwd, limits, env, stdin) -> RunResult:
        group = self._groups.new() if self._groups else None
        try:
            return self._run_in(group, argv, cwd, limits, env, stdin)
        finally:
            if group:
                group.kill_and_remove()  # what the run started, and nothing else

    def _run_in(self, group, argv, cwd, limits, env, stdin) -> RunResult:
        status_read, status_write = os.pipe()
        gate_read, gate_write = os.pipe() if group else (-1, -1)
        limits_arg = self._limits_arg(limits)
        if self._kind == "bubblewrap":
            command = _supervised(self._bwrap_command(self._variant, argv, cwd, limits_arg, status_write,
                                                      temporary_bytes=limits.file_bytes), gate_read)
            popen_cwd = "/"
        else:
            # With a run group the grader kills the rest; without, the user mode's dedicated user
            # may kill all it can reach, and the limits-only mode (the grader's own user) its children.
            scope = "group" if group else "user" if self._kind == "user" and self._slot else "children"
            command = [_python(), "-I", "-S", "-c", _SUPERVISOR, str(status_write), str(gate_read), limits_arg,
                       scope] + argv
            popen_cwd = cwd
        owned_stdin = None
        if isinstance(stdin, (bytes, str)):  # a file, not a pipe: no writer thread, no deadlock
            data = stdin.encode() if isinstance(stdin, str) else stdin
            owned_stdin = stdin = tempfile.TemporaryFile()
            stdin.write(data)
            stdin.seek(0)
        extra = {"umask": 0o077} if self._kind == "user" else {}
        start = time.monotonic()
        try:
            process = subprocess.Popen(command, stdin=stdin if stdin is not None else subprocess.DEVNULL,
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                       pass_fds=(status_write,) + ((gate_read,) if group else ()),
                                       cwd=popen_cwd, env=self._environment(env), start_new_session=True,
                                       **self._popen_user(self._variant), **extra)
        finally:
            for fd in (status_write, gate_read):
                if fd >= 0:
                    os.close(fd)
            if owned_stdin:
                owned_stdin.close()
        if group:
            try:
                group.add(process.pid)  # it waits at the gate: nothing of the program has run yet
                os.write(gate_write, b"g")
            except OSError as error:
                kill_now(process)
                process.wait()
                os.close(status_read)
                raise SandboxError(f"cannot start the run in its cgroup {group.path}: {error}")
            finally:
                os.close(gate_write)
        try:
            writable = [self.scratch] + [m.source for m in self.mounts if m.writable]
            outcome = Watch(process, limits, writable, on_exit=group.kill if group else None).watch(start)
        except BaseException:
            kill_now(process)
            raise
        finally:
            report = read_all(status_read)
        if group:
            outcome.cpu = max(outcome.cpu, group.cpu_seconds())  # orphans' time too, waited for or not
        return self._result(outcome, report, limits)

    def _result(self, outcome: Outcome, report: str, limits: Limits) -> RunResult:
        lines = report.splitlines()
        exec_error = next((line[len("exec-error "):] for line in lines if line.startswith("exec-error ")), None)
        ended = next((int(line.split()[1]) for line in lines if line.startswith("exit ")), None)
        for line in lines:
            if line.startswith("usage "):
                outcome.cpu = max(outcome.cpu, float(line.split()[1]))
                outcome.max_rss = max(outcome.max_rss, int(line.split()[2]) * 1024)
        if not any(line.startswith(("started", "exec-error")) for line in lines) and not outcome.stopped_by:
            raise _NotStarted(f"the sandbox did not start ({self.isolation}): "
                               f"{outcome.stderr.strip()[-2000:] or f'status {outcome.status}'}")
        supervisor_vanished = ended is None and not outcome.stopped_by
        if ended is None:  # the supervisor itself was killed (by us on a limit, by the program, from outside)
            ended = -signal.SIGKILL
        returncode, signal_name = (ended, None) if ended >= 0 else (None, signal_text(-ended))
        if exec_error:
            returncode = 127
        hits = list(outcome.stopped_by)
        failed = returncode != 0
        text = outcome.stdout + outcome.stderr
        if failed and not any(h.startswith("wall") for h in hits):
            cpu = max(1, math.ceil(limits.cpu_seconds))
            if signal_name == "SIGXCPU" or (signal_name == "SIGKILL" and outcome.cpu >= cpu) or \
                    "CPU time limit exceeded" in text:
                hits.append(f"cpu time {limits.cpu_seconds:g} s")
            if re.search(r"bad_alloc|MemoryError|Cannot allocate memory|out of memory|memory exhausted", text):
                hits.append(f"memory {size_text(limits.memory_bytes)}")
            if signal_name == "SIGXFSZ" or "File size limit exceeded" in text or "File too large" in text:
                hits.append(f"file size {size_text(limits.file_bytes)}")
        if failed and self._counts_processes() and re.search(r"(fork|clone|spawn|thread).*Resource temporarily unavailable",
                                                      text, re.I):
            hits.append(f"processes {limits.processes}")
        interrupted = None
        if not hits:
            if supervisor_vanished:
                interrupted = "its supervisor was killed"
            elif signal_name == "SIGKILL":
                interrupted = "it was killed by SIGKILL"
            elif "Killed signal terminated program" in text:  # g++ when its cc1plus got a SIGKILL
                interrupted = "the compiler was killed by SIGKILL"
        return RunResult(returncode=returncode, signal_name=signal_name, limits_hit=hits, stdout=outcome.stdout,
                         stderr=outcome.stderr, output_truncated=outcome.truncated, wall_seconds=outcome.wall,
                         cpu_seconds=outcome.cpu, isolation=self.isolation, max_rss_bytes=outcome.max_rss,
                         exec_error=exec_error, interrupted=interrupted)
