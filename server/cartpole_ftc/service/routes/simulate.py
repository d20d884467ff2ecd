"""``POST /api/simulate``: one run, as JSON or as CSV."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Body, Query, Response

from cartpole_ftc.export import result_to_csv
from cartpole_ftc.results import simulate
from cartpole_ftc.schema import SimulationRequest, SimulationResult
from cartpole_ftc.service import examples
from cartpole_ftc.service.deps import Client, Pool
from cartpole_ftc.service.json_body import JSONRoute
from cartpole_ftc.service.openapi import BUSY, NOT_JSON, TOO_LARGE

router = APIRouter(prefix="/api", tags=["simulate"], route_class=JSONRoute)

Format = Literal["json", "csv"]
FormatQuery = Annotated[
    Format,
    Query(
        alias="format",
        description="json: the result; csv: its trajectory as CSV",
        openapi_examples=examples.FORMAT,
    ),
]
RequestBody = Annotated[SimulationRequest, Body(openapi_examples=examples.SIMULATE)]
MEDIA_TYPES = {"json": "application/json", "csv": "text/csv; charset=utf-8"}
CSV_RESPONSE = {
    "description": "with ?format=csv: a # block of metadata (status, version, metrics, the "
    "request), a header row of the trajectory's columns, one row per output sample",
    "content": {"text/csv": {"schema": {"type": "string"}}},
}


@router.post(
    "/simulate",
    response_model=SimulationResult,
    responses={200: CSV_RESPONSE, **BUSY, **TOO_LARGE, **NOT_JSON},
)
async def simulate_run(
    request: RequestBody,
    pool: Pool,
    client: Client,
    fmt: FormatQuery = "json",
) -> Response:
    """Run one simulation (a preset name alone is a valid body) and return its result."""
    text = await pool.run(client, render, request, fmt)
    headers = {"Content-Disposition": 'attachment; filename="run.csv"'} if fmt == "csv" else {}
    return Response(text, media_type=MEDIA_TYPES[fmt], headers=headers)


def render(request: SimulationRequest, fmt: Format) -> str:
    """Simulate and encode, on a worker: a 2,000,000-step run is not for the event loop."""
    result = simulate(request)
    return result_to_csv(result) if fmt == "csv" else result.model_dump_json()
