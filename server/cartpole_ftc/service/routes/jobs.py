"""``/api/jobs``: long work (batches, maps, Monte Carlo, tuning, sweeps) in the background,
each job its submitter's (its token in ``X-Job-Token`` or ``?token=``; anyone else gets 404).

The routes that read the job store are plain functions, which FastAPI runs on its worker
threads: a store's write waits for the disk, and a result of hundreds of MB is streamed
from those threads, never from the event loop that answers everyone else."""

from __future__ import annotations

from contextlib import aclosing
from typing import Annotated, Any

from fastapi import (
    APIRouter,
    Body,
    HTTPException,
    Path,
    Response,
    WebSocket,
    WebSocketDisconnect,
)
from fastapi.responses import StreamingResponse
from pydantic import Field

from cartpole_ftc.jobs.info import JobInfo, JobTicket
from cartpole_ftc.jobs.specs import JobSpec
from cartpole_ftc.service import examples
from cartpole_ftc.service.deps import Background, Client, Limits, Owner, Streams
from cartpole_ftc.service.json_body import JSONRoute
from cartpole_ftc.service.openapi import BUSY, JOB_TOO_LARGE, NOT_FOUND
from cartpole_ftc.service.origins import refuse_foreign
from cartpole_ftc.service.streaming import admitted

router = APIRouter(prefix="/api/jobs", tags=["jobs"], route_class=JSONRoute)

JobId = Annotated[str, Path(description="the job's id", openapi_examples=examples.JOB_ID)]


class JobAnswer(JobInfo):
    """A job's report and, once it is done, its result (a BatchResult, MapResult,
    MonteCarloResult, TuneResult or SweepResult, by kind)."""

    result: dict[str, Any] | None = Field(
        description="once done: the result of its kind (BatchResult, MapResult, "
        "MonteCarloResult, TuneResult, SweepResult); null before"
    )


@router.post("", status_code=202, response_model=JobTicket, responses={**BUSY, **JOB_TOO_LARGE})
async def submit(
    body: Annotated[JobSpec, Body(openapi_examples=examples.JOBS)],
    jobs: Background,
    client: Client,
) -> JobTicket:
    """Validate a job and queue it; its ``token`` is needed to read it, its ``urls`` say
    where to follow it."""
    return await jobs.submit(body, client)


@router.get("", response_model=list[JobInfo])
def listing(jobs: Background, caller: Owner) -> list[JobInfo]:
    """The newest of your jobs first (at most 100): those whose tokens you send, and those
    submitted from your address; without results."""
    return jobs.listing(caller)


@router.get("/{job_id}", response_model=JobAnswer, responses=NOT_FOUND)
def report(job_id: JobId, jobs: Background, caller: Owner) -> Response:
    """Status, progress and, when done, the result (the job's token needed)."""
    return StreamingResponse(jobs.answer(job_id, caller), media_type="application/json")


@router.delete("/{job_id}", response_model=JobInfo, responses=NOT_FOUND)
def delete(job_id: JobId, jobs: Background, caller: Owner) -> JobInfo:
    """Cancel the job (its CPU work stops within half a second), or delete it and its result
    once it has ended (the job's token needed)."""
    return jobs.delete(job_id, caller)


@router.websocket("/{job_id}/events")
async def events(
    websocket: WebSocket,
    job_id: str,
    jobs: Background,
    caller: Owner,
    client: Client,
    limits: Limits,
    streams: Streams,
) -> None:
    """Push the job's report whenever its progress or status changes, then close (its token
    as ``?token=``; a page of another origin is refused; one of the client's streams)."""
    if await refuse_foreign(websocket, limits) or not await admitted(websocket, streams, client):
        return
    with streams.holding(websocket, client):
        try:
            async with aclosing(jobs.events(job_id, caller)) as reports:  # a gone client stops
                async for info in reports:
                    await websocket.send_text(info.model_dump_json())
        except HTTPException as error:
            await websocket.send_json({"type": "error", "detail": error.detail})
        except WebSocketDisconnect:
            return
        await websocket.close()
