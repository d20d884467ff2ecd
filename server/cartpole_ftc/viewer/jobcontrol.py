"""A job started from the page: Run and Cancel buttons, a progress bar and a status line.

The job goes through the app's one door into jobs,
:meth:`~cartpole_ftc.service.background.JobService.submit_from_thread`, as one posted to
``/api/jobs`` does: prepared in the same place, refused with the same errors and limits,
listed there, run on the same workers, its result kept. Neither the tab nor the runner waits
for the other, and the widgets are written on the tab's own thread, in its event lane
(:mod:`.events`), in order with its clicks: the service's answer (queued, or why not) is
handed to the lane when it comes; the job's progress arrives by callback, the runner telling
the control's listener on the runner's own thread, and the listener only keeps the record and
queues one redraw in the lane (a redraw already waiting stands for it). Once the job is done,
its result's JSON text goes to ``on_result``; ``on_progress`` hears every report drawn (a
panel's own lines).

The job is the tab's: queued as the client ``page:<tab>``, its token kept by the control
alone (never shown), so no REST caller, nor another tab, can read or cancel it.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any

from pydantic import ValidationError
from viser import GuiApi

from cartpole_ftc.jobs.info import JobInfo, JobProgress, JobTicket, job_info
from cartpole_ftc.jobs.owner import Caller
from cartpole_ftc.jobs.store import ACTIVE, JobRecord
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer.events import LANES, from_user

log = logging.getLogger(__name__)
SHOWN_ERRORS = 3  # refusals listed in the status line


def unavailable_for(system: str, what: str) -> str | None:
    """Why a panel's job (``what``) is not offered on the page for ``system``'s settings:
    the panels' inputs are the cart–pole's (its fields, its axes), so for the inertia wheel
    they are disabled rather than left to fail; None for the cart–pole."""
    if system != "inertia_wheel":
        return None
    return (
        f"*The {what} is not on the page for the inertia-wheel pendulum yet:* run it over the "
        'REST API or the CLI with `"system": "inertia_wheel"`.'
    )


def page_client(tab: int) -> str:
    """The client a tab's jobs are queued as (the pool's fair share, the job's owner)."""
    return f"page:{tab}"


def refusal(error: ValueError) -> str:
    """Why a spec was refused: its first few fields and rules, or the error's words."""
    if isinstance(error, ValidationError):
        return "Refused: " + "; ".join(
            f"{'.'.join(map(str, e['loc']))}: {e['msg']}" if e["loc"] else e["msg"]
            for e in error.errors()[:SHOWN_ERRORS]
        )
    return f"Refused: {error}"


def progress_line(progress: JobProgress) -> str:
    """Runs done of the total, time so far and to go (s)."""
    words = f"{progress.done:,} of {progress.total:,} runs, {progress.elapsed:.0f} s"
    if progress.eta is not None:
        words += f", about {progress.eta:.0f} s to go"
    return words + "."


def ended_line(what: str, info: JobInfo) -> str:
    """How a job ended: ``Done in 3.2 s.``, ``Map cancelled.``, ``Search failed: …``."""
    if info.status == "done":
        return f"Done in {info.progress.elapsed:.1f} s."
    return f"{what} {info.status}" + (f": {info.error}" if info.error else ".")


