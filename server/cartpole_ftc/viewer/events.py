"""A tab's GUI events: the browser's own, handled one at a time in the order it sent them.

viser calls a handle's update callbacks both when the browser changes it and when the
server assigns ``handle.value``; only the former carry a client. It runs plain callbacks on
a shared pool of threads, so two quick events of one tab (pick a preset, then press Run)
could be handled in either order. Coroutine callbacks, instead, it awaits on its event loop
in the order the messages arrived: :func:`from_user` gives viser one of those, which only
queues the action in the tab's own *lane*, first in, first out.

The lanes share a few threads (``LANE_THREADS``), whatever the number of tabs: a lane with
queued events is served by one of them at a time, so a tab's events never overlap and an
idle tab holds no thread. A tab's queued edits collapse: an input's change (a number, a
dropdown, a slider) that is already waiting in the lane is not queued again, since its
handler reads the input's latest value when it runs. Button presses are never dropped.
"""

from __future__ import annotations

import logging
import threading
from collections import deque
from collections.abc import Awaitable, Callable, Hashable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

from viser import GuiButtonGroupHandle, GuiButtonHandle, GuiEvent

log = logging.getLogger(__name__)
LANE_THREADS = 4


@dataclass(eq=False)
class _Item:
    future: Future
    fn: Callable[..., Any]
    args: tuple[Any, ...]
    key: Hashable | None  # items with the same key collapse while waiting


@dataclass
class _Lane:
    items: deque[_Item] = field(default_factory=deque)  # the first one is running


class Lanes:
    """Per-tab first-in-first-out queues served by ``threads`` shared threads."""

    def __init__(self, threads: int = LANE_THREADS) -> None:
        self._lock = threading.Lock()
        self._lanes: dict[int, _Lane] = {}
        self._threads = threads
        self._executor: ThreadPoolExecutor | None = None

    def submit(
        self, client_id: int, fn: Callable[..., Any], *args: Any, key: Hashable | None = None
    ) -> Future:
        """Queue ``fn(*args)`` in the lane of ``client_id``; its future. With a ``key``, an
        item of the same key already waiting (not running) stands for this one."""
        with self._lock:
            lane = self._lanes.setdefault(client_id, _Lane())
            if key is not None:
                for waiting in list(lane.items)[1:]:
                    if waiting.key == key:
                        return waiting.future
            item = _Item(Future(), fn, args, key)
            lane.items.append(item)
            start = len(lane.items) == 1
            if start and self._executor is None:
                self._executor = ThreadPoolExecutor(self._threads, "page-events")
            executor = self._executor
        if start:
            assert executor is not None
            executor.submit(self._drain, client_id, lane)
        return item.future

    def waiting(self, client_id: int) -> int:
        """Items queued or running in a lane."""
        with self._lock:
            lane = self._lanes.get(client_id)
            return len(lane.items) if lane else 0

    def close(self, client_id: int) -> None:
        """Drop a closed tab's waiting events (the running one ends)."""
        with self._lock:
            lane = self._lanes.pop(client_id, None)
            dropped = list(lane.items)[1:] if lane else []
            if lane:
                lane.items = deque(list(lane.items)[:1])
        for item in dropped:
            item.future.cancel()

    def _drain(self, client_id: int, lane: _Lane) -> None:
        while True:
            with self._lock:
                if not lane.items:
                    return
                item = lane.items[0]
            if item.future.set_running_or_notify_cancel():
                try:
                    item.future.set_result(item.fn(*item.args))
                except BaseException as error:
                    item.future.set_exception(error)
            with self._lock:
                lane.items.popleft()
                if not lane.items:
                    if self._lanes.get(client_id) is lane:
                        del self._lanes[client_id]
                    return


LANES = Lanes()


def from_user(action: Callable[[GuiEvent], None]) -> Callable[[GuiEvent], Awaitable[None]]:
    """A callback that queues ``action`` in the tab's lane for the browser's events only."""

    async def callback(event: GuiEvent) -> None:
        if event.client is not None:
            LANES.submit(event.client_id, _logged, action, event, key=_collapse_key(action, event))

    return callback


def close_lane(client_id: int) -> None:
    """Drop a closed tab's queued events."""
    LANES.close(client_id)


def _collapse_key(action: Callable, event: GuiEvent) -> Hashable | None:
    """Changes of one input collapse; presses of a button never do."""
    target = event.target
    if target is None or isinstance(target, GuiButtonHandle | GuiButtonGroupHandle):
        return None
    return (action, id(target))


def _logged(action: Callable[[GuiEvent], None], event: GuiEvent) -> None:
    try:
        action(event)
    except Exception:  # reported, and the tab's later events are still handled
        log.exception("a page event failed")
