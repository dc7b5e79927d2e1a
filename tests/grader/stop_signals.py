"""A grading told to stop (SIGTERM from a scheduler, `timeout` or a shutdown; Ctrl-C): how it stops.

grade.py calls `stop_when_told()` before a single grading. Then:
  - the first signal raises GraderStopped wherever the grader is, so every clean-up on its way
    runs (results.json marked NOT COMPLETE, the scratch folder removed; grading_run.py);
  - a second signal is ignored: Ctrl-C reaches a batch's gradings twice (from the terminal, and
    passed on by the batch), and it would cut that clean-up short;
  - a signal after `grading_complete()` is ignored too: every case is graded and results.json
    says so, what is left is removing the scratch folder, and a stop there would leave the
    folder and turn a finished grade into an "interrupted" one.
"""
from __future__ import annotations

import signal

__all__ = ["GraderStopped", "grading_complete", "stop_when_told"]


class GraderStopped(BaseException):
    """The grader itself was told to stop. A BaseException, as KeyboardInterrupt is, so that no
    `except Exception` around a step can take it for something the submission did."""


_state = {"signal": None, "complete": False}


def _stop(number, frame):
    if _state["signal"] or _state["complete"]:
        return
    _state["signal"] = signal.Signals(number).name
    raise GraderStopped(f"it was sent {_state['signal']}")


def stop_when_told():
    _state.update(signal=None, complete=False)
    for number in (signal.SIGTERM, signal.SIGINT):
        signal.signal(number, _stop)


def grading_complete():
    """Called once results.json says the grading is complete: from here on a signal waits for the end."""
    _state["complete"] = True
