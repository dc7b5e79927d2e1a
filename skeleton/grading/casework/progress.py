"""A one-line progress display: step k of n, elapsed time, estimated time left.

Written on a terminal only (quiet when piped or redirected, so logs stay clean). A few
lines of our own rather than a dependency: Debian's python3-tqdm is not importable from
every python3 a course machine has, and this needs nothing it offers.
"""
from __future__ import annotations

import sys
import time


def _clock(seconds: float) -> str:
    seconds = int(round(seconds))
    return f"{seconds // 60}:{seconds % 60:02d}"


class ProgressLine:
    def __init__(self, total: int, noun: str, *, enabled: bool = True, stream=sys.stderr):
        self.total, self.noun, self.stream = total, noun, stream
        self.enabled = enabled and stream.isatty()
        self.start = time.monotonic()

    def update(self, done: int, label: str = ""):
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        eta = f", about {_clock(elapsed / done * (self.total - done))} left" if done else ""
        line = f"{self.noun} {min(done + 1, self.total)} of {self.total} ({_clock(elapsed)} elapsed{eta}) {label}"
        self.stream.write("\r\033[K" + line[:160])
        self.stream.flush()

    def finish(self):
        if self.enabled:
            self.stream.write("\r\033[K")
            self.stream.flush()
