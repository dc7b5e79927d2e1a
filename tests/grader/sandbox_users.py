"""The sandbox's unprivileged users (where the grader runs as root) and what they may touch.

Each live Sandbox holds a slot: a lock file under a root-only directory, and the user of
that slot ("caustic-grader", "caustic-grader1", ...), created with useradd when missing (a
bare uid from 64000 on where useradd is not there, as IOI's isolate does). So two
submissions graded at once never share a user, and killing "every process of the user"
after a run hits that submission only. The slot locks (flock) hold across grader processes
too (--jobs, several graders on one machine), and die with the process that held them.
That holds on one machine's /run only: a grading in a chroot or container that shares the
process table has slots and users of its own, often with the same uid. So processes are
never found by uid where something else finds them: under bubblewrap a sandbox's processes
are in its own pid namespace, which the kernel empties when the sandbox ends, and in the user
mode each run has a cgroup (sandbox_cgroup.py). Only a user mode without cgroups (a container
whose cgroups are read-only) kills by uid, and says so in its isolation line.
"""
from __future__ import annotations

import fcntl
import grp
import os
import pwd
import shutil
import signal
import stat
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from submission_files import remove_tree

USER_NAME = "caustic-grader"
LOCK_DIRS = (Path("/run/caustic-sandbox"), Path("/var/lib/caustic-sandbox"))


class SandboxError(RuntimeError):
    """The sandbox itself could not be set up: a fault of the grader's machine, not the submission."""


@dataclass
class Slot:
    name: str
    uid: int
    gid: int
    lock_fd: int
    # Set in the user mode, where the slot's files in /tmp, /var/tmp and /dev/shm are its own
    # to delete (under bubblewrap those are private).
    user_mode: bool = False
    # Whether the slot's processes are found by uid: in the user mode only, where no cgroup
    # per run can be made (sandbox_cgroup.py). A bubblewrap sandbox's processes live in its
    # own pid namespace and die with it, and a uid is not this grading's alone (a chroot's or
    # container's useradd may give another grading the same one: killing by it once ended a
    # neighbour's builds and renders).
    kill_by_uid: bool = False


def lock_dir() -> Path:
    for directory in LOCK_DIRS:
        try:
            directory.mkdir(mode=0o700, exist_ok=True)
            info = directory.lstat()
        except OSError:
            continue
        if stat.S_ISDIR(info.st_mode) and info.st_uid == 0 and not info.st_mode & 0o022:
            return directory
    raise SandboxError(f"no root-only directory for the sandbox's locks among {', '.join(map(str, LOCK_DIRS))}")


def ensure_user(index: int, locks: Path) -> tuple[str, int, int]:
    """The unprivileged user of slot `index`, created if missing; a bare uid if useradd fails."""
    name = USER_NAME if index == 0 else f"{USER_NAME}{index}"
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


