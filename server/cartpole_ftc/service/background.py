"""Background jobs in the service: the one door into them, for the REST API and the page.

A submitted spec is prepared (every run validated, the cost checked) in the worker pool's
bulk process, off the event loop and this process's interpreter, so a bad spec is refused at
once (422 over REST); then it is queued on the :class:`~cartpole_ftc.jobs.runner.JobRunner`.
Both doors go through :meth:`JobService.queue`, one coroutine on the app's event loop:
``POST /api/jobs`` awaits it, and the page's panels, which run on the tab's event threads
and not on that loop, call :meth:`JobService.submit_from_thread`, which hands the same
coroutine to the loop with :func:`asyncio.run_coroutine_threadsafe` and returns its future.
Not a second, blocking path: the pool's per-client admission (``FairPool.job``: how many
requests a client has being served) is state of the event loop alone, so only a coroutine
there can pass through it; this way a page's job is prepared where a REST job is, refused
with the same errors and counted against the same limits. The tab's thread does not wait
for the answer: preparing a 10,000-run Monte Carlo takes 3–5 s, and the tabs share a few
event threads. Cancel (:meth:`~JobService.cancel`) and
the result (:meth:`~JobService.result`) have one door each too, and progress is followed by
callback (:meth:`~JobService.follow`, the runner's listeners), not by reading the store.

Each page process (``CARTPOLE_FTC_PAGE_PROCESSES`` > 1, see :mod:`cartpole_ftc.viewer.hosts`)
runs the app's lifespan of its own, so its tabs' jobs go through that process's JobService:
its loop, its pool (prepared on its workers: a page process has no bulk process of its own),
its runner. The store is the one SQLite file they all share, so ``GET /api/jobs`` of the app
lists those jobs with their progress and results, and ``DELETE`` reaches them through the
store's cancel flag, which the page process's heartbeat reads within :data:`~cartpole_ftc.
jobs.runner.BEAT` s; their events websockets, served by the app, follow the store through
one watcher for them all (:mod:`.job_watch`).

A job belongs to its submitter (:mod:`cartpole_ftc.jobs.owner`): :meth:`JobService.queue`
answers a :class:`~cartpole_ftc.jobs.info.JobTicket` carrying the job's secret token, and
every other door takes the :class:`~cartpole_ftc.jobs.owner.Caller` asking, and answers 404,
as for a job that does not exist, to one who does not hold the token (a stranger learns
nothing, not even that the job exists). Old and excess jobs expire every
``job_expiry_period`` s and when a job ends.

The executor is chosen here, in one place: the Dask cluster of ``dask_scheduler`` when one
is configured, else the local workers (whose bulk calls run in that process too).
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import logging
from collections.abc import AsyncIterator, Callable, Iterator
from functools import partial

from fastapi import HTTPException
from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError

from cartpole_ftc import executors
from cartpole_ftc.executors.choice import open_executor
from cartpole_ftc.jobs.info import JobInfo, JobTicket, job_info
from cartpole_ftc.jobs.owner import Caller, new_token, token_hash
from cartpole_ftc.jobs.runner import JobRunner, Listener
from cartpole_ftc.jobs.specs import JobSpec, check_work
from cartpole_ftc.jobs.store import ACTIVE, JobRecord, open_store
from cartpole_ftc.service.errors import body_errors
from cartpole_ftc.service.job_watch import JobWatch
from cartpole_ftc.service.pool import FairPool, PoolClosedError
from cartpole_ftc.settings import Settings

log = logging.getLogger(__name__)

STORE_FILE = "jobs.sqlite3"
EVENT_PERIOD = 0.2  # s between looks at the jobs other processes run, for events websockets
LISTED = 100  # jobs in GET /api/jobs


class JobService:
    """The jobs of one app: submit, look up, cancel, follow. Made in the app's lifespan, on
    its event loop, which :meth:`submit_from_thread` hands the page's jobs to."""

    def __init__(self, settings: Settings, pool: FairPool) -> None:
        self.limits = settings
        self.pool = pool
        self._loop = asyncio.get_running_loop()
        self.store = open_store(settings.data_path / STORE_FILE)
        self._expire()
        self.executor_for, self._close_executor = _executors(settings, pool)
        self.runner = JobRunner(
            self.store,
            self.executor_for,
            running=settings.running_jobs,
            queued=settings.max_queued_jobs,
            retry_after=settings.retry_after,
            on_finished=self._expire,
            client_active=settings.max_client_active_jobs,
            max_seconds=settings.job_max_seconds,
            max_result=int(settings.job_client_store_mb * 1e6),
        )
        self._expiry = self._loop.create_task(self._expire_every(settings.job_expiry_period))
        self.watch = JobWatch(self.store, EVENT_PERIOD)

    async def queue(
        self, spec: JobSpec, client: str, listener: Listener | None = None
    ) -> JobTicket:
        """Prepare ``spec`` in the bulk process and queue it as ``client``'s, ``listener``
        told of its changes (see :mod:`cartpole_ftc.jobs.runner`); its report and token.
        Raises ValidationError if it is invalid or too costly, PoolFullError or
        JobsFullError if the client or the queue is full."""
        work = await self.pool.run(client, spec.prepare, self.limits, bulk=True)
        check_work(spec.kind, work, self.limits)
        text = spec.model_dump_json(by_alias=True)
        token = new_token()
        submit = partial(self.runner.submit, spec.kind, text, work, client, listener)
        record = await asyncio.to_thread(submit, token_hash(token))  # it writes the file
        return JobTicket(**job_info(record).model_dump(), token=token)

    async def submit(self, spec: JobSpec, client: str) -> JobTicket:
        """``POST /api/jobs``: :meth:`queue`, an invalid spec answered 422 naming its field."""
        try:
            return await self.queue(spec, client)
        except ValidationError as error:  # located as pydantic locates the spec's own errors
            raise RequestValidationError(body_errors(error, ("body", spec.kind))) from None

    def submit_from_thread(
        self, spec: JobSpec, client: str, listener: Listener | None = None
    ) -> concurrent.futures.Future[JobTicket]:
        """:meth:`queue` from a thread that is not the loop's (a tab's event thread): the
        future of its answer or of its error (as :meth:`queue` raises them), at once, so the
        thread need not wait while the job is prepared (seconds for a 10,000-run Monte
        Carlo). PoolClosedError once the app has stopped."""
        try:
            return asyncio.run_coroutine_threadsafe(self.queue(spec, client, listener), self._loop)
        except RuntimeError:  # the loop has closed: the app is shutting down
            raise PoolClosedError(self.limits.retry_after) from None

    def follow(self, job_id: str, listener: Listener) -> bool:
        """Tell ``listener`` of the job's changes until it ends; False if this process does
        not run it (it has ended, or another process runs it): then read :meth:`record`."""
        return self.runner.subscribe(job_id, listener)

    def unfollow(self, job_id: str, listener: Listener) -> None:
        """Tell ``listener`` nothing more of the job."""
        self.runner.unsubscribe(job_id, listener)

    def record(self, job_id: str, caller: Caller) -> JobRecord:
        """The stored job, or 404 if there is none or ``caller`` does not hold its token."""
        return _held(job_id, self.store.get(job_id), caller)

    def answer(self, job_id: str, caller: Caller) -> Iterator[bytes]:
        """The job's report as JSON, with ``result`` once it is done (404 at once if the job
        is not the caller's): its bytes as they are read from the store, a megabyte at a
        time, for a response that streams them from a worker thread, never from the loop."""
        record = self.record(job_id, caller)
        text = job_info(record).model_dump_json()
        chunks = self.store.result_chunks(job_id) if record.status == "done" else None
        return _answer(text, chunks)

    def result(self, job_id: str, caller: Caller) -> str | None:
        """The finished job's result as JSON text; None if it has none (not done, gone, or
        not the caller's)."""
        record = self.store.get(job_id)
        if record is None or not caller.holds(record):
            return None
        return self.store.result(job_id)

    def listing(self, caller: Caller) -> list[JobInfo]:
        """The newest jobs of the caller's address or tokens, without results."""
        records = self.store.list(LISTED, caller.address, caller.owners())
        return [job_info(record) for record in records]

    def cancel(self, job_id: str, caller: Caller) -> JobInfo:
        """Stop the job (whichever process runs it); its report after the request, or 404."""
        self.record(job_id, caller)
        record = self.runner.cancel(job_id)
        assert record is not None
        return job_info(record)

    def delete(self, job_id: str, caller: Caller) -> JobInfo:
        """Stop the job if it is active, else delete it and its result; its last report."""
        record = self.record(job_id, caller)
        if record.status in ACTIVE:
            return self.cancel(job_id, caller)
        self.store.delete(job_id)
        return job_info(record)

    async def events(self, job_id: str, caller: Caller) -> AsyncIterator[JobInfo]:
        """The job's report each time it changes, until it has ended (404 if there is none):
        pushed by the runner when this process runs the job, else read from the store every
        EVENT_PERIOD s by the watcher of them all."""
        loop = asyncio.get_running_loop()
        updates: asyncio.Queue[JobRecord] = asyncio.Queue()

        def heard(record: JobRecord) -> None:  # on the runner's thread: hand over, at once
            loop.call_soon_threadsafe(updates.put_nowait, record)

        record = self.record(job_id, caller)  # first: every record heard afterwards is newer
        pushed = self.follow(job_id, heard)
        watched = None if pushed else self.watch.watch(job_id)
        try:
            last = None
            while True:
                info = job_info(record)
                current = (info.status, info.progress.done, info.progress.best, info.progress.note)
                if current != last:
                    yield info
                    last = current
                if info.status not in ACTIVE:
                    return
                if watched is None:
                    record = await updates.get()
                else:
                    record = _held(job_id, await watched.get(), caller)
        finally:
            if watched is None:
                self.unfollow(job_id, heard)
            else:
                self.watch.unwatch(job_id, watched)

    def close(self) -> None:
        """Stop the running jobs (stored as interrupted), the executor and the store."""
        self._expiry.cancel()
        self.watch.close()
        self.runner.close()
        self._close_executor()
        self.store.close()

    def _expire(self) -> None:
        limits = self.limits
        self.store.expire(
            limits.job_max_age_days * 86400,
            int(limits.job_store_max_mb * 1e6),
            int(limits.job_client_store_mb * 1e6),
        )

    async def _expire_every(self, period: float) -> None:
        """Expire old and excess jobs every ``period`` s (off the loop: it writes the file)."""
        while True:
            await asyncio.sleep(period)
            try:
                await asyncio.to_thread(self._expire)
            except Exception:  # a busy or closed file: try again next period
                log.warning("could not expire old jobs", exc_info=True)