class JobControl:
    """Run, Cancel, a progress bar and a status line for one kind of job of one tab
    (``tab``: its viser client id); ``what`` names the job in the status line."""

    def __init__(
        self,
        gui: GuiApi,
        jobs: JobService,
        tab: int,
        label: str,
        make_spec: Callable[[], Any],
        on_result: Callable[[str], None],
        *,
        what: str = "Job",
        hint: str | None = None,
        on_progress: Callable[[JobInfo], None] | None = None,
    ) -> None:
        self.jobs = jobs
        self.tab = tab
        self.client = page_client(tab)
        self.make_spec = make_spec
        self.on_result = on_result
        self.on_progress = on_progress
        self.what = what
        self.job_id: str | None = None
        self.caller = Caller(self.client)  # with the token of the job being followed
        self.closed = False
        self._latest: JobRecord | None = None  # the newest record the runner told
        self.unavailable: str | None = None  # why the job is not offered for the settings
        self.run_button = gui.add_button(label, hint=hint)
        self.cancel_button = gui.add_button("Cancel", disabled=True, color="red")
        self.bar = gui.add_progress_bar(0.0, animated=False)
        self.status = gui.add_markdown("")
        self.run_button.on_click(from_user(lambda _: self.start()))
        self.cancel_button.on_click(from_user(lambda _: self.cancel()))

    def offer(self, unavailable: str | None) -> None:
        """Offer the job for the tab's settings, or say why it is not to be had for them
        (``unavailable``), its Run disabled meanwhile; a job under way is left alone."""
        if self.job_id is not None or self.closed:
            return
        refused = unavailable is not None
        if self.run_button.disabled != refused:
            self.run_button.disabled = refused
        if refused:
            self.status.content = unavailable
        elif self.status.content == self.unavailable:
            self.status.content = ""
        self.unavailable = unavailable

    def start(self) -> None:
        """Make the spec and submit it through the job service; the answer (the job queued,
        or why not) is drawn in the tab's lane once the job has been prepared."""
        if self.job_id is not None or self.closed or self.unavailable is not None:
            return
        try:
            spec = self.make_spec()
        except ValueError as error:  # pydantic's ValidationError is a ValueError
            self.status.content = refusal(error)
            return
        self.run_button.disabled = True
        self.status.content = "Preparing…"
        try:
            answer = self.jobs.submit_from_thread(spec, self.client, self._heard)
        except Exception as error:  # the app is shutting down
            self._idle(f"Not started: {error}")
            return
        answer.add_done_callback(lambda done: LANES.submit(self.tab, self._accepted, done))

    def _accepted(self, answer: Future[JobTicket]) -> None:
        """The job service has answered: follow the job, or say why it was not queued."""
        try:
            info = answer.result()
        except ValidationError as error:
            self._idle(refusal(error))
            return
        except Exception as error:  # the client's or the app's queue is full: which limit
            self._idle(f"Not started: {error}")
            return
        caller = Caller(self.client, (info.token,))
        if self.closed:  # the tab went while the job was being prepared
            self.jobs.unfollow(info.id, self._heard)
            self.jobs.cancel(info.id, caller)
            return
        self.job_id = info.id
        self.caller = caller
        self.bar.value = 0.0
        self.bar.animated = True
        self.cancel_button.disabled = False
        self.status.content = f"Queued: {info.progress.total:,} runs."
        self._progress(info)
        self._show()  # what the runner may have told while the answer was on its way

    def cancel(self) -> None:
        """Stop the job that is running (its end arrives as any other change)."""
        if self.job_id is not None:
            self.jobs.cancel(self.job_id, self.caller)

    def close(self) -> None:
        """The tab has gone: stop its job and hear nothing more of it."""
        self.closed = True
        job_id = self.job_id
        if job_id is not None:
            self.jobs.unfollow(job_id, self._heard)
            self.jobs.cancel(job_id, self.caller)

    def _heard(self, record: JobRecord) -> None:
        """The runner's listener (on its thread): keep the record, redraw in the tab's lane."""
        self._latest = record
        LANES.submit(self.tab, self._show, key=self)

    def _show(self) -> None:
        """Draw the newest record told of the job being followed."""
        record = self._latest
        if self.closed or record is None or record.id != self.job_id:
            return
        info = job_info(record)
        self.bar.value = round(100.0 * info.progress.fraction, 1)
        if record.status in ACTIVE:
            if record.status == "running":
                self.status.content = progress_line(info.progress)
            self._progress(info)
            return
        self._idle(ended_line(self.what, info))
        self._progress(info)
        if record.status == "done":
            self.bar.value = 100.0
            self._result(record.id)

    def _idle(self, line: str) -> None:
        """No job any more: Run again, no Cancel, ``line`` in the status."""
        self.job_id = None
        self.bar.animated = False
        self.run_button.disabled = False
        self.cancel_button.disabled = True
        self.status.content = line

    def _progress(self, info: JobInfo) -> None:
        if self.on_progress is not None:
            self.on_progress(info)

    def _result(self, job_id: str) -> None:
        text = self.jobs.result(job_id, self.caller)
        if text is None:
            return
        try:
            self.on_result(text)
        except Exception:  # a drawing failure must not leave the panel stuck
            log.exception("showing the result of job %s failed", job_id)