def acquire_slot() -> Slot:
    locks = lock_dir()
    for index in range(256):
        fd = os.open(locks / f"slot-{index}.lock", os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            continue
        try:
            name, uid, gid = ensure_user(index, locks)
        except BaseException:
            os.close(fd)
            raise
        return Slot(name, uid, gid, fd)  # the sandbox clears leftovers once it knows its mode (clear_leftovers)
    raise SandboxError("all 256 sandbox slots are in use")


def processes_of(uid: int) -> list[int]:
    found = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                if os.stat(f"/proc/{name}").st_uid == uid and _state(Path(f"/proc/{name}/stat").read_bytes()) != b"Z":
                    found.append(int(name))  # a zombie is dead already, waiting for its parent
            except OSError:
                pass
    return found


def _state(stat_line: bytes) -> bytes:
    """The state field of /proc/PID/stat. It follows the command name, which is in parentheses
    and may itself hold ") Z " (a process can name itself "x) Z daemon"), so the last ")" ends it."""
    end = stat_line.rfind(b")")
    return stat_line[end + 2:end + 3] if end >= 0 else b""


def kill_user(uid: int) -> None:
    """SIGKILL every process of `uid` (pidfds, so a recycled pid is never hit)."""
    for _ in range(200):
        pids = processes_of(uid)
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


def remove_user_temporaries(uid: int) -> None:
    """What the user left where every user may write: files in the temporary and lock
    folders, and System V shared memory, semaphores and message queues (they outlive every
    process; under bubblewrap its IPC namespace takes them)."""
    remove_user_ipc(uid)
    for directory in ("/tmp", "/var/tmp", "/dev/shm", "/run/lock"):
        try:
            entries = list(os.scandir(directory))
        except OSError:
            continue
        for entry in entries:
            try:
                if entry.stat(follow_symlinks=False).st_uid != uid:
                    continue
                if entry.is_dir(follow_symlinks=False):
                    remove_tree(Path(entry.path))  # rm follows no link, and nests no recursion
                else:
                    os.unlink(entry.path)
            except OSError:
                pass


_IPC = {"shm": ("shmid", "-m"), "sem": ("semid", "-s"), "msg": ("msqid", "-q")}


def remove_user_ipc(uid: int) -> None:
    """ipcrm every System V IPC object owned by `uid` (/proc/sysvipc lists them)."""
    ipcrm = shutil.which("ipcrm") or shutil.which("ipcrm", path="/usr/bin:/bin")
    for kind, (id_column, flag) in _IPC.items():
        try:
            header, *rows = Path(f"/proc/sysvipc/{kind}").read_text().splitlines()
        except (OSError, ValueError):
            continue
        columns = header.split()
        for row in rows:
            fields = row.split()
            try:
                if ipcrm and int(fields[columns.index("uid")]) == uid:
                    subprocess.run([ipcrm, flag, fields[columns.index(id_column)]], capture_output=True)
            except (ValueError, IndexError):
                pass


def give(path: Path, uid: int, gid: int) -> None:
    """chown -R without following links, skipping hard links (they may name a file not ours).
    Each folder is opened through its parent's descriptor (O_NOFOLLOW), never by a path that a
    program still running could turn into a link; a loop, not os.fwalk, which recurses (a run
    may nest folders deeper than Python recurses: the deep-folders fixture). A folder the grader
    cannot open (past its descriptor limit, say) keeps its owner: it is the submission's own."""
    os.chown(path, uid, gid, follow_symlinks=False)
    os.chmod(path, 0o700)
    try:
        top = os.open(path, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW)
    except OSError:
        return
    stack = [(top, iter(_names(top)))]
    while stack:
        folder, names = stack[-1]
        name = next(names, None)
        if name is None:
            os.close(folder)
            stack.pop()
            continue
        try:
            info = os.stat(name, dir_fd=folder, follow_symlinks=False)
            if info.st_uid != uid and (stat.S_ISDIR(info.st_mode) or info.st_nlink == 1):
                os.chown(name, uid, gid, dir_fd=folder, follow_symlinks=False)
            if stat.S_ISDIR(info.st_mode):
                inner = os.open(name, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW, dir_fd=folder)
                stack.append((inner, iter(_names(inner))))
        except OSError:
            pass


def _names(folder: int) -> list:
    """The entries of an open folder; none when it cannot be read."""
    try:
        return os.listdir(folder)
    except OSError:
        return []


def unreachable(path: Path, uid: int, gid: int, write: bool = False) -> str | None:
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


def reachable_folder(preferred: Path, prefix: str) -> Path:
    """A new folder (mode 0755) for a sandbox's scratch: below `preferred` where every user
    may pass through each folder above it, else below the system's temporary folder (a
    checkout in a mode-0700 home: opening that home would open all of it). The caller
    removes it when done."""
    preferred = Path(os.path.abspath(preferred))
    open_path = all(p.stat().st_mode & stat.S_IXOTH for p in [preferred, *preferred.parents])
    folder = Path(tempfile.mkdtemp(prefix=prefix, dir=preferred if open_path else None))
    folder.chmod(0o755)
    return folder


def clear_leftovers(slot: Slot) -> None:
    """In the user mode: what a crashed grader's run of this user left behind (its processes
    are found by uid only where there are no run cgroups; else the stale groups hold them)."""
    if slot.kill_by_uid:
        kill_user(slot.uid)
    if slot.user_mode:
        remove_user_temporaries(slot.uid)


def release_slot(slot: Slot) -> None:
    """Kill what the slot's user still runs (user mode without cgroups), delete its
    temporaries (user mode), free the slot."""
    clear_leftovers(slot)
    os.close(slot.lock_fd)
