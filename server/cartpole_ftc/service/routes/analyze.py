"""``POST /api/analyze/gains``: the gain check of a request, computed on the worker pool."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Response
from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError

from cartpole_ftc.analysis.gains import GainCheck, check
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.service import examples
from cartpole_ftc.service.deps import Client, Pool
from cartpole_ftc.service.errors import body_errors
from cartpole_ftc.service.json_body import JSONRoute
from cartpole_ftc.service.openapi import BUSY, TOO_LARGE

router = APIRouter(prefix="/api/analyze", tags=["analyze"], route_class=JSONRoute)


@router.post("/gains", response_model=GainCheck, responses={**BUSY, **TOO_LARGE})
async def gains(
    request: Annotated[SimulationRequest, Body(openapi_examples=examples.GAINS)],
    pool: Pool,
    client: Client,
) -> Response:
    """Check an api request's gains: the ideal chain's Routh–Hurwitz conditions, the
    cart–pole's linear limit (nominal model, and true plant if it differs), a probe of the
    real loop near the set-point. The body is the same as for /api/simulate."""
    return Response(await pool.run(client, checked, request), media_type="application/json")


def checked(request: SimulationRequest) -> str:
    """The check as JSON, on a worker (its probe runs the loop four times)."""
    try:
        return check(request).model_dump_json()
    except ValidationError as error:
        raise RequestValidationError(body_errors(error)) from None
