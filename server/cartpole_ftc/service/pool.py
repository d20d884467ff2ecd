"""The fair worker pool: every piece of CPU work, queued per client and served in turn.

A fixed set of worker threads runs the CPU work (the compiled loop releases the GIL, so they
run in parallel). Work is queued per *client* (its address, see :mod:`.clients`) and the
workers serve the clients round-robin: one call of the next client in turn, then the next
client's. However much one client has queued, another client's call waits for at most the
calls already running, about one chunk of work (~50 ms) each.

Two limits, both per client, so a full queue refuses only the client that filled it:

- ``client_queue``: calls a client may have waiting (not yet started) through
  :meth:`FairPool.submit`, the thread-safe entry for any caller (jobs' chunks, the page's
  runs); beyond it :class:`ClientQueueFullError`.
- ``client_jobs``: requests of one client being served at once through :meth:`FairPool.job`
  (the routes' async entry: a simulate, a batch); beyond it :class:`ClientBusyError`. A
  job's calls are not counted against ``client_queue``: a job queues at most ``window``
  calls at a time.

*Bulk* work (a batch's chunks, a job's: work nobody watches run by run) has lanes of its
own when the pool is given a ``bulk`` runner (the app gives it a
:class:`~cartpole_ftc.service.bulk_process.BulkProcess`): ``workers`` more threads, serving
bulk calls only, by the same rules, each handing its call to the runner and waiting for it.
The runner's child process has an interpreter lock of its own and a lower priority, so the
Python half of bulk work (validating runs, encoding answers) neither holds this process's
lock (the event loop's: health, the relay, every answer) nor takes the cores from the page's
frames and the calls someone is waiting for (a simulate, a stream's run, a tab's run). Under
the classroom load (see web/docs/classroom.md) health's p99 fell from 256 ms, with
bulk work on nicer threads of this process, to 49–61 ms. When the cores are idle, bulk work
has them all.

Both are :class:`PoolFullError`, answered 503 with ``Retry-After``. At shutdown the calls
still waiting fail with :class:`PoolClosedError` (also 503); running calls finish.

A job keeps its place until both its coroutine has ended and every call it queued has
finished, so a cancelled request cannot leave uncounted work behind; a call not yet
started is dropped from its queue when its future is cancelled.
"""

from __future__ import annotations

import asyncio
import threading
from collections import deque
from collections.abc import AsyncIterator, Callable, Iterable
from concurrent.futures import Future
from contextlib import asynccontextmanager, suppress
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar

T = TypeVar("T")
R = TypeVar("R")


class PoolFullError(Exception):
    """Work refused for now; the answer is 503 with ``Retry-After: retry_after``."""

    def __init__(self, message: str, retry_after: int) -> None:
        super().__init__(message)
        self.retry_after = retry_after


class ClientLimitError(PoolFullError):
    """One client has reached one of its limits (``limit`` of ``what``)."""

    what = ""
    setting = ""

    def __init__(self, client: str, limit: int, retry_after: int) -> None:
        super().__init__(
            f"{client} has {limit} {self.what}, its limit (CARTPOLE_FTC_{self.setting}); "
            f"retry after {retry_after} s",
            retry_after,
        )
        self.client = client
        self.limit = limit


class ClientQueueFullError(ClientLimitError):
    """One client has ``limit`` calls waiting already."""

    what, setting = "calls waiting for a worker", "MAX_CLIENT_QUEUE"


class ClientBusyError(ClientLimitError):
    """One client has ``limit`` requests being served already."""

    what, setting = "requests being served", "MAX_CLIENT_JOBS"


class PoolClosedError(PoolFullError):
    """The server is shutting down; the work was not run."""

    def __init__(self, retry_after: int) -> None:
        super().__init__(f"the server is shutting down; retry after {retry_after} s", retry_after)


class BulkRunner(Protocol):
    """Where the bulk lanes' calls run (a :class:`~.bulk_process.BulkProcess`)."""

    def run(self, fn: Callable[..., T], args: tuple[Any, ...]) -> T: ...

    def start(self) -> None: ...

    def close(self) -> None: ...


@dataclass(eq=False)
class _Call:
    future: Future
    fn: Callable[..., Any]
    args: tuple[Any, ...]


