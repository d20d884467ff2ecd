"""A batch on the worker pool: plan it, run it in chunks, encode the answer, all off the loop.

A batch is one job of its client in the fair pool. Its runs are validated on a worker
(``BatchRequest.expand``, about 50 µs a run), checked against what a batch may cost
(``max_batch_steps`` control periods in all, ``max_batch_samples`` returned samples when
trajectories are asked for), then run in chunks of about :data:`CHUNK_STEPS` control
periods, at most one chunk per worker at a time, so other clients' work waits for a chunk,
not for the batch. Each chunk is encoded to JSON on its worker. A batch of summaries is
answered whole; a batch with trajectories (up to ~100 MB of JSON) is streamed chunk by
chunk once its first chunk is done, so the server holds a few chunks of it, not all of it.
"""

from __future__ import annotations

import math
from collections.abc import AsyncIterator, Iterator
from concurrent.futures import Executor, Future
from contextlib import AsyncExitStack
from functools import partial
from typing import Any

from fastapi import Response
from fastapi.exceptions import RequestValidationError
from fastapi.responses import StreamingResponse
from pydantic import ValidationError

from cartpole_ftc.batch import BatchRequest, Overrides, RunSummary, evaluate_planned
from cartpole_ftc.schema import SimulationRequest, field_error
from cartpole_ftc.service.errors import body_errors
from cartpole_ftc.service.pool import FairPool
from cartpole_ftc.settings import Settings

Planned = list[tuple[Overrides, SimulationRequest]]

# Control periods per worker call: about 50 ms of one core, short enough for other jobs to
# interleave with a long batch, long enough that handing chunks over costs nothing.
CHUNK_STEPS = 250_000
CHUNK_SAMPLES = 10_000  # returned samples per worker call: ~2 MB of JSON, ~20 ms to encode
JSON = "application/json"


async def run_batch(batch: BatchRequest, pool: FairPool, client: str, limits: Settings) -> Response:
    """The batch's answer (BatchResult's JSON); RequestValidationError (422) if a run is
    invalid, PoolFullError (503) if the client is busy or the server shuts down before the
    first chunk is done."""
    async with AsyncExitStack() as stack:
        job = await stack.enter_async_context(pool.job(client))
        planned = await job.call(plan, batch, limits)
        evaluate = partial(encode_chunk, batch=batch)
        # With trajectories a chunk is bounded by its samples too: encoding them to JSON
        # costs more than running them, and holds the interpreter while it does.
        limit = CHUNK_SAMPLES if batch.include_trajectories else None
        parts = job.imap(evaluate, chunks(planned, samples=limit), window=pool.workers)
        stack.push_async_callback(parts.aclose)
        head = f'{{"count":{len(planned)},"runs":['
        first = await anext(parts)
        if not batch.include_trajectories:
            rest = [part async for part in parts]
            return Response(head + ",".join([first, *rest]) + "]}", media_type=JSON)
        return _StreamedBatch(_streamed(head, first, parts), stack.pop_all())


async def _streamed(head: str, first: str, parts: AsyncIterator[str]) -> AsyncIterator[str]:
    yield head + first
    async for part in parts:
        yield "," + part
    yield "]}"


class _StreamedBatch(StreamingResponse):
    """A batch's answer sent as its chunks finish; the job ends when the answer does, sent
    or not (a client that leaves cancels the chunks not started)."""

    def __init__(self, content: AsyncIterator[str], job: AsyncExitStack) -> None:
        super().__init__(content, media_type=JSON)
        self._job = job

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        try:
            await super().__call__(scope, receive, send)
        finally:
            await self._job.aclose()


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
        samples = sum(_samples(request) for _, request in planned)
        if samples > limits.max_batch_samples:
            _refuse(
                "include_trajectories",
                "too_many_samples",
                f"the trajectories would hold {samples} samples; a batch may return at most "
                f"{limits.max_batch_samples} (fewer runs or a longer output_period)",
                samples,
            )


def chunks(
    planned: Planned, steps: int = CHUNK_STEPS, samples: int | None = None
) -> Iterator[Planned]:
    """Consecutive runs grouped into chunks of at least ``steps`` control periods, or of
    ``samples`` output samples when given (the last may hold fewer)."""
    chunk: Planned = []
    total, returned = 0, 0
    for item in planned:
        chunk.append(item)
        total += item[1].control_steps
        returned += _samples(item[1])
        if total >= steps or (samples is not None and returned >= samples):
            yield chunk
            chunk, total, returned = [], 0, 0
    if chunk:
        yield chunk


def _samples(request: SimulationRequest) -> int:
    return math.ceil(request.control_steps / request.steps_per_output) + 1


def evaluate_chunk(chunk: Planned, batch: BatchRequest) -> list[RunSummary]:
    """Run one chunk on the calling worker thread."""
    return evaluate_planned(chunk, batch, executor=_INLINE)


def encode_chunk(chunk: Planned, batch: BatchRequest) -> str:
    """Run one chunk and encode its summaries as the JSON items of BatchResult's ``runs``
    (NaN cannot occur: the core's numbers are finite)."""
    return ",".join(summary.model_dump_json() for summary in evaluate_chunk(chunk, batch))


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
