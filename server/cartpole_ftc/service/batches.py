"""A batch on the worker pool: plan it, run it in chunks, encode the answer, all off the loop.

A batch is one bulk job of its client in the fair pool (see :mod:`.pool`), so its calls run
in the bulk process (:mod:`.bulk_process`), off this process's interpreter. Its runs are
first validated there (``BatchRequest.expand``, about 80 µs a run, :data:`PLAN_RUNS`
a call), keeping of each only its cost, which is checked against what a batch may cost
(``max_batch_steps`` control periods in all, ``max_batch_samples`` returned samples when
trajectories are asked for).
Then it runs in chunks of about :data:`~cartpole_ftc.batch.CHUNK_STEPS` control periods (or
:data:`~cartpole_ftc.batch.CHUNK_SAMPLES` samples of trajectories), at most one chunk per
worker at a time, so other clients' work waits for a chunk, not for the batch. Each chunk
validates its runs again, runs them and encodes them to JSON on its worker: a batch holds
its runs' costs (a few bytes each) and a few chunks, never all its validated requests
(about 5 kB each, 50 MB for 10,000 runs, and a client may have ten batches at once). A
batch of summaries is answered whole; a batch with trajectories (up to ~100 MB of JSON) is
streamed chunk by chunk once its first chunk is done.
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import AsyncExitStack
from functools import partial
from typing import Any

from fastapi import Response
from fastapi.exceptions import RequestValidationError
from fastapi.responses import StreamingResponse
from pydantic import ValidationError

from cartpole_ftc.batch import (
    CHUNK_SAMPLES,
    BatchRequest,
    RunCost,
    check_cost,
    encode_span,
    span_costs,
    spans,
)
from cartpole_ftc.service.bulk_process import Packed, call_packed
from cartpole_ftc.service.errors import body_errors
from cartpole_ftc.service.pool import FairPool
from cartpole_ftc.settings import Settings

JSON = "application/json"
# Runs validated per worker call: about 25 ms (50 µs a run), so that validating a batch of
# 10,000 runs does not hold a worker, and the interpreter, for half a second at once.
PLAN_RUNS = 500


async def run_batch(batch: BatchRequest, pool: FairPool, client: str, limits: Settings) -> Response:
    """The batch's answer (BatchResult's JSON); RequestValidationError (422) if a run is
    invalid, PoolFullError (503) if the client is busy or the server shuts down before the
    first chunk is done."""
    async with AsyncExitStack() as stack:
        job = await stack.enter_async_context(pool.job(client, bulk=True))
        costs: list[RunCost] = []
        packed = Packed(batch)  # sent to the bulk process with every call
        try:
            for start in range(0, batch.count, PLAN_RUNS):
                costs += await job.call(call_packed, span_costs, packed, start, start + PLAN_RUNS)
            check_cost(batch, costs, limits)  # a sum over the costs: ~1 ms for 10,000 runs
        except ValidationError as error:
            raise RequestValidationError(body_errors(error)) from None
        evaluate = partial(call_packed, encode_span, packed)
        # With trajectories a chunk is bounded by its samples too: encoding them to JSON
        # costs more than running them, and holds the interpreter while it does.
        limit = CHUNK_SAMPLES if batch.include_trajectories else None
        parts = job.imap(evaluate, spans(costs, samples=limit), window=pool.workers)
        stack.push_async_callback(parts.aclose)
        head = f'{{"count":{len(costs)},"runs":['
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