class _Lane:
    """Waiting calls queued per client, taken round-robin (guarded by the pool's lock)."""

    def __init__(self) -> None:
        self.queues: dict[str, deque[_Call]] = {}  # only of clients with waiting calls
        self.turns: deque[str] = deque()  # clients with waiting calls, in serving order

    def put(self, client: str, call: _Call) -> None:
        queue = self.queues.get(client)
        if queue is None:
            queue = self.queues[client] = deque()
            self.turns.append(client)
        queue.append(call)

    def take(self) -> _Call:
        """The first call of the client whose turn it is (the lane is not empty)."""
        client = self.turns.popleft()
        queue = self.queues[client]
        call = queue.popleft()
        if queue:
            self.turns.append(client)  # its next call waits for the others' turns
        else:
            del self.queues[client]
        return call

    def drop(self, client: str, call: _Call) -> bool:
        """Take a waiting call out of its queue; False if a worker has taken it already
        (and skips it)."""
        queue = self.queues.get(client)
        if queue is None or call not in queue:
            return False
        queue.remove(call)
        if not queue:
            del self.queues[client]
            self.turns.remove(client)
        return True

    def clear(self) -> list[_Call]:
        waiting = [call for queue in self.queues.values() for call in queue]
        self.queues.clear()
        self.turns.clear()
        return waiting


class FairPool:
    """``workers`` threads serving per-client queues round-robin (and, with ``bulk``,
    ``workers`` more threads handing the bulk calls to it)."""

    def __init__(
        self,
        workers: int,
        client_queue: int = 32,
        client_jobs: int = 10,
        retry_after: int = 1,
        bulk: BulkRunner | None = None,
    ) -> None:
        self.workers = workers
        self.bulk = bulk
        self.client_queue = client_queue
        self.client_jobs = client_jobs
        self.retry_after = retry_after
        self.jobs: dict[str, int] = {}  # admitted jobs per client (touched on the loop only)
        self._ready = threading.Condition()
        self._closed = False
        watched = _Lane()
        self._lanes = {False: watched, True: _Lane() if bulk is not None else watched}
        self._threads = [
            threading.Thread(
                target=self._work,
                args=(watched, _here),
                name=f"cartpole-ftc-worker-{i}",
                daemon=True,
            )
            for i in range(workers)
        ]
        if bulk is not None:
            self._threads += [
                threading.Thread(
                    target=self._work,
                    args=(self._lanes[True], bulk.run),
                    name=f"cartpole-ftc-worker-bulk-{i}",
                    daemon=True,
                )
                for i in range(workers)
            ]
        for thread in self._threads:
            thread.start()

    def submit(
        self, client: str, fn: Callable[..., T], *args: Any, bulk: bool = False
    ) -> Future[T]:
        """Queue ``fn(*args)`` as ``client``'s (in the bulk lanes if ``bulk``); thread-safe.
        Raises ClientQueueFullError if the client has ``client_queue`` calls waiting in
        that lane, PoolClosedError after shutdown."""
        return self._enqueue(client, fn, args, limited=True, bulk=bulk)

    @property
    def in_flight(self) -> int:
        """Admitted jobs whose coroutine or calls have not ended, over all clients."""
        return sum(self.jobs.values())

    def waiting(self, client: str) -> int:
        """Calls of ``client`` not started yet."""
        with self._ready:
            lanes = set(self._lanes.values())  # one lane when bulk work has none of its own
            return sum(len(lane.queues.get(client, ())) for lane in lanes)

    @asynccontextmanager
    async def job(
        self, client: str, limited: bool = True, bulk: bool = False
    ) -> AsyncIterator[Job]:
        """Admit one job of ``client``, its calls bulk if ``bulk``: ClientBusyError if it
        has ``client_jobs`` already (unless not ``limited``: a caller that bounds its own
        jobs, such as a stream)."""
        if self._closed:
            raise PoolClosedError(self.retry_after)
        if limited and self.jobs.get(client, 0) >= self.client_jobs:
            raise ClientBusyError(client, self.client_jobs, self.retry_after)
        self.jobs[client] = self.jobs.get(client, 0) + 1
        job = Job(self, client, asyncio.get_running_loop(), bulk)
        try:
            yield job
        finally:
            job.end()

    async def run(
        self,
        client: str,
        fn: Callable[..., T],
        *args: Any,
        limited: bool = True,
        bulk: bool = False,
    ) -> T:
        """``fn(*args)`` on a worker, as a job of ``client``'s own."""
        async with self.job(client, limited, bulk) as job:
            return await job.call(fn, *args)

    def shutdown(self) -> None:
        """Fail the calls still waiting with PoolClosedError; wait for the running ones
        (at most one chunk each)."""
        with self._ready:
            self._closed = True
            waiting = self._lanes[False].clear() + self._lanes[True].clear()
            self._ready.notify_all()
        for call in waiting:
            with suppress(Exception):  # a future cancelled meanwhile is already settled
                call.future.set_exception(PoolClosedError(self.retry_after))
        for thread in self._threads:
            if thread is not threading.current_thread():
                thread.join()
        if self.bulk is not None:
            self.bulk.close()

    def _enqueue(
        self, client: str, fn: Callable[..., T], args: tuple[Any, ...], limited: bool, bulk: bool
    ) -> Future[T]:
        future: Future[T] = Future()
        call = _Call(future, fn, args)
        lane = self._lanes[bulk]
        with self._ready:
            if self._closed:
                raise PoolClosedError(self.retry_after)
            if limited and len(lane.queues.get(client, ())) >= self.client_queue:
                raise ClientQueueFullError(client, self.client_queue, self.retry_after)
            lane.put(client, call)
            # All: one condition serves both lanes, and notify() could wake the other's.
            self._ready.notify_all()
        future.add_done_callback(
            lambda f: self._dropped(lane, client, call) if f.cancelled() else None
        )
        return future

    def _dropped(self, lane: _Lane, client: str, call: _Call) -> None:
        """A waiting call was cancelled: give its place back at once, and tell its future it
        will never run. concurrent.futures.wait counts a cancelled future done only once so
        told (a worker tells it when it takes it), so without this a wait for it would never
        end."""
        with self._ready:
            if lane.drop(client, call):
                call.future.set_running_or_notify_cancel()

    def _next(self, lane: _Lane) -> _Call | None:
        """The next call of a lane to run (None: closed)."""
        with self._ready:
            while True:
                while not lane.turns and not self._closed:
                    self._ready.wait()
                if not lane.turns:
                    return None
                call = lane.take()
                if call.future.set_running_or_notify_cancel():
                    return call

    def _work(self, lane: _Lane, run: Callable[[Callable[..., Any], tuple[Any, ...]], Any]) -> None:
        while (call := self._next(lane)) is not None:
            try:
                result = run(call.fn, call.args)
            except BaseException as error:
                call.future.set_exception(error)
            else:
                call.future.set_result(result)
            del call  # drop the result's reference before waiting for the next call


