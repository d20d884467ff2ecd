"""The page's frame scheduler: one thread draws every playing tab, within a shared budget.

A tab is *active* while it has something to draw (it plays, or a change waits to be
shown); only active tabs cost anything, an idle tab costs nothing at all. The scheduler
calls ``frame(wall_seconds)`` of each active tab when it is due; the tab draws and answers
whether it is still active. Tabs become active again by :meth:`FrameScheduler.wake`, which
also draws them at once (a Run click shows its first pose within one loop turn).

The frame rate is ``rate`` (60 Hz) per tab while the tabs' drawing fits the *budget*: the
share of one core (0–1) that drawing may take. Past that, every active tab's period grows
alike, ``period = active tabs × mean drawing time per frame / budget``, so N playing tabs
share the budget evenly instead of starving each other, and the rest of the interpreter
(viser's and the app's event loops, the health check) keeps its share. One thread, whatever
the number of tabs: one interpreter's lock is not fought over by a thread per tab.
"""

from __future__ import annotations

import logging
import threading
import time
from typing import Protocol

LOG = logging.getLogger(__name__)
COST_SMOOTHING = 0.05  # weight of the newest frame in the mean drawing time
# s: tabs due this soon are drawn in the same turn, a few ms early (a sixtieth of a second is
# 17 ms): with many tabs the loop wakes once per handful of frames, not once per frame.
EARLY = 0.004


class Drawable(Protocol):
    """What the scheduler draws: a tab."""

    def frame(self, wall_seconds: float) -> bool:
        """Advance by ``wall_seconds`` of wall time and draw; False once nothing moves."""
        ...


class FrameScheduler:
    """The one thread that draws the active tabs, at most ``rate`` Hz each."""

    def __init__(self, rate: float = 60.0, budget: float = 0.5) -> None:
        self.rate = rate
        self.budget = budget
        self.cost = 0.0  # s: mean CPU time of drawing one frame of one tab
        self.frames = 0  # frames drawn since start
        self._ready = threading.Condition()
        self._due: dict[Drawable, float] = {}  # active tab → perf_counter time it is due
        self._last: dict[Drawable, float] = {}  # active tab → time of its previous frame
        self._woken: set[Drawable] = set()  # woken while being drawn: draw again at once
        self._stopped = False
        self._thread = threading.Thread(target=self._loop, name="page-frames", daemon=True)
        self._thread.start()

    @property
    def active(self) -> int:
        """Tabs being drawn now."""
        with self._ready:
            return len(self._due)

    def __contains__(self, tab: object) -> bool:
        with self._ready:
            return tab in self._due

    def period(self) -> float:
        """Seconds between two frames of one tab, as the budget allows now."""
        with self._ready:
            return self._period()

    def wake(self, tab: Drawable) -> None:
        """Draw ``tab`` at once and keep drawing it while it is active."""
        with self._ready:
            if self._stopped:
                return
            now = time.perf_counter()
            if tab not in self._due:
                self._last[tab] = now
            self._due[tab] = now
            self._woken.add(tab)
            self._ready.notify()

    def discard(self, tab: Drawable) -> None:
        """Never draw ``tab`` again (it has closed); a frame being drawn still ends."""
        with self._ready:
            self._forget(tab)

    def stop(self) -> None:
        """End the thread (the app is shutting down)."""
        with self._ready:
            self._stopped = True
            self._ready.notify()
        if self._thread is not threading.current_thread():
            self._thread.join(timeout=5.0)

    def _period(self) -> float:
        return max(1.0 / self.rate, len(self._due) * self.cost / self.budget)

    def _forget(self, tab: Drawable) -> None:
        self._due.pop(tab, None)
        self._last.pop(tab, None)
        self._woken.discard(tab)

    def _loop(self) -> None:
        while True:
            with self._ready:
                due = self._next_due()
                if due is None:
                    return
            for tab, wall_seconds in due:
                self._draw(tab, wall_seconds)

    def _next_due(self) -> list[tuple[Drawable, float]] | None:
        """Wait (holding the condition) until some tabs are due; them, oldest first, with
        the wall time since each one's previous frame. None once stopped."""
        while not self._stopped:
            now = time.perf_counter()
            due = sorted((item for item in self._due.items() if item[1] <= now + EARLY), key=_time)
            if due:
                for tab, _ in due:
                    self._woken.discard(tab)
                return [(tab, now - self._last[tab]) for tab, _ in due]
            soonest = min(self._due.values(), default=None)
            self._ready.wait(None if soonest is None else soonest - now)
        return None

    def _draw(self, tab: Drawable, wall_seconds: float) -> None:
        start, cpu = time.perf_counter(), time.thread_time()
        try:
            active = tab.frame(wall_seconds)
        except Exception:  # one bad frame must not freeze the other tabs
            LOG.exception("a frame failed")
            active = True
        end = time.perf_counter()
        with self._ready:
            self.frames += 1
            # CPU time, not wall time: waiting for the interpreter's lock or for a core
            # that other processes hold is not this frame's cost.
            self.cost += COST_SMOOTHING * ((time.thread_time() - cpu) - self.cost)
            if tab not in self._due:
                return  # discarded while it drew
            if tab in self._woken:
                self._due[tab] = end  # a change arrived meanwhile: show it now
            elif active:
                self._due[tab] = start + self._period()
            else:
                self._forget(tab)
                return
            self._last[tab] = start


def _time(item: tuple[Drawable, float]) -> float:
    return item[1]