def _held(job_id: str, record: JobRecord | None, caller: Caller) -> JobRecord:
    """``record`` if it is the caller's; 404 if it is missing or another's."""
    if record is None or not caller.holds(record):
        raise HTTPException(
            404, f"no job {job_id!r} of yours (it never existed, has expired or is another's)"
        )
    return record


def _answer(report: str, result: Iterator[bytes] | None) -> Iterator[bytes]:
    """``report`` (a JSON object) with a ``result`` member made of ``result``'s bytes."""
    yield report[:-1].encode() + b',"result":'
    if result is None:
        yield b"null"
    else:
        yield from result
    yield b"}"


def _executors(
    settings: Settings, pool: FairPool
) -> tuple[Callable[[str], executors.Executor], Callable[[], None]]:
    """The executor of each client's jobs, and how to close them: the cluster when one is
    configured, else the app's fair pool, each chunk queued as the client's own bulk work (so
    a map or a Monte Carlo shares the bulk workers in turn with everyone's batches, and yields
    the cores to the calls someone is waiting for)."""
    if not settings.dask_scheduler:
        return (lambda client: _on_pool(pool, client, settings.workers)), lambda: None
    executor = open_executor(settings.dask_scheduler, settings.workers)
    log.info("jobs run on the Dask cluster at %s", settings.dask_scheduler)
    return (lambda client: executor), executor.close


def _on_pool(pool: FairPool, client: str, workers: int) -> executors.Executor:
    return executors.LocalExecutor(workers, submit=partial(pool.submit, client, bulk=True))
