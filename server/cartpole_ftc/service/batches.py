"""A batch on the worker pool: plan it, run it in chunks, encode the answer, all off the loop.

A batch is one job of the pool. Its runs are validated on a worker (``BatchRequest.expand``,
about 50 µs a run), checked against what a batch may cost (``max_batch_steps`` control
periods in all, ``max_batch_samples`` returned samples when trajectories are asked for),
then run in chunks of about :data:`CHUNK_STEPS` control periods, at most one chunk per
worker at a time, so single runs arriving meanwhile wait for a chunk, not for the batch.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from concurrent.futures import Executor, Future
from functools import partial
from typing import Any

from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError

from cartpole_ftc.batch import BatchRequest, BatchResult, Overrides, RunSummary, evaluate_planned
from cartpole_ftc.executors.chunks import CHUNK_STEPS, chunked
from cartpole_ftc.schema import SimulationRequest, field_error
from cartpole_ftc.service.errors import body_errors
from cartpole_ftc.service.jobs import JobPool
from cartpole_ftc.settings import Settings

Planned = list[tuple[Overrides, SimulationRequest]]


async def run_batch(batch: BatchRequest, jobs: JobPool, limits: Settings) -> str:
    """The batch's result as JSON text; RequestValidationError (422) if a run is invalid."""
    async with jobs.job() as job:
        planned = await job.call(plan, batch, limits)
        evaluate = partial(evaluate_chunk, batch=batch)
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


def check_cost(batch: BatchRequest, planned: Planned, limits: Settings) -> None:
    """Raise ValidationError if the runs, together, are more work than a batch may be."""
    steps = sum(request.control_steps for _, request in planned)
    if steps > limits.max_batch_steps:
        _refuse(
            "grid" if batch.grid else "runs",
            "too_many_steps",
            f"the runs add up to {steps} control steps; a batch may have at most "
            f"{limits.max_batch_steps} (fewer runs, shorter durations or a longer control_period)",
            steps,
        )
    if batch.include_trajectories:
        samples = sum(math.ceil(r.control_steps / r.steps_per_output) + 1 for _, r in planned)
        if samples > limits.max_batch_samples:
            _refuse(
                "include_trajectories",
                "too_many_samples",
                f"the trajectories would hold {samples} samples; a batch may return at most "
                f"{limits.max_batch_samples} (fewer runs or a longer output_period)",
                samples,
            )


def chunks(planned: Planned, steps: int = CHUNK_STEPS) -> Iterator[Planned]:
    """Consecutive runs grouped into chunks of at least ``steps`` control periods (the last
    may hold fewer)."""
    return chunked(planned, lambda item: item[1].control_steps, steps)


def evaluate_chunk(chunk: Planned, batch: BatchRequest) -> list[RunSummary]:
    """Run one chunk on the calling worker thread."""
    return evaluate_planned(chunk, batch, executor=_INLINE)


def encode(summaries: Sequence[RunSummary]) -> str:
    """The batch's answer as JSON (NaN cannot occur: the core's numbers are finite)."""
    return BatchResult(count=len(summaries), runs=list(summaries)).model_dump_json()


class _InlineExecutor(Executor):
    """Runs each call at once on the calling thread: a chunk is already on a worker."""

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as error:
            future.set_exception(error)
        return future


_INLINE = _InlineExecutor()


def _refuse(field: str, kind: str, message: str, value: Any) -> None:
    raise ValidationError.from_exception_data(
        "BatchRequest", [field_error((field,), kind, message, value)]
    )
