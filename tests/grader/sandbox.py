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
              cannot reach another's scratch), which owns the scratch (mode 0700); every
              process of that user is killed when its runs end. It CANNOT prevent reading
              world-readable files (so protect() the references, the manifest, the reference
              solution, other submissions and the grader's outputs), writing world-writable
              places (/tmp, /var/tmp, /dev/shm: its files there are deleted at close()),
              network access, or seeing other processes' command lines.
  none        limits only, as the grader's own user (development without root or bwrap).

Limits, for every process the program starts: RLIMIT_CPU (per process: the wall limit bounds
the tree), RLIMIT_AS, RLIMIT_FSIZE, RLIMIT_NPROC (only where it counts this sandbox alone:
inside bwrap, or as the sandbox's own user), no core files. stdout and stderr are read as
they come; the first output_bytes are kept (and the last 8 KiB of each stream), the rest is
counted, and a program that prints OUTPUT_STOP_FACTOR times that is stopped.
Stdlib only: the grader must run on a bare Debian or Gradescope image.
"""
from __future__ import annotations

import dataclasses
import errno
import fcntl
import grp
import math
import os
import pwd
import re
import selectors
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time
import weakref
from dataclasses import dataclass, field
from pathlib import Path

OUTPUT_STOP_FACTOR = 8  # a program that prints 8x the kept output is stopped
_TAIL_BYTES = 8 << 10  # the end of each stream is kept too: it holds the crash message
_USER_NAME = "caustic-grader"
_LOCK_DIRS = (Path("/run/caustic-sandbox"), Path("/var/lib/caustic-sandbox"))
_MARK = "[caustic sandbox]"


class SandboxError(RuntimeError):
    """The sandbox itself could not be set up: a fault of the grader's machine, not the submission."""


@dataclass(frozen=True)
class Limits:
    cpu_seconds: float = 120  # per process (RLIMIT_CPU); SIGXCPU, then SIGKILL a second later
    wall_seconds: float = 300  # the whole tree, enforced by the parent
    memory_bytes: int = 4 << 30  # address space (RLIMIT_AS)
    output_bytes: int = 1 << 20  # captured stdout+stderr kept (the rest is discarded, counted, and marked)
    file_bytes: int = 512 << 20  # RLIMIT_FSIZE for files the process writes
    processes: int = 256  # RLIMIT_NPROC where it works (per-uid: only meaningful for the unprivileged user)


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

    @property
    def ok(self) -> bool:
        return self.returncode == 0 and not self.limits_hit

    def describe(self) -> str:
        """One line a student can act on."""
        if self.limits_hit:
            return "; ".join(_describe_limit(hit) for hit in self.limits_hit)
        if self.exec_error:
            return f"could not be started: {self.exec_error}"
        if self.signal_name:
            thrown = re.search(r"terminate called after throwing an instance of '([^']+)'(?:\s+what\(\):\s+(.*))?",
                               self.stderr)
            if thrown and self.signal_name == "SIGABRT":
                what = f": {thrown.group(2).strip()}" if thrown.group(2) else ""
                return f"ended by an uncaught C++ exception ({thrown.group(1)}{what})"
            return f"killed by {self.signal_name} ({_signal_meaning(self.signal_name)})"
        if self.returncode:
            return f"exited with status {self.returncode}"
        return "completed normally"


def _size(count: int) -> str:
    for unit, shift in (("GiB", 30), ("MiB", 20), ("KiB", 10)):
        if count >= 1 << shift:
            return f"{count / (1 << shift):g} {unit}"
    return f"{count} bytes"


def _describe_limit(hit: str) -> str:
    kind, _, amount = hit.partition(" ")
    if hit.startswith("wall time"):
        return f"ran past its wall-time limit of {hit[len('wall time '):]} and was stopped"
    if hit.startswith("cpu time"):
        return f"used more than its CPU-time limit of {hit[len('cpu time '):]} and was stopped"
    texts = {"memory": f"ran out of memory (limit: {amount} of address space)",
             "output": f"printed far more than its output limit of {amount} and was stopped",
             "file": f"wrote a file larger than its limit of {hit[len('file size '):]}",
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


# ---- The supervisor: the first process inside the sandbox --------------------------------
# It forks the program with the limits set, reports how the program ended through a pipe
# (bwrap's own exit status cannot tell "killed by signal 11" from "exit 139"), and, being a
# child subreaper, inherits every orphan the program leaves and kills it before it exits.
# Around bwrap a second one (no pipe, no limits) reaps what bwrap leaves: its namespace's
# init outlives the bwrap process we wait for, and the machine's init may never reap it.
_SUPERVISOR = r"""
import os, signal, sys, time
status_fd, limits, argv = int(sys.argv[1]), sys.argv[2], sys.argv[3:]
if status_fd >= 0: os.set_inheritable(status_fd, False)
def say(text):
    try:
        if status_fd >= 0: os.write(status_fd, (text + "\n").encode())
    except OSError: pass
try:
    import ctypes
    prctl = ctypes.CDLL(None, use_errno=True).prctl
    prctl(36, 1, 0, 0, 0)                       # PR_SET_CHILD_SUBREAPER
    prctl(1, int(signal.SIGTERM), 0, 0, 0)      # PR_SET_PDEATHSIG: the grader died
except Exception:
    prctl = None
pid = os.fork()
if pid == 0:
    try:
        import resource
        for item in filter(None, limits.split(",")):
            which, soft, hard = (int(x) for x in item.split(":"))
            old = resource.getrlimit(which)[1]
            if old != resource.RLIM_INFINITY:
                soft, hard = min(soft, old), min(hard, old)
            resource.setrlimit(which, (soft, hard))
        for s in (signal.SIGPIPE, signal.SIGXFSZ, signal.SIGXCPU, signal.SIGTERM, signal.SIGINT):
            signal.signal(s, signal.SIG_DFL)        # Python ignores some; exec keeps ignored ones
        if prctl: prctl(1, int(signal.SIGKILL), 0, 0, 0)
        os.execvp(argv[0], argv)
    except BaseException as error:
        say("exec-error " + str(getattr(error, "strerror", None) or error))
        os._exit(127)
say("started %d" % pid)
def stop(signum, frame):
    try: os.kill(pid, signal.SIGKILL)
    except OSError: pass
signal.signal(signal.SIGTERM, stop)
while True:
    try: done, status = os.waitpid(-1, 0)
    except ChildProcessError: break
    if done == pid:
        say("exit %d" % os.waitstatus_to_exitcode(status))
        break
def children():
    found = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                with open("/proc/%s/stat" % name, "rb") as f: text = f.read()
            except OSError: continue
            if int(text[text.rindex(b")") + 2:].split()[1]) == os.getpid(): found.append(int(name))
    return found
while True:
    kids = children()
    for kid in kids:
        try: os.kill(kid, signal.SIGKILL)
        except OSError: pass
    try:
        done, _ = os.waitpid(-1, 0 if kids else os.WNOHANG)
        while done: done, _ = os.waitpid(-1, os.WNOHANG)
    except ChildProcessError: break
    if not kids: time.sleep(0.01)
import resource  # bwrap's own exit status carries no usage of the tree: report it here
usage = resource.getrusage(resource.RUSAGE_CHILDREN)
say("usage %f %d" % (usage.ru_utime + usage.ru_stime, usage.ru_maxrss))
"""


# ---- Users, slots and files (root only) --------------------------------------------------
@dataclass
class _Slot:
    name: str
    uid: int
    gid: int
    lock_fd: int


def _lock_dir() -> Path:
    for directory in _LOCK_DIRS:
        try:
            directory.mkdir(mode=0o700, exist_ok=True)
            info = directory.lstat()
        except OSError:
            continue
        if stat.S_ISDIR(info.st_mode) and info.st_uid == 0 and not info.st_mode & 0o022:
            return directory
    raise SandboxError(f"no root-only directory for the sandbox's locks among {', '.join(map(str, _LOCK_DIRS))}")


def _ensure_user(index: int, locks: Path) -> tuple[str, int, int]:
    """The unprivileged user of slot `index`, created if missing; a bare uid if useradd fails."""
    name = _USER_NAME if index == 0 else f"{_USER_NAME}{index}"
    lock = os.open(locks / "useradd.lock", os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
    try:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            entry = pwd.getpwnam(name)
        except KeyError:
            useradd = shutil.which("useradd") or shutil.which("useradd", path="/usr/sbin:/sbin")
            if useradd:
                subprocess.run([useradd, "--system", "--no-create-home", "--home-dir", "/nonexistent",
                                "--shell", "/usr/sbin/nologin", "--user-group", name], capture_output=True)
            try:
                entry = pwd.getpwnam(name)
            except KeyError:
                uid = 64000 + index  # as IOI's isolate does: an id no account uses
                for taken in (pwd.getpwuid, grp.getgrgid):
                    try:
                        taken(uid)
                        raise SandboxError(f"cannot create user {name}, and uid/gid {uid} is taken")
                    except KeyError:
                        pass
                return f"uid {uid}", uid, uid
        if entry.pw_uid == 0:
            raise SandboxError(f"user {name} is root")
        return name, entry.pw_uid, entry.pw_gid
    finally:
        os.close(lock)


def _acquire_slot() -> _Slot:
    locks = _lock_dir()
    for index in range(256):
        fd = os.open(locks / f"slot-{index}.lock", os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            continue
        try:
            name, uid, gid = _ensure_user(index, locks)
        except BaseException:
            os.close(fd)
            raise
        slot = _Slot(name, uid, gid, fd)
        _kill_user(uid)  # what a crashed grader left behind
        _remove_user_temporaries(uid)
        return slot
    raise SandboxError("all 256 sandbox slots are in use")


def _processes_of(uid: int) -> list[int]:
    found = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                if os.stat(f"/proc/{name}").st_uid == uid and b") Z " not in Path(f"/proc/{name}/stat").read_bytes():
                    found.append(int(name))  # a zombie is dead already, waiting for its parent
            except OSError:
                pass
    return found


def _kill_user(uid: int) -> None:
    """SIGKILL every process of `uid` (pidfds, so a recycled pid is never hit)."""
    for _ in range(200):
        pids = _processes_of(uid)
        if not pids:
            return
        for pid in pids:
            try:
                pidfd = os.pidfd_open(pid)
            except OSError:
                continue
            try:
                if os.stat(f"/proc/{pid}").st_uid == uid:
                    signal.pidfd_send_signal(pidfd, signal.SIGKILL)
            except OSError:
                pass
            finally:
                os.close(pidfd)
        time.sleep(0.005)


def _remove_user_temporaries(uid: int) -> None:
    for directory in ("/tmp", "/var/tmp", "/dev/shm"):
        try:
            entries = list(os.scandir(directory))
        except OSError:
            continue
        for entry in entries:
            try:
                if entry.stat(follow_symlinks=False).st_uid != uid:
                    continue
                if entry.is_dir(follow_symlinks=False):
                    shutil.rmtree(entry.path, ignore_errors=True)  # fd-based: follows no link
                else:
                    os.unlink(entry.path)
            except OSError:
                pass


def _give(path: Path, uid: int, gid: int) -> None:
    """chown -R without following links, skipping hard links (they may name a file not ours)."""
    os.chown(path, uid, gid, follow_symlinks=False)
    os.chmod(path, 0o700)
    for _, dirs, files, dir_fd in os.fwalk(path, follow_symlinks=False):
        for name in dirs + files:
            try:
                info = os.stat(name, dir_fd=dir_fd, follow_symlinks=False)
                if info.st_uid == uid or (not stat.S_ISDIR(info.st_mode) and info.st_nlink > 1):
                    continue
                os.chown(name, uid, gid, dir_fd=dir_fd, follow_symlinks=False)
            except OSError:
                pass


def _unreachable(path: Path, uid: int, gid: int, write: bool = False) -> str | None:
    """Why `uid` could not reach `path` through its parents (None: it can)."""
    def allows(info: os.stat_result, bits: int) -> bool:
        if info.st_uid == uid:
            return info.st_mode & (bits << 6) == bits << 6
        if info.st_gid == gid:
            return info.st_mode & (bits << 3) == bits << 3
        return info.st_mode & bits == bits
    path = Path(os.path.abspath(path))
    for parent in reversed(path.parents):
        info = parent.stat()
        if not allows(info, 1):
            return f"{parent} (mode {stat.S_IMODE(info.st_mode):04o}) is not searchable by uid {uid}"
    info = path.stat()
    needed = (2 if write else 4) | (1 if stat.S_ISDIR(info.st_mode) else 0)
    if info.st_uid != uid and not allows(info, needed):
        return f"{path} (mode {stat.S_IMODE(info.st_mode):04o}) is not {'writable' if write else 'readable'} by uid {uid}"
    return None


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
            raise SandboxError(f"{relative} is {_size(info.st_size)}, more than {_size(max_bytes)}")
        return file.read(max_bytes + 1)[:max_bytes]


# ---- bubblewrap --------------------------------------------------------------------------
_ETC = ("alternatives", "ld.so.cache", "ld.so.conf", "ld.so.conf.d", "passwd", "group", "nsswitch.conf",
        "localtime", "python3")


def _system_binds() -> list[str]:
    """Read-only system directories that g++, cmake, ninja and python3 need; nothing of /etc
    beyond the files those read (no secrets, no machine configuration)."""
    args = []
    for top in ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"):
        if os.path.islink(top):
            args += ["--symlink", os.readlink(top), top]
        elif os.path.isdir(top):
            args += ["--ro-bind", top, top]
    names = list(_ETC) + sorted(p.name for p in Path("/etc").glob("python3.*"))
    for name in names:
        args += ["--ro-bind-try", f"/etc/{name}", f"/etc/{name}"]
    return args + ["--proc", "/proc", "--dev", "/dev", "--tmpfs", "/tmp", "--tmpfs", "/var/tmp"]


_probe_cache: dict[tuple, str | None] = {}
_probe_lock = threading.Lock()


def _supervised(command: list[str]) -> list[str]:
    return [_python(), "-I", "-S", "-c", _SUPERVISOR, "-1", ""] + command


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
            if root and self.mode != "none":
                self._slot = _acquire_slot()
                self._finalizer = weakref.finalize(self, _release, self._slot)
            self.scratch.mkdir(parents=True, exist_ok=True)
            self._prepare_scratch()
            if self.mode in ("auto", "bubblewrap"):
                for variant in (("user", "root") if root else ("user",)):
                    problem = self._probe(variant)
                    if problem is None:
                        self._kind, self._variant = "bubblewrap", variant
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
                    os.close(write_fd)
                    report = os.read(read_fd, 4096).decode()
                    _probe_cache[key] = None if "exit 0" in report else (
                        done.stderr.decode(errors="replace").strip().splitlines() or [f"status {done.returncode}"])[-1]
                except subprocess.TimeoutExpired:
                    _probe_cache[key] = "bwrap did not finish within 30 s"
                finally:
                    for fd in (read_fd, write_fd):
                        try:
                            os.close(fd)
                        except OSError:
                            pass
            return _probe_cache[key]

    def _prepare_scratch(self) -> None:
        if not self._slot:
            return
        uid, gid = self._slot.uid, self._slot.gid
        for path, writable in [(self.scratch, True)] + [(m.source, m.writable) for m in self.mounts]:
            if not path.exists():
                raise SandboxError(f"{path} does not exist (a mount of the sandbox)")
            if writable:
                _give(path, uid, gid)
            problem = _unreachable(path, uid, gid, write=writable)
            if problem:
                raise SandboxError(f"the sandbox's user {self._slot.name} cannot reach {path}: {problem}")

    @property
    def isolation(self) -> str:
        self._setup()
        if self._kind == "bubblewrap":
            who = f" as unprivileged user '{self._slot.name}'" if self._slot else ""
            return f"bubblewrap (no network, read-only framework, private /tmp){who} + limits"
        if self._kind == "user":
            return f"unprivileged user '{self._slot.name}' + limits (no bubblewrap: {self._why_no_bwrap})"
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

    def _bwrap_command(self, variant, argv, cwd, limits_arg, status_fd, probe=False) -> list[str]:
        command = ["bwrap", "--die-with-parent", "--new-session"]
        if variant == "root":  # no user namespace: root makes the others, setpriv drops to the user
            command += ["--unshare-ipc", "--unshare-pid", "--unshare-net", "--unshare-uts", "--unshare-cgroup-try",
                        "--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID"]
        else:
            command += ["--unshare-all", "--unshare-net", "--cap-drop", "ALL"]
        command += ["--hostname", "caustic-sandbox"] + _system_binds()
        binds = [] if probe else [(m.target or m.source, m.source, m.writable) for m in self.mounts]
        binds.append((self.scratch, self.scratch, True))
        for target, source, writable in sorted(binds, key=lambda b: len(Path(b[0]).parts)):  # parents first
            command += ["--bind" if writable else "--ro-bind", str(source), str(target)]
        for path in ([] if probe else self.hide):
            command += ["--tmpfs", str(path), "--remount-ro", str(path)] if path.is_dir() else \
                       ["--ro-bind", "/dev/null", str(path)]
        command += ["--chdir", str(cwd), "--"]
        if variant == "root" and self._slot:
            command += ["setpriv", f"--reuid={self._slot.uid}", f"--regid={self._slot.gid}", "--clear-groups",
                        "--inh-caps=-all", "--bounding-set=-all", "--no-new-privs", "--"]
        return command + [_python(), "-I", "-S", "-c", _SUPERVISOR, str(status_fd), limits_arg] + list(argv)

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
        (empty), bytes, or an open file."""
        self._setup()
        with self._lock:
            self._active += 1
        try:
            self._prepare_scratch()
            return self._run(list(map(str, argv)), Path(cwd).absolute(), limits, env, stdin)
        finally:
            with self._lock:
                self._active -= 1
                last = self._active == 0
            if last and self._slot:
                _kill_user(self._slot.uid)  # whatever escaped its supervisor

    def _run(self, argv, cwd, limits, env, stdin) -> RunResult:
        status_read, status_write = os.pipe()
        limits_arg = self._limits_arg(limits)
        if self._kind == "bubblewrap":
            command = _supervised(self._bwrap_command(self._variant, argv, cwd, limits_arg, status_write))
            popen_cwd = "/"
        else:
            command = [_python(), "-I", "-S", "-c", _SUPERVISOR, str(status_write), limits_arg] + argv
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
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, pass_fds=(status_write,),
                                       cwd=popen_cwd, env=self._environment(env), start_new_session=True,
                                       **self._popen_user(self._variant), **extra)
        finally:
            os.close(status_write)
            if owned_stdin:
                owned_stdin.close()
        try:
            outcome = _Watch(process, limits, self._kind == "bubblewrap").watch(start)
        except BaseException:
            _kill_now(process)
            raise
        finally:
            report = _read_all(status_read)
        return self._result(outcome, report, limits)

    def _result(self, outcome: _Outcome, report: str, limits: Limits) -> RunResult:
        lines = report.splitlines()
        exec_error = next((line[len("exec-error "):] for line in lines if line.startswith("exec-error ")), None)
        ended = next((int(line.split()[1]) for line in lines if line.startswith("exit ")), None)
        for line in lines:
            if line.startswith("usage "):
                outcome.cpu = max(outcome.cpu, float(line.split()[1]))
                outcome.max_rss = max(outcome.max_rss, int(line.split()[2]) * 1024)
        if not any(line.startswith(("started", "exec-error")) for line in lines) and not outcome.stopped_by:
            raise SandboxError(f"the sandbox did not start ({self.isolation}): "
                               f"{outcome.stderr.strip()[-2000:] or f'status {outcome.status}'}")
        if ended is None:  # the supervisor itself was killed (by us on a limit, or by the program)
            ended = -signal.SIGKILL
        returncode, signal_name = (ended, None) if ended >= 0 else (None, _signal_name(-ended))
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
                hits.append(f"memory {_size(limits.memory_bytes)}")
            if signal_name == "SIGXFSZ" or "File size limit exceeded" in text or "File too large" in text:
                hits.append(f"file size {_size(limits.file_bytes)}")
        if failed and self._counts_processes() and re.search(r"(fork|clone|spawn|thread).*Resource temporarily unavailable",
                                                      text, re.I):
            hits.append(f"processes {limits.processes}")
        return RunResult(returncode=returncode, signal_name=signal_name, limits_hit=hits, stdout=outcome.stdout,
                         stderr=outcome.stderr, output_truncated=outcome.truncated, wall_seconds=outcome.wall,
                         cpu_seconds=outcome.cpu, isolation=self.isolation, max_rss_bytes=outcome.max_rss,
                         exec_error=exec_error)


def _release(slot: _Slot) -> None:
    _kill_user(slot.uid)
    _remove_user_temporaries(slot.uid)
    os.close(slot.lock_fd)


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def _read_all(fd: int) -> str:
    os.set_blocking(fd, False)
    chunks = []
    try:
        while chunk := os.read(fd, 65536):
            chunks.append(chunk)
    except BlockingIOError:
        pass
    finally:
        os.close(fd)
    return b"".join(chunks).decode(errors="replace")


def _kill_now(process: subprocess.Popen) -> None:
    for target in (lambda: os.killpg(process.pid, signal.SIGKILL), lambda: process.kill()):
        try:
            target()
        except OSError:
            pass


@dataclass
class _Outcome:
    stdout: str = ""
    stderr: str = ""
    truncated: bool = False
    stopped_by: list[str] = field(default_factory=list)
    status: int = 0
    wall: float = 0.0
    cpu: float = 0.0
    max_rss: int = 0


class _Stream:
    """The head of a stream (within the shared budget) and its last _TAIL_BYTES."""

    def __init__(self):
        self.head, self.tail, self.dropped = bytearray(), bytearray(), 0

    def add(self, data: bytes, budget: int) -> int:
        taken = data[:budget]
        self.head += taken
        self.tail += data[len(taken):]
        if len(self.tail) > _TAIL_BYTES:
            self.dropped += len(self.tail) - _TAIL_BYTES
            del self.tail[:-_TAIL_BYTES]
        return len(taken)

    def text(self, limit: int) -> str:
        gap = f"\n{_MARK} {self.dropped} bytes of output not kept (limit {_size(limit)})\n" if self.dropped else ""
        return (bytes(self.head) + gap.encode() + bytes(self.tail)).decode("utf-8", errors="replace")


class _Watch:
    """Reads a running sandbox's output, enforces wall time and output size, reaps it."""

    def __init__(self, process: subprocess.Popen, limits: Limits, bubblewrap: bool):
        self.process, self.limits, self.bubblewrap = process, limits, bubblewrap
        self.streams = {process.stdout.fileno(): _Stream(), process.stderr.fileno(): _Stream()}
        self.budget = limits.output_bytes
        self.printed = 0
        self.outcome = _Outcome()
        self.kill_sent = None

    def stop(self, reason: str) -> None:
        if self.kill_sent is None:
            self.outcome.stopped_by.append(reason)
            self.kill_sent = time.monotonic()
            try:  # the supervisor kills its tree (bwrap: the namespace dies with bwrap)
                self.process.send_signal(signal.SIGTERM)
            except OSError:
                pass

    def watch(self, start: float) -> _Outcome:
        selector = selectors.DefaultSelector()
        for pipe in (self.process.stdout, self.process.stderr):
            os.set_blocking(pipe.fileno(), False)
            selector.register(pipe.fileno(), selectors.EVENT_READ)
        deadline, exited, drain_until = start + self.limits.wall_seconds, False, 0.0
        stop_at = OUTPUT_STOP_FACTOR * self.limits.output_bytes
        while True:
            now = time.monotonic()
            if exited and (not selector.get_map() or now > drain_until):
                break  # done; or an escaped process still holds the pipes
            if not selector.get_map():
                time.sleep(0.05)  # it closed both pipes but runs on
            for key, _ in selector.select(timeout=0.05) if selector.get_map() else []:
                try:
                    data = os.read(key.fd, 1 << 16)
                except BlockingIOError:
                    continue
                if not data:
                    selector.unregister(key.fd)
                    continue
                self.budget -= self.streams[key.fd].add(data, self.budget)
                self.printed += len(data)
                if self.printed > stop_at:
                    self.stop(f"output {_size(self.limits.output_bytes)}")
            if not exited:
                now = time.monotonic()
                exited = self._reap()
                if exited:
                    drain_until = now + 1.0
                elif now > deadline:
                    self.stop(f"wall time {self.limits.wall_seconds:g} s")
                elif self.kill_sent and now > self.kill_sent + 1.0:
                    _kill_now(self.process)  # the supervisor did not finish within a second
                    if now > self.kill_sent + 30.0:
                        raise SandboxError(f"process {self.process.pid} survived SIGKILL for 30 s")
        selector.close()
        self.outcome.wall = time.monotonic() - start
        self.outcome.stdout = self.streams[self.process.stdout.fileno()].text(self.limits.output_bytes)
        self.outcome.stderr = self.streams[self.process.stderr.fileno()].text(self.limits.output_bytes)
        self.outcome.truncated = any(s.dropped for s in self.streams.values()) or self.printed > stop_at
        self.process.stdout.close()
        self.process.stderr.close()
        return self.outcome

    def _reap(self) -> bool:
        pid, status, usage = os.wait4(self.process.pid, os.WNOHANG)
        if not pid:
            return False
        self.process.returncode = os.waitstatus_to_exitcode(status)  # so Popen never waits itself
        self.outcome.status = self.process.returncode
        self.outcome.cpu = usage.ru_utime + usage.ru_stime
        self.outcome.max_rss = usage.ru_maxrss * 1024
        return True
