"""Jobs in the background: a bounded queue, a few jobs at a time, progress, cancel, results kept.

:meth:`JobRunner.submit` takes a prepared job (its spec already validated into
:class:`~cartpole_ftc.jobs.specs.Work`), stores it as ``queued`` and hands it to one of
``running`` driver threads. A driver runs the work through an executor of
:mod:`cartpole_ftc.executors` (the chunks themselves run on that executor's workers or
cluster) and stores the result. Meanwhile a heartbeat thread writes each running job's
progress (runs done and, for a search, its best answer so far) to the store every
:data:`BEAT` seconds and picks up cancels asked for by any process. A cancel sets the job's
flag, and the executor stops within one chunk (~50 ms per worker). Closing the runner stops
the running jobs and stores them as ``interrupted``.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from pydantic import BaseModel

from cartpole_ftc import executors
from cartpole_ftc.executors import CancelledError
from cartpole_ftc.jobs.specs import Work
from cartpole_ftc.jobs.store import JobRecord, JobStore

log = logging.getLogger(__name__)

BEAT = 0.2  # s between progress writes (and cancel checks across processes)

ExecutorFor = Callable[[str], executors.Executor]


class JobsFullError(Exception):
    """As many jobs are queued and running as allowed; retry after ``retry_after`` s."""

    def __init__(self, active: int, retry_after: int) -> None:
        super().__init__(
            f"{active} jobs are queued or running, the most allowed; retry after {retry_after} s "
            "or raise CARTPOLE_FTC_MAX_QUEUED_JOBS"
        )
        self.retry_after = retry_after


@dataclass
class _Active:
    record: JobRecord
    work: Work
    cancel: threading.Event = field(default_factory=threading.Event)
    done: int = 0
    best: str | None = None  # JSON text of the work's best answer so far
    lock: threading.Lock = field(default_factory=threading.Lock)

    def advance(self, runs: int) -> None:
        with self.lock:
            self.done += runs

    def keep_best(self, best: BaseModel) -> None:
        self.best = best.model_dump_json()


class JobRunner:
    """Runs at most ``running`` jobs at once with ``queued`` more waiting; ``executor_for``
    gives the executor of a job's client."""

    def __init__(
        self,
        store: JobStore,
        executor_for: ExecutorFor,
        *,
        running: int = 1,
        queued: int = 8,
        retry_after: int = 1,
        on_finished: Callable[[], None] | None = None,
    ) -> None:
        self.store = store
        self.capacity = running + queued
        self.retry_after = retry_after
        self._executor_for = executor_for
        self._on_finished = on_finished
        self._drivers = ThreadPoolExecutor(running, thread_name_prefix="cartpole-ftc-job")
        self._active: dict[str, _Active] = {}
        self._lock = threading.Lock()
        self._closing = threading.Event()
        self._beat = threading.Thread(target=self._beat_loop, name="cartpole-ftc-beat", daemon=True)
        self._beat.start()

    def submit(self, kind: str, spec_json: str, work: Work, client: str = "") -> JobRecord:
        """Queue a prepared job; JobsFullError if the queue is full."""
        with self._lock:
            if len(self._active) >= self.capacity or self._closing.is_set():
                raise JobsFullError(len(self._active), self.retry_after)
            record = self.store.add(kind, spec_json, work.total, client)
            job = self._active[record.id] = _Active(record, work)
        self._drivers.submit(self._drive, job)
        return record

    def cancel(self, job_id: str) -> JobRecord | None:
        """Stop a job (wherever it runs); None if there is no such job."""
        with self._lock:
            job = self._active.get(job_id)
        if job is not None:
            job.cancel.set()
        return self.store.request_cancel(job_id)

    def close(self) -> None:
        """Stop every job: running and queued ones are stored as ``interrupted``."""
        self._closing.set()
        with self._lock:
            jobs = list(self._active.values())
        for job in jobs:
            job.cancel.set()
        self._drivers.shutdown(wait=True)
        self._beat.join(timeout=5)

    def _drive(self, job: _Active) -> None:
        job_id = job.record.id
        try:
            if job.cancel.is_set() or not self.store.start(job_id):
                raise CancelledError
            executor = self._executor_for(job.record.client)
            result: BaseModel = job.work.execute(
                executor, job.advance, job.cancel, on_best=job.keep_best
            )
            text = result.model_dump_json(by_alias=True)
        except CancelledError:
            status = "interrupted" if self._closing.is_set() else "cancelled"
            self.store.finish(job_id, status, done=job.done, best=job.best)
        except Exception as error:  # a bug or a lost cluster: the job fails, the service stays
            log.exception("job %s failed", job_id)
            self.store.finish(
                job_id,
                "failed",
                done=job.done,
                best=job.best,
                error=f"{type(error).__name__}: {error}",
            )
        else:
            self.store.finish(job_id, "done", done=job.done, best=job.best, result=text)
        finally:
            with self._lock:
                self._active.pop(job_id, None)
            if self._on_finished is not None:
                self._on_finished()

    def _beat_loop(self) -> None:
        while not self._closing.wait(BEAT):
            with self._lock:
                jobs = list(self._active.values())
            for job in jobs:
                try:
                    if self.store.beat(job.record.id, job.done, job.best):
                        job.cancel.set()
                except Exception:  # a busy or closed file: try again next beat
                    log.warning("could not record the progress of job %s", job.record.id)
