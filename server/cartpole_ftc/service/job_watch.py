"""The store watched for the jobs another process runs: one poller for every events socket.

A job run by this process tells its events websockets of each change itself (the runner's
listeners). A job another process runs (a page process's, or another worker's) can only be
seen in the shared store; rather than each socket reading the store on its own, one task
reads every watched job in one query each :attr:`JobWatch.period` s, off the event loop,
and hands each socket the newest record of its job (a socket slower than the period misses
the records in between, never the last). The task runs while anyone watches.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging

from cartpole_ftc.jobs.store import JobRecord, JobStore

log = logging.getLogger(__name__)

Latest = asyncio.Queue  # of JobRecord | None: the newest record of a job (None: it is gone)


class JobWatch:
    """The jobs of ``store`` that sockets watch, read every ``period`` s by one task (made
    and used on one event loop)."""

    def __init__(self, store: JobStore, period: float) -> None:
        self.store = store
        self.period = period
        self.reads = 0  # store reads made, one per period whoever watches
        self._watchers: dict[str, set[Latest]] = {}
        self._task: asyncio.Task | None = None

    def watch(self, job_id: str) -> Latest:
        """A queue that will hold the job's newest record after each read."""
        latest: Latest = asyncio.Queue(maxsize=1)
        self._watchers.setdefault(job_id, set()).add(latest)
        if self._task is None or self._task.done():
            self._task = asyncio.get_running_loop().create_task(self._poll())
        return latest

    def unwatch(self, job_id: str, latest: Latest) -> None:
        """Hand ``latest`` nothing more."""
        watchers = self._watchers.get(job_id)
        if watchers is not None:
            watchers.discard(latest)
            if not watchers:
                del self._watchers[job_id]

    def close(self) -> None:
        """Stop reading."""
        if self._task is not None:
            self._task.cancel()

    async def _poll(self) -> None:
        while self._watchers:
            await asyncio.sleep(self.period)
            ids = list(self._watchers)
            try:
                records = await asyncio.to_thread(self.store.get_many, ids)
            except Exception:  # a busy or closed file: try again next period
                log.warning("could not read the watched jobs", exc_info=True)
                continue
            self.reads += 1
            for job_id in ids:
                for latest in self._watchers.get(job_id, ()):
                    _replace(latest, records.get(job_id))


def _replace(latest: Latest, record: JobRecord | None) -> None:
    """Put ``record`` in ``latest``, in place of one not taken yet."""
    with contextlib.suppress(asyncio.QueueEmpty):
        latest.get_nowait()
    latest.put_nowait(record)
