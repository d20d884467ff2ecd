"""A job started from the page: Run and Cancel buttons, a progress bar and a status line.

The job goes through the app's background jobs (:class:`~cartpole_ftc.service.background.
JobService`), like one posted to ``/api/jobs``: it is listed there, runs on the same
workers, and its result is kept. A watcher thread follows its progress in the store a few
times a second and, once it is done, hands the result's JSON text to ``on_result``.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from typing import Any

from pydantic import ValidationError
from viser import GuiApi

from cartpole_ftc.jobs.store import ACTIVE
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer.events import from_user

log = logging.getLogger(__name__)
WATCH_PERIOD = 0.2  # s between looks at the job's progress


class JobControl:
    """Run, Cancel, a progress bar and a status line for one kind of job of one tab."""

    def __init__(
        self,
        gui: GuiApi,
        jobs: JobService,
        client: str,
        label: str,
        make_spec: Callable[[], Any],
        on_result: Callable[[str], None],
    ) -> None:
        self.jobs = jobs
        self.client = client
        self.make_spec = make_spec
        self.on_result = on_result
        self.job_id: str | None = None
        self.closed = threading.Event()
        self.run_button = gui.add_button(label)
        self.cancel_button = gui.add_button("Cancel", disabled=True, color="red")
        self.bar = gui.add_progress_bar(0.0, animated=False)
        self.status = gui.add_markdown("")
        self.run_button.on_click(from_user(lambda _: self.start()))
        self.cancel_button.on_click(from_user(lambda _: self.cancel()))

    def start(self) -> None:
        """Validate the spec, queue the job and follow it."""
        try:
            spec = self.make_spec()
            work = spec.prepare(self.jobs.limits)
        except ValidationError as error:
            self.status.content = "Refused: " + "; ".join(
                f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in error.errors()[:3]
            )
            return
        except ValueError as error:
            self.status.content = f"Refused: {error}"
            return
        try:
            record = self.jobs.runner.submit(
                spec.kind, spec.model_dump_json(by_alias=True), work, self.client
            )
        except Exception as error:  # the queue is full: say so and which limit
            self.status.content = f"Not started: {error}"
            return
        self.job_id = record.id
        self.bar.value = 0.0
        self.bar.animated = True
        self.run_button.disabled = True
        self.cancel_button.disabled = False
        self.status.content = f"Queued: {record.total} runs."
        threading.Thread(target=self._watch, args=(record.id,), daemon=True).start()

    def cancel(self) -> None:
        """Stop the job that is running."""
        if self.job_id is not None:
            self.jobs.runner.cancel(self.job_id)

    def close(self) -> None:
        """The tab has gone: stop its job and the watcher."""
        self.closed.set()
        self.cancel()

    def _watch(self, job_id: str) -> None:
        while not self.closed.is_set():
            record = self.jobs.store.get(job_id)
            if record is None:
                return
            percent = 100.0 * record.done / max(1, record.total)
            self.bar.value = min(100.0, percent)
            if record.status not in ACTIVE:
                self._ended(record.status, job_id, record.elapsed, record.error)
                return
            self.status.content = (
                f"{record.status.capitalize()}: {record.done} of {record.total} runs."
            )
            time.sleep(WATCH_PERIOD)

    def _ended(self, status: str, job_id: str, elapsed: float, error: str | None) -> None:
        self.bar.animated = False
        self.run_button.disabled = False
        self.cancel_button.disabled = True
        self.job_id = None
        if status != "done":
            self.status.content = f"{status.capitalize()}." + (f" {error}" if error else "")
            return
        self.bar.value = 100.0
        self.status.content = f"Done in {elapsed:.1f} s."
        result = self.jobs.store.result(job_id)
        if result is not None:
            try:
                self.on_result(result)
            except Exception:  # a drawing failure must not leave the panel stuck
                log.exception("showing the result of job %s failed", job_id)
