"""A tab's GUI events: the browser's own, handled one at a time in the order it sent them.

viser calls a handle's update callbacks both when the browser changes it and when the
server assigns ``handle.value``; only the former carry a client. It runs plain callbacks on
a shared pool of threads, so two quick events of one tab (pick a preset, then press Run)
could be handled in either order. Coroutine callbacks, instead, it awaits on its event loop
in the order the messages arrived: :func:`from_user` gives viser one of those, which only
queues the action on the tab's own thread (its *lane*), first in, first out.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Awaitable, Callable
from concurrent.futures import ThreadPoolExecutor

from viser import GuiEvent

log = logging.getLogger(__name__)
_lanes: dict[int, ThreadPoolExecutor] = {}
_lanes_lock = threading.Lock()


def from_user(action: Callable[[GuiEvent], None]) -> Callable[[GuiEvent], Awaitable[None]]:
    """A callback that queues ``action`` on the tab's lane for the browser's events only."""

    async def callback(event: GuiEvent) -> None:
        if event.client is not None:
            lane(event.client_id).submit(_logged, action, event)

    return callback


def lane(client_id: int) -> ThreadPoolExecutor:
    """The one thread that handles a tab's events, in order."""
    with _lanes_lock:
        if client_id not in _lanes:
            _lanes[client_id] = ThreadPoolExecutor(1, thread_name_prefix=f"tab-{client_id}")
        return _lanes[client_id]


def close_lane(client_id: int) -> None:
    """Drop a closed tab's queued events and end its thread."""
    with _lanes_lock:
        executor = _lanes.pop(client_id, None)
    if executor is not None:
        executor.shutdown(wait=False, cancel_futures=True)


def _logged(action: Callable[[GuiEvent], None], event: GuiEvent) -> None:
    try:
        action(event)
    except Exception:  # reported, and the tab's later events are still handled
        log.exception("a page event failed")