def _here(fn: Callable[..., T], args: tuple[Any, ...]) -> T:
    return fn(*args)


class Job:
    """One admitted job of a client: its calls are queued as the client's; its place frees
    when the coroutine and all its calls have ended."""

    def __init__(
        self, pool: FairPool, client: str, loop: asyncio.AbstractEventLoop, bulk: bool = False
    ) -> None:
        self._pool = pool
        self.client = client
        self._loop = loop
        self._bulk = bulk
        self._holds = 1  # the job's own coroutine, plus one per unfinished call

    def call(self, fn: Callable[..., T], *args: Any) -> asyncio.Future[T]:
        """``fn(*args)`` on a worker; cancelling the returned future drops a call not started."""
        future = self._pool._enqueue(self.client, fn, args, limited=False, bulk=self._bulk)
        self._holds += 1
        future.add_done_callback(self._call_finished)
        return asyncio.wrap_future(future, loop=self._loop)

    async def imap(self, fn: Callable[[T], R], items: Iterable[T], window: int) -> AsyncIterator[R]:
        """``fn`` over ``items`` on the workers, yielded in order, at most ``window`` calls
        queued or running at once (so other clients' calls interleave, and results are held
        only until the consumer takes them)."""
        pending: deque[asyncio.Future[R]] = deque()
        try:
            for item in items:
                if len(pending) >= window:
                    yield await pending.popleft()
                pending.append(self.call(fn, item))
            while pending:
                yield await pending.popleft()
        finally:
            for future in pending:
                future.cancel()

    async def map(self, fn: Callable[[T], R], items: Iterable[T], window: int) -> list[R]:
        """``fn`` over ``items``, in order, as a list (see :meth:`imap`)."""
        return [result async for result in self.imap(fn, items, window)]

    def end(self) -> None:
        """The job's coroutine is done; its place frees once its calls have finished too."""
        self._drop()

    def _call_finished(self, _: Future) -> None:
        # Runs on a worker thread (or wherever the call was cancelled): hand over to the loop.
        with suppress(RuntimeError):  # the loop has closed: the process is shutting down
            self._loop.call_soon_threadsafe(self._drop)

    def _drop(self) -> None:
        self._holds -= 1
        if self._holds == 0:
            count = self._pool.jobs.get(self.client, 0) - 1
            if count > 0:
                self._pool.jobs[self.client] = count
            else:
                self._pool.jobs.pop(self.client, None)
