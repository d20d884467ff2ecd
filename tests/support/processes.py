"""Processes seen through /proc, beyond what the classroom load reads: whether one is still
running, and how many threads a process tree has."""

from __future__ import annotations

import contextlib

from cartpole_ftc.classroom.usage import stat_fields, status_sum


def running(pid: int) -> bool:
    """Whether process ``pid`` exists and has not ended (a zombie has: it waits only for its
    parent to read its exit status)."""
    with contextlib.suppress(OSError, IndexError):
        return stat_fields(pid)[0] != "Z"
    return False


def thread_count(pid: int) -> int:
    """Threads of ``pid`` and its descendants."""
    return status_sum(pid, "Threads:")
