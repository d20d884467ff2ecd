"""The executor contract: a function over chunks of work, with progress and cancellation.

A multi-run job (a batch, a map, a Monte Carlo, a tuner's generation) is split into chunks,
each about 50 ms of one core; an executor maps a module-level function (picklable, so a
cluster can run it too) over the chunks. Between chunks it reports progress and checks a
cancel flag, so cancelled work stops within one chunk per worker.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol, TypeVar

T = TypeVar("T")
R = TypeVar("R")

OnDone = Callable[[int, object], None]


class CancelledError(Exception):
    """The work was cancelled before it finished."""


class WorkersLostError(Exception):
    """The workers went away during the work (a process killed, a cluster lost): the work
    was interrupted, through no fault of its own."""


@dataclass
class Progress:
    """How far a job is: units of work (runs) done of the total, and time so far (s)."""

    total: int
    done: int = 0
    started: float = field(default_factory=time.monotonic)

    @property
    def elapsed(self) -> float:
        """Seconds since the work started."""
        return time.monotonic() - self.started

    @property
    def eta(self) -> float | None:
        """Seconds still to go at the rate so far; None before the first unit is done."""
        if self.done == 0 or self.total == 0:
            return None
        return self.elapsed * (self.total - self.done) / self.done

    @property
    def fraction(self) -> float:
        """done / total, in [0, 1]."""
        return 1.0 if self.total == 0 else min(1.0, self.done / self.total)


class Executor(Protocol):
    """Runs ``fn`` over ``items``; the result list is in the items' order.

    ``on_done(index, result)`` is called once per item as it finishes (in any order, from
    any thread). When ``cancel`` is set, no new item is started, items not yet started are
    dropped, and :class:`CancelledError` is raised once the running ones have ended.
    """

    def map(
        self,
        fn: Callable[[T], R],
        items: Sequence[T],
        *,
        on_done: OnDone | None = None,
        cancel: threading.Event | None = None,
    ) -> list[R]: ...
