"""How a job is reported: its status, progress (runs done of total, elapsed and ETA in
seconds, and a search's best so far and standing in words) and where to find it; the same
shape for REST answers and websocket events."""

from __future__ import annotations

import time
from typing import Literal

from pydantic import BaseModel, Field

from cartpole_ftc.analysis.tune import TuneBest, read_standing
from cartpole_ftc.executors import Progress
from cartpole_ftc.jobs.store import JobRecord

Status = Literal["queued", "running", "done", "failed", "cancelled", "interrupted"]


class JobProgress(BaseModel):
    """Runs done of the total, time, and what a search has found so far."""

    done: int = Field(description="runs finished")
    total: int = Field(description="runs in the job")
    fraction: float = Field(description="done / total, 0 to 1")
    elapsed: float = Field(description="seconds the job has run")
    eta: float | None = Field(description="seconds still to go at the rate so far; null if unknown")
    best: TuneBest | None = Field(
        None,
        description="a tune job's best feasible controller so far (β, ℓ, γ) and its worst-case "
        "objective (s for settling time), kept once the job ends; null for other kinds and "
        "before any candidate met every limit",
    )
    note: str | None = Field(
        None,
        description="a tune job's standing in words: whether the starting gains hold on every "
        "case (e.g. 'the starting gains diverge on 8 of 8 cases; searching for feasible gains') "
        "and, until a candidate meets every limit, how many cases the closest so far holds; "
        "null for other kinds",
    )


class JobInfo(BaseModel):
    """One job, without its result."""

    id: str = Field(description="the job's id, as in /api/jobs/{id}")
    kind: str = Field(description="batch, map, montecarlo, tune or sweep")
    status: Status = Field(description="queued, running, done, failed, cancelled or interrupted")
    progress: JobProgress = Field(
        description="runs done of the total, elapsed time, ETA and a search's best so far"
    )
    created: float = Field(description="when it was submitted, Unix time (s)")
    error: str | None = Field(description="why it failed or was interrupted")
    urls: dict[str, str] = Field(description="'self': this job; 'events': its progress websocket")


class JobTicket(JobInfo):
    """A job just queued: its report and the secret token that reading, cancelling,
    deleting and following it need (header ``X-Job-Token``, or ``?token=`` in a link)."""

    token: str = Field(
        description="the job's secret: send it as X-Job-Token (or ?token=) to read, cancel, "
        "delete or follow the job; it is shown once, here"
    )


def job_info(record: JobRecord) -> JobInfo:
    """The report of a stored job."""
    elapsed = record.elapsed
    progress = Progress(record.total, record.done, started=time.monotonic() - elapsed)
    running = record.status == "running"
    best, note = read_standing(record.best)
    return JobInfo(
        id=record.id,
        kind=record.kind,
        status=record.status,  # type: ignore[arg-type]
        progress=JobProgress(
            done=record.done,
            total=record.total,
            fraction=progress.fraction,
            elapsed=elapsed,
            eta=progress.eta if running else (0.0 if record.status == "done" else None),
            best=best,
            note=note,
        ),
        created=record.created,
        error=record.error,
        urls={"self": f"/api/jobs/{record.id}", "events": f"/api/jobs/{record.id}/events"},
    )
