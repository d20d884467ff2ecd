"""The default executor: the machine's own worker threads.

The compiled loop releases the GIL, so threads run chunks in parallel. By default the
executor owns a private pool of ``workers`` threads; the service passes ``submit`` instead,
so a job's chunks go through the service's shared, fair worker pool like every other piece
of work.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from typing import Any, TypeVar

from cartpole_ftc.executors.base import CancelledError, OnDone

T = TypeVar("T")
R = TypeVar("R")

Submit = Callable[..., Future]
POLL = 0.05  # s: how often a waiting map looks at the cancel flag


class LocalExecutor:
    """Chunks on local threads, at most ``window`` in flight (default: one per worker)."""

    def __init__(
        self, workers: int = 2, submit: Submit | None = None, window: int | None = None
    ) -> None:
        self.workers = workers
        self.window = window or workers
        self._submit = submit
        self._pool: ThreadPoolExecutor | None = None
        self._lock = threading.Lock()

    def map(
        self,
        fn: Callable[[T], R],
        items: Sequence[T],
        *,
        on_done: OnDone | None = None,
        cancel: threading.Event | None = None,
    ) -> list[R]:
        """``fn`` over ``items`` in order; see :class:`~cartpole_ftc.executors.base.Executor`."""
        results: list[Any] = [None] * len(items)
        running: dict[Future, int] = {}
        following = iter(enumerate(items))
        exhausted = False
        try:
            while running or not exhausted:
                while not exhausted and len(running) < self.window and not _set(cancel):
                    entry = next(following, None)
                    if entry is None:
                        exhausted = True
                        break
                    running[self.submit(fn, entry[1])] = entry[0]
                if _set(cancel):
                    raise CancelledError("cancelled")
                if not running:
                    continue
                finished, _ = wait(running, timeout=POLL, return_when=FIRST_COMPLETED)
                for future in finished:
                    index = running.pop(future)
                    results[index] = future.result()
                    if on_done is not None:
                        on_done(index, results[index])
        finally:
            for future in running:
                future.cancel()
            if running:
                wait(running)  # a chunk already started ends within ~50 ms
        return results

    def submit(self, fn: Callable[..., R], *args: Any) -> Future:
        """``fn(*args)`` on a worker thread."""
        if self._submit is not None:
            return self._submit(fn, *args)
        with self._lock:
            if self._pool is None:
                self._pool = ThreadPoolExecutor(self.workers, thread_name_prefix="cartpole-ftc")
            return self._pool.submit(fn, *args)

    def close(self) -> None:
        """Stop the private pool (a no-op when the executor borrows ``submit``)."""
        with self._lock:
            if self._pool is not None:
                self._pool.shutdown(wait=True, cancel_futures=True)
                self._pool = None


def _set(event: threading.Event | None) -> bool:
    return event is not None and event.is_set()
