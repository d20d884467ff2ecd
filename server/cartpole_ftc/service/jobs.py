"""The bounded worker pool: simulations run on threads, never on the event loop.

A fixed set of worker threads executes the CPU work (the compiled loop releases the GIL, so
they run in parallel). At most ``workers + max_pending_jobs`` jobs are admitted at a time; a
request that finds the pool full is refused with :class:`PoolFullError` (HTTP 503 with
``Retry-After``) instead of queueing without limit. A job keeps its slot until both its
coroutine has ended and every call it put on a worker has finished, so a cancelled request
cannot leave uncounted work behind; a call that has not started yet is cancelled with it.
"""

from __future__ import annotations

import asyncio
from collections import deque
from collections.abc import AsyncIterator, Callable, Iterable
from concurrent.futures import Future, ThreadPoolExecutor
from contextlib import asynccontextmanager, suppress
from typing import Any, TypeVar

T = TypeVar("T")
R = TypeVar("R")


class PoolFullError(Exception):
    """Every worker is busy and the waiting room is full; retry after ``retry_after`` s."""

    def __init__(self, retry_after: int) -> None:
        super().__init__(f"all workers are busy; retry after {retry_after} s")
        self.retry_after = retry_after


class JobPool:
    """``workers`` threads, and at most ``workers + max_pending`` jobs admitted at once."""

    def __init__(self, workers: int, max_pending: int, retry_after: int = 1) -> None:
        self.workers = workers
        self.capacity = workers + max_pending
        self.retry_after = retry_after
        self.in_flight = 0  # admitted jobs whose coroutine or worker calls are not finished
        self._executor = ThreadPoolExecutor(workers, thread_name_prefix="cartpole-ftc-worker")
        self._slots = asyncio.Semaphore(self.capacity)

    @asynccontextmanager
    async def job(self, wait: bool = False) -> AsyncIterator[Job]:
        """Admit one job; PoolFullError if the pool is full, unless ``wait`` for a slot."""
        if not wait and self._slots.locked():
            raise PoolFullError(self.retry_after)
        await self._slots.acquire()
        self.in_flight += 1
        job = Job(self._executor, asyncio.get_running_loop(), self._release)
        try:
            yield job
        finally:
            job.end()

    async def run(self, fn: Callable[..., T], *args: Any, wait: bool = False) -> T:
        """``fn(*args)`` on a worker, as a job of its own."""
        async with self.job(wait) as job:
            return await job.call(fn, *args)

    def shutdown(self) -> None:
        """Drop the calls still queued and wait for the running ones (at most one run each)."""
        self._executor.shutdown(wait=True, cancel_futures=True)

    def _release(self) -> None:
        self.in_flight -= 1
        self._slots.release()


class Job:
    """One admitted job: its calls run on the workers; the slot frees when all have ended."""

    def __init__(
        self, executor: ThreadPoolExecutor, loop: asyncio.AbstractEventLoop, release: Callable
    ) -> None:
        self._executor = executor
        self._loop = loop
        self._release = release
        self._holds = 1  # the job's own coroutine, plus one per unfinished worker call

    def call(self, fn: Callable[..., T], *args: Any) -> asyncio.Future[T]:
        """``fn(*args)`` on a worker; cancelling the returned future cancels a call not started."""
        future = self._executor.submit(fn, *args)
        self._holds += 1
        future.add_done_callback(self._call_finished)
        return asyncio.wrap_future(future, loop=self._loop)

    async def map(self, fn: Callable[[T], R], items: Iterable[T], window: int) -> list[R]:
        """``fn`` over ``items`` on the workers, in order, with at most ``window`` calls queued.

        The window keeps a long job from filling the workers' queue, so other jobs interleave.
        """
        results: list[R] = []
        pending: deque[asyncio.Future[R]] = deque()
        try:
            for item in items:
                if len(pending) >= window:
                    results.append(await pending.popleft())
                pending.append(self.call(fn, item))
            while pending:
                results.append(await pending.popleft())
        finally:
            for future in pending:
                future.cancel()
        return results

    def end(self) -> None:
        """The job's coroutine is done; the slot frees once its calls have finished too."""
        self._drop()

    def _call_finished(self, _: Future) -> None:
        # Runs on a worker thread (or on the loop, for a cancelled call): hand over to the loop.
        with suppress(RuntimeError):  # the loop has closed: the process is shutting down
            self._loop.call_soon_threadsafe(self._drop)

    def _drop(self) -> None:
        self._holds -= 1
        if self._holds == 0:
            self._release()
