"""Background jobs in the service: the store, the runner and the executor their chunks use.

A submitted spec is prepared (every run validated, the cost checked) in the worker pool's
bulk process, off the event loop and this process's interpreter, so a bad spec is answered
422 at once; then it is queued on the :class:`~cartpole_ftc.jobs.runner.JobRunner`. The
executor is chosen here, in one place: the Dask cluster of ``dask_scheduler`` when one is
configured, else the local workers (whose bulk calls run in that process too).
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import AsyncIterator, Callable
from functools import partial

from fastapi import HTTPException
from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError

from cartpole_ftc import executors
from cartpole_ftc.executors.choice import open_executor
from cartpole_ftc.jobs.info import JobInfo, job_info
from cartpole_ftc.jobs.runner import JobRunner
from cartpole_ftc.jobs.specs import JobSpec
from cartpole_ftc.jobs.store import ACTIVE, JobRecord, JobStore
from cartpole_ftc.service.errors import body_errors
from cartpole_ftc.service.pool import FairPool
from cartpole_ftc.settings import Settings

log = logging.getLogger(__name__)

STORE_FILE = "jobs.sqlite3"
EVENT_PERIOD = 0.2  # s between looks at a job for its events websocket
LISTED = 100  # jobs in GET /api/jobs


class JobService:
    """The jobs of one app: submit, look up, cancel, follow."""

    def __init__(self, settings: Settings, pool: FairPool) -> None:
        self.limits = settings
        self.pool = pool
        self.store = JobStore(settings.data_path / STORE_FILE)
        self._expire()
        self.executor_for, self._close_executor = _executors(settings, pool)
        self.runner = JobRunner(
            self.store,
            self.executor_for,
            running=settings.running_jobs,
            queued=settings.max_queued_jobs,
            retry_after=settings.retry_after,
            on_finished=self._expire,
        )

    async def submit(self, spec: JobSpec, client: str) -> JobInfo:
        """Prepare ``spec`` in the bulk process and queue it (422 if invalid, 503 if full)."""
        try:
            work = await self.pool.run(client, spec.prepare, self.limits, bulk=True)
        except ValidationError as error:  # located as pydantic locates the spec's own errors
            raise RequestValidationError(body_errors(error, ("body", spec.kind))) from None
        text = spec.model_dump_json(by_alias=True)
        return job_info(self.runner.submit(spec.kind, text, work, client))

    def record(self, job_id: str) -> JobRecord:
        """The stored job, or 404."""
        record = self.store.get(job_id)
        if record is None:
            raise HTTPException(404, f"no job {job_id!r} (it never existed or has expired)")
        return record

    def answer(self, job_id: str) -> str:
        """The job's report as JSON, with ``result`` once it is done."""
        record = self.record(job_id)
        text = job_info(record).model_dump_json()
        result = self.store.result(job_id) if record.status == "done" else None
        return text[:-1] + f',"result":{result or "null"}}}'

    def listing(self) -> list[JobInfo]:
        """The newest jobs, without results."""
        return [job_info(record) for record in self.store.list(LISTED)]

    def cancel(self, job_id: str) -> JobInfo:
        """Stop the job; its report after the request."""
        self.record(job_id)
        record = self.runner.cancel(job_id)
        assert record is not None
        return job_info(record)

    async def events(self, job_id: str) -> AsyncIterator[JobInfo]:
        """The job's report each time it changes, until it has ended."""
        last = None
        while True:
            info = job_info(self.record(job_id))
            current = (info.status, info.progress.done, info.progress.best)
            if current != last:
                yield info
                last = current
            if info.status not in ACTIVE:
                return
            await asyncio.sleep(EVENT_PERIOD)

    def close(self) -> None:
        """Stop the running jobs (stored as interrupted), the executor and the store."""
        self.runner.close()
        self._close_executor()
        self.store.close()

    def _expire(self) -> None:
        limits = self.limits
        self.store.expire(limits.job_max_age_days * 86400, int(limits.job_store_max_mb * 1e6))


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
