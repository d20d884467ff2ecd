"""``/api/jobs``: long work (batches, maps, Monte Carlo, tuning, sweeps) in the background."""

from __future__ import annotations

from contextlib import aclosing
from typing import Annotated, Any

from fastapi import (
    APIRouter,
    Body,
    HTTPException,
    Path,
    Request,
    Response,
    WebSocket,
    WebSocketDisconnect,
)
from pydantic import Field

from cartpole_ftc.jobs.info import JobInfo
from cartpole_ftc.jobs.specs import JobSpec
from cartpole_ftc.service import examples
from cartpole_ftc.service.deps import Background
from cartpole_ftc.service.json_body import JSONRoute
from cartpole_ftc.service.openapi import BUSY, NOT_FOUND, TOO_LARGE

router = APIRouter(prefix="/api/jobs", tags=["jobs"], route_class=JSONRoute)

JobId = Annotated[str, Path(description="the job's id", openapi_examples=examples.JOB_ID)]


class JobAnswer(JobInfo):
    """A job's report and, once it is done, its result (a BatchResult, MapResult,
    MonteCarloResult, TuneResult or SweepResult, by kind)."""

    result: dict[str, Any] | None = Field(
        description="once done: the result of its kind (BatchResult, MapResult, "
        "MonteCarloResult, TuneResult, SweepResult); null before"
    )


@router.post("", status_code=202, response_model=JobInfo, responses={**BUSY, **TOO_LARGE})
async def submit(
    body: Annotated[JobSpec, Body(openapi_examples=examples.JOBS)],
    jobs: Background,
    request: Request,
) -> JobInfo:
    """Validate a job and queue it; its ``urls`` say where to follow it."""
    client = request.client.host if request.client else ""
    return await jobs.submit(body, client)


@router.get("", response_model=list[JobInfo])
async def listing(jobs: Background) -> list[JobInfo]:
    """The newest jobs first (at most 100), without results."""
    return jobs.listing()


@router.get("/{job_id}", response_model=JobAnswer, responses=NOT_FOUND)
async def report(job_id: JobId, jobs: Background) -> Response:
    """Status, progress and, when done, the result."""
    return Response(jobs.answer(job_id), media_type="application/json")


@router.delete("/{job_id}", response_model=JobInfo, responses=NOT_FOUND)
async def cancel(job_id: JobId, jobs: Background) -> JobInfo:
    """Cancel the job (its CPU work stops within half a second)."""
    return jobs.cancel(job_id)


@router.websocket("/{job_id}/events")
async def events(websocket: WebSocket, job_id: str, jobs: Background) -> None:
    """Push the job's report whenever its progress or status changes, then close."""
    await websocket.accept()
    try:
        async with aclosing(jobs.events(job_id)) as reports:  # a gone client stops following
            async for info in reports:
                await websocket.send_text(info.model_dump_json())
    except HTTPException as error:
        await websocket.send_json({"type": "error", "detail": error.detail})
    except WebSocketDisconnect:
        return
    await websocket.close()
