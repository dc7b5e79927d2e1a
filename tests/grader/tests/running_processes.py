"""The processes of this machine whose command line holds a given token: what the grader's tests
look for to show that nothing a run or a batch started is still running. Read from /proc, so
that a fresh machine without procps (no pgrep) runs them too."""
from __future__ import annotations

import os
import pathlib


def processes_naming(token: str | os.PathLike) -> list[int]:
    """The pids whose command line holds `token` (a string or a path)."""
    needle = os.fsencode(token)
    found = []
    for name in os.listdir("/proc"):
        try:
            if name.isdigit() and needle in pathlib.Path("/proc", name, "cmdline").read_bytes():
                found.append(int(name))
        except OSError:
            pass  # it ended while we looked
    return found
