"""Simulated time for a stream: it advances at ``speed`` × wall time while not paused.

The clock integrates the speed over wall time piece by piece, so a speed change or a pause
takes effect from the moment it arrives and earlier progress is kept. At speed 0 the clock
stands still and the stream moves it forward itself (:meth:`SimClock.reach`) as it sends
samples as fast as it can.
"""

from __future__ import annotations

import time
from collections.abc import Callable


class SimClock:
    """Simulated seconds since the start of a run."""

    def __init__(self, speed: float = 1.0, wall: Callable[[], float] = time.monotonic) -> None:
        self._wall = wall
        self.speed = speed
        self.paused = False
        self._base = 0.0  # simulated time at wall time self._since, s
        self._since = wall()

    def now(self) -> float:
        """Simulated time, s."""
        if self.paused:
            return self._base
        return self._base + self.speed * (self._wall() - self._since)

    def restart(self) -> None:
        """Back to t = 0 from now (speed and pause are kept)."""
        self._base, self._since = 0.0, self._wall()

    def set_speed(self, speed: float) -> None:
        """From now on, advance ``speed`` simulated seconds per wall second."""
        self._rebase()
        self.speed = speed

    def pause(self) -> None:
        """Stand still until :meth:`resume`."""
        self._rebase()
        self.paused = True

    def resume(self) -> None:
        """Advance again, from where the clock stood."""
        self._rebase()
        self.paused = False

    def reach(self, t: float) -> None:
        """Move forward to at least ``t`` (the time of a sample already sent), s."""
        self._base, self._since = max(self.now(), t), self._wall()

    def _rebase(self) -> None:
        self._base, self._since = self.now(), self._wall()
