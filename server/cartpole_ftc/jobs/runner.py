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

Every job is bounded whatever its kind: a job running longer than ``max_seconds`` is stopped
by the heartbeat and stored ``failed`` with the limit named, and a result longer than
``max_result`` characters (what one client may keep) is not kept: the job fails, saying so.
The queue is shared fairly: a client (an address, or a page's tab) may have at most
``client_active`` jobs queued or running, fewer than the queue holds, so that one client's
flood leaves room for the others; and a client with none is admitted even when the queue is
full of others' jobs (up to twice the queue), so that its first job is never refused
because of them.

*Listeners* hear a job's changes without reading the store: :meth:`JobRunner.subscribe` (or
``listener=`` at submit, which cannot miss a quick job's end) registers a function called
with the job's :class:`~cartpole_ftc.jobs.store.JobRecord` when it starts running, at each
heartbeat whose progress or best so far differs from the last one told (so at most
1 / :data:`BEAT` times a second), and when it ends, which is always the last call. Calls come
in that order, one at a time, on the runner's own threads (a driver's for the status, the
heartbeat's for progress) and outside the runner's lock; a listener must therefore return at
once, never wait: the page hands the record to the tab's event lane, a websocket to its event
loop. A listener that raises is logged and unsubscribed; the job and the other listeners
carry on.
"""

from __future__ import annotations

import dataclasses
import logging
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from pydantic import BaseModel

from cartpole_ftc import executors
from cartpole_ftc.executors import CancelledError, WorkersLostError
from cartpole_ftc.jobs.specs import ResultTooLargeError, Work
from cartpole_ftc.jobs.store import ACTIVE, JobRecord, JobStore

log = logging.getLogger(__name__)

BEAT = 0.2  # s between progress writes (and cancel checks across processes)

ExecutorFor = Callable[[str], executors.Executor]
Listener = Callable[[JobRecord], None]  # told a job's record as it changes (see above)


class JobsFullError(Exception):
    """As many jobs are queued and running as allowed (``reason`` says which limit); retry
    after ``retry_after`` s."""

    def __init__(self, reason: str, retry_after: int) -> None:
        super().__init__(f"{reason}; retry after {retry_after} s")
        self.retry_after = retry_after


@dataclass
class _Active:
    record: JobRecord
    work: Work
    cancel: threading.Event = field(default_factory=threading.Event)
    done: int = 0
    best: str | None = None  # JSON text of the work's best answer so far
    lock: threading.Lock = field(default_factory=threading.Lock)
    listeners: list[Listener] = field(default_factory=list)  # guarded by the runner's lock
    telling: threading.Lock = field(default_factory=threading.Lock)  # one call round at a time
    told: tuple[int, str | None] = (0, None)  # the progress the listeners last heard
    started: float | None = None  # time.monotonic() when it began running
    overran: bool = False  # stopped for running past the wall-time limit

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
        client_active: int | None = None,
        max_seconds: float | None = None,
        max_result: int | None = None,
    ) -> None:
        self.store = store
        self.capacity = running + queued
        self.client_active = client_active or self.capacity
        self.max_seconds = max_seconds
        self.max_result = max_result
        self.retry_after = retry_after
        self._executor_for = executor_for
        self._on_finished = on_finished
        self._drivers = ThreadPoolExecutor(running, thread_name_prefix="cartpole-ftc-job")
        self._active: dict[str, _Active] = {}
        self._lock = threading.Lock()
        self._closing = threading.Event()
        self._beat = threading.Thread(target=self._beat_loop, name="cartpole-ftc-beat", daemon=True)
        self._beat.start()

    def submit(
        self,
        kind: str,
        spec_json: str,
        work: Work,
        client: str = "",
        listener: Listener | None = None,
        owner: str | None = None,
    ) -> JobRecord:
        """Queue a prepared job of ``client``, ``owner`` the hash of its token, ``listener``
        subscribed to it from the start; JobsFullError if the client or the queue is full."""
        with self._lock:
            reason = self._refusal(client)
            if reason is not None:
                raise JobsFullError(reason, self.retry_after)
            record = self.store.add(kind, spec_json, work.total, client, owner)
            job = self._active[record.id] = _Active(record, work)
            if listener is not None:
                job.listeners.append(listener)
        self._drivers.submit(self._drive, job)
        return record

    def _refusal(self, client: str) -> str | None:
        """Why a new job of ``client`` must wait, or None (holding the lock)."""
        active = len(self._active)
        mine = sum(1 for job in self._active.values() if job.record.client == client)
        if self._closing.is_set():
            return "the server is shutting down"
        if active >= (2 * self.capacity if mine == 0 else self.capacity):
            return (
                f"{active} jobs are queued or running, the most allowed "
                "(CARTPOLE_FTC_MAX_QUEUED_JOBS)"
            )
        if mine >= self.client_active:
            return (
                f"{client or 'this client'} has {mine} jobs queued or running, the most one "
                "client may have (CARTPOLE_FTC_MAX_CLIENT_ACTIVE_JOBS)"
            )
        return None

    def subscribe(self, job_id: str, listener: Listener) -> bool:
        """Tell ``listener`` of the job's changes until it ends; False (and nothing will be
        told) if this runner does not run the job: it has ended, or another process runs it."""
        with self._lock:
            job = self._active.get(job_id)
            if job is None or job.record.status not in ACTIVE:
                return False
            job.listeners.append(listener)
            return True

    def unsubscribe(self, job_id: str, listener: Listener) -> None:
        """Tell ``listener`` nothing more of the job (a call under way still ends)."""
        with self._lock:
            job = self._active.get(job_id)
            if job is not None and listener in job.listeners:
                job.listeners.remove(listener)

    def cancel(self, job_id: str) -> JobRecord | None:
        """Stop a job (wherever it runs); None if there is no such job."""
        with self._lock:
            job = self._active.get(job_id)
        if job is not None:
            job.cancel.set()
        record = self.store.request_cancel(job_id)
        if job is not None and record is not None and record.status == "cancelled":
            self._tell_status(job, "cancelled")  # it was still queued: it ends now
        return record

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
        status = "failed"  # unless it ends otherwise
        try:
            if job.cancel.is_set() or not self.store.start(job_id):
                raise CancelledError
            job.started = time.monotonic()
            self._tell_status(job, "running")
            executor = self._executor_for(job.record.client)
            result: BaseModel = job.work.execute(
                executor, job.advance, job.cancel, on_best=job.keep_best
            )
            text = self._kept(result.model_dump_json(by_alias=True))
        except CancelledError:
            if job.overran:
                self._fail(
                    job,
                    f"ran past {self.max_seconds:g} s, the most a job may run "
                    "(CARTPOLE_FTC_JOB_MAX_SECONDS)",
                )
            else:
                status = "interrupted" if self._closing.is_set() else "cancelled"
                self.store.finish(job_id, status, done=job.done, best=job.best)
        except ResultTooLargeError as error:
            self._fail(job, str(error))
        except WorkersLostError as error:  # not the job's fault: it may be submitted again
            status = "interrupted"
            lost = f"its workers were lost: {error}"
            self.store.finish(job_id, status, done=job.done, best=job.best, error=lost)
        except Exception as error:  # a bug or a lost cluster: the job fails, the service stays
            log.exception("job %s failed", job_id)
            self.store.finish(
                job_id,
                status,
                done=job.done,
                best=job.best,
                error=f"{type(error).__name__}: {error}",
            )
        else:
            status = "done"
            self.store.finish(job_id, status, done=job.done, best=job.best, result=text)
        finally:
            with self._lock:
                self._active.pop(job_id, None)
            # The last word: nobody can subscribe to a job that is no longer active.
            self._tell_status(job, status)
            if self._on_finished is not None:
                self._on_finished()

    def _kept(self, text: str) -> str:
        """The result's text, if it is not longer than a client may keep."""
        if self.max_result is not None and len(text) > self.max_result:
            raise ResultTooLargeError(
                f"its result is {len(text) / 1e6:.1f} MB, more than the {self.max_result / 1e6:g}"
                " MB one client may keep (CARTPOLE_FTC_JOB_CLIENT_STORE_MB)"
            )
        return text

    def _fail(self, job: _Active, error: str) -> None:
        """Store the job failed for ``error`` (a limit it broke)."""
        self.store.finish(job.record.id, "failed", done=job.done, best=job.best, error=error)

    def _overran(self, job: _Active) -> bool:
        """Whether a running job has run past the wall-time limit."""
        started = job.started
        return (
            self.max_seconds is not None
            and started is not None
            and time.monotonic() - started > self.max_seconds
        )

    def _tell_status(self, job: _Active, status: str) -> None:
        """Tell the listeners the job's stored record: its status has just become ``status``."""
        try:
            record = self.store.get(job.record.id)
        except Exception:  # a closed or busy file: the listeners hear what is known here
            log.warning("could not read job %s for its listeners", job.record.id)
            record = None
        if record is None or record.status != status:
            record = dataclasses.replace(job.record, status=status, done=job.done, best=job.best)
        with job.telling:
            if job.record.status not in ACTIVE:
                return  # its end has been told already
            job.record = record
            self._tell(job, record)

    def _tell_progress(self, job: _Active) -> None:
        """Tell the listeners the job's progress if it moved since they last heard."""
        with job.telling:
            progress = (job.done, job.best)
            if job.record.status != "running" or progress == job.told:
                return
            job.told = progress
            self._tell(job, dataclasses.replace(job.record, done=job.done, best=job.best))

    def _tell(self, job: _Active, record: JobRecord) -> None:
        """Call each listener with ``record`` (holding ``job.telling``, so calls keep order)."""
        with self._lock:
            listeners = list(job.listeners)
        for listener in listeners:
            try:
                listener(record)
            except Exception:  # a listener's bug must not stop the job or the others
                log.exception("a listener of job %s failed; it is unsubscribed", record.id)
                with self._lock:
                    if listener in job.listeners:
                        job.listeners.remove(listener)

    def _beat_loop(self) -> None:
        while not self._closing.wait(BEAT):
            with self._lock:
                jobs = list(self._active.values())
            for job in jobs:
                if self._overran(job):
                    job.overran = True
                    job.cancel.set()
                try:
                    if self.store.beat(job.record.id, job.done, job.best):
                        job.cancel.set()
                except Exception:  # a busy or closed file: try again next beat
                    log.warning("could not record the progress of job %s", job.record.id)
                    continue
                self._tell_progress(job)
