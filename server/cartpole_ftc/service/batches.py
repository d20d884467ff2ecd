"""A batch on the worker pool: plan it, run it in chunks, encode the answer, all off the loop.

A batch is one job of the pool. Its runs are validated on a worker (``BatchRequest.expand``,
about 50 µs a run), checked against what a batch may cost (``max_batch_steps`` control
periods in all, ``max_batch_samples`` returned samples when trajectories are asked for),
then run in chunks of about :data:`~cartpole_ftc.batch.CHUNK_STEPS` control periods, at
most one chunk per worker at a time, so single runs arriving meanwhile wait for a chunk,
not for the batch.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import partial

from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError

from cartpole_ftc.batch import (
    BatchRequest,
    BatchResult,
    Planned,
    RunSummary,
    check_cost,
    chunks,
    evaluate_chunk,
)
from cartpole_ftc.service.errors import body_errors
from cartpole_ftc.service.jobs import JobPool
from cartpole_ftc.settings import Settings


async def run_batch(batch: BatchRequest, jobs: JobPool, limits: Settings) -> str:
    """The batch's result as JSON text; RequestValidationError (422) if a run is invalid."""
    async with jobs.job() as job:
        planned = await job.call(plan, batch, limits)
        evaluate = partial(evaluate_chunk, include_trajectories=batch.include_trajectories)
        parts = await job.map(evaluate, chunks(planned), window=jobs.workers)
        return await job.call(encode, [summary for part in parts for summary in part])


def plan(batch: BatchRequest, limits: Settings) -> Planned:
    """Every run validated and the batch's cost checked; errors are located under ``body``."""
    try:
        planned = batch.expand()
        check_cost(batch, planned, limits)
    except ValidationError as error:
        raise RequestValidationError(body_errors(error)) from None
    return planned


def encode(summaries: Sequence[RunSummary]) -> str:
    """The batch's answer as JSON (NaN cannot occur: the core's numbers are finite)."""
    return BatchResult(count=len(summaries), runs=list(summaries)).model_dump_json()
