"""``POST /api/batch``: many variations of one request; status and metrics per run."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request, Response

from cartpole_ftc.batch import BatchRequest, BatchResult
from cartpole_ftc.service import examples
from cartpole_ftc.service.batches import run_batch
from cartpole_ftc.service.deps import Client, Limits, Pool
from cartpole_ftc.service.disconnects import unless_disconnected
from cartpole_ftc.service.json_body import JSONRoute
from cartpole_ftc.service.openapi import BUSY, NOT_JSON, TOO_LARGE

router = APIRouter(prefix="/api", tags=["batch"], route_class=JSONRoute)

Batch = Annotated[BatchRequest, Body(openapi_examples=examples.BATCH)]


@router.post("/batch", response_model=BatchResult, responses={**BUSY, **TOO_LARGE, **NOT_JSON})
async def batch(
    body: Batch, request: Request, pool: Pool, client: Client, limits: Limits
) -> Response:
    """Run a base request with each run's overrides, or over a grid's cartesian product."""
    return await unless_disconnected(request, run_batch(body, pool, client, limits))
