"""The parent's side of a sandboxed run: its output read as it comes, within a cap; its
wall time; its end, reaped with the resources it used.

stdout and stderr are read without blocking: the first output_bytes (shared by the two
streams) are kept, then the last _TAIL_BYTES of each (the crash message comes last), and
the bytes between are counted and marked. A program that has printed OUTPUT_STOP_FACTOR
times output_bytes is stopped: gigabytes printed fill neither memory nor disk nor time.
"""
from __future__ import annotations

import os
import selectors
import signal
import subprocess
import time
from dataclasses import dataclass, field

from sandbox_users import SandboxError

OUTPUT_STOP_FACTOR = 8  # a program that prints 8x the kept output is stopped
_TAIL_BYTES = 8 << 10
_MARK = "[caustic sandbox]"


def size_text(count: int) -> str:
    """4 GiB, 512 MiB, 64 KiB, 100 bytes."""
    for unit, shift in (("GiB", 30), ("MiB", 20), ("KiB", 10)):
        if count >= 1 << shift:
            return f"{count / (1 << shift):g} {unit}"
    return f"{count} bytes"


def disk_usage(path) -> int:
    """Bytes allocated under `path`, its folders included (st_blocks: a sparse file counts what
    it holds, a hard link once); 0 when it is gone. GNU du rather than os.fwalk: fwalk recurses
    (Python before 3.13 raises RecursionError at about 1,000 nested folders, which ended a
    grading of the deep-folders fixture) and holds a descriptor per level, and a submission can
    nest folders deeper than either, and deeper than PATH_MAX; du walks any depth."""
    result = subprocess.run(["du", "--summarize", "--block-size=1", "--one-file-system", "--", str(path)],
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        return int(result.stdout.split()[0])  # unreadable parts make du exit 1 after the total
    except (IndexError, ValueError):
        return 0


def signal_text(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def read_all(fd: int) -> str:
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


def kill_now(process: subprocess.Popen) -> None:
    for target in (lambda: os.killpg(process.pid, signal.SIGKILL), lambda: process.kill()):
        try:
            target()
        except OSError:
            pass


@dataclass
class Outcome:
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
        gap = f"\n{_MARK} {self.dropped} bytes of output not kept (limit {size_text(limit)})\n" if self.dropped else ""
        return (bytes(self.head) + gap.encode() + bytes(self.tail)).decode("utf-8", errors="replace")


class Watch:
    """Reads a running sandbox's output, enforces wall time and output size, reaps it."""

    def __init__(self, process: subprocess.Popen, limits, writable: list, on_exit=None):
        # on_exit: called once the supervisor has ended (the run's cgroup is killed then, so
        # that an escaped process holding the pipes is not waited for).
        self.process, self.limits, self.writable, self.on_exit = process, limits, writable, on_exit
        self.streams = {process.stdout.fileno(): _Stream(), process.stderr.fileno(): _Stream()}
        self.budget = limits.output_bytes
        self.printed = 0
        self.outcome = Outcome()
        self.kill_sent = None

    def stop(self, reason: str) -> None:
        if self.kill_sent is None:
            self.outcome.stopped_by.append(reason)
            self.kill_sent = time.monotonic()
            try:  # the supervisor kills its tree (bwrap: the namespace dies with bwrap)
                self.process.send_signal(signal.SIGTERM)
            except OSError:
                pass

    def watch(self, start: float) -> Outcome:
        selector = selectors.DefaultSelector()
        for pipe in (self.process.stdout, self.process.stderr):
            os.set_blocking(pipe.fileno(), False)
            selector.register(pipe.fileno(), selectors.EVENT_READ)
        deadline, exited, drain_until = start + self.limits.wall_seconds, False, 0.0
        stop_at = OUTPUT_STOP_FACTOR * self.limits.output_bytes
        next_disk_check = start + 1.0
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
                    self.stop(f"output {size_text(self.limits.output_bytes)}")
            if not exited:
                now = time.monotonic()
                exited = self._reap()
                if exited:
                    drain_until = now + 1.0
                    if self.on_exit:
                        self.on_exit()
                elif now > deadline:
                    self.stop(f"wall time {self.limits.wall_seconds:g} s")
                elif now > next_disk_check:
                    next_disk_check = now + 1.0
                    if sum(map(disk_usage, self.writable)) > self.limits.disk_bytes:
                        self.stop(f"disk {size_text(self.limits.disk_bytes)}")
                elif self.kill_sent and now > self.kill_sent + 1.0:
                    kill_now(self.process)  # the supervisor did not finish within a second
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
