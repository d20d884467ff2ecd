"""``/api/studies``: the named studies, each one call away as a sweep job."""

from __future__ import annotations

from functools import cache
from typing import Annotated

from fastapi import APIRouter, Body, HTTPException, Path
from fastapi.exceptions import RequestValidationError
from pydantic import Field, ValidationError

from cartpole_ftc.analysis.studies import STUDIES, StudyInfo, info
from cartpole_ftc.batch import BoundedOverrides
from cartpole_ftc.jobs.info import JobTicket
from cartpole_ftc.schema import Strict
from cartpole_ftc.service import examples
from cartpole_ftc.service.deps import Background, Client
from cartpole_ftc.service.errors import body_errors
from cartpole_ftc.service.json_body import JSONRoute
from cartpole_ftc.service.openapi import BUSY, NOT_FOUND

router = APIRouter(prefix="/api/studies", tags=["studies"], route_class=JSONRoute)

StudyName = Annotated[
    str,
    Path(
        description="the study's name, as GET /api/studies lists it",
        openapi_examples=examples.STUDY_NAME,
    ),
]


class StudyChanges(Strict):
    """What to change in the study's base request before it runs."""

    base: BoundedOverrides = Field(
        default_factory=dict,
        description="overrides of the study's base, nested or by field path, e.g. "
        "{'controller.gamma': 1} for the decade ratio of the law as the presets ship it",
    )


@router.get("")
async def listing() -> list[StudyInfo]:
    """Every named study: its sentence, its theory and the sweep it runs."""
    return _listing()


@cache
def _listing() -> list[StudyInfo]:
    return [info(study) for study in STUDIES.values()]


@router.post("/{name}", status_code=202, response_model=JobTicket, responses={**BUSY, **NOT_FOUND})
async def run(
    name: StudyName,
    jobs: Background,
    client: Client,
    changes: Annotated[StudyChanges | None, Body(openapi_examples=examples.STUDY_CHANGES)] = None,
) -> JobTicket:
    """Queue the study as a job of kind sweep; its ``token`` is needed to read it, its
    ``urls`` say where to follow it."""
    study = STUDIES.get(name)
    if study is None:
        raise HTTPException(404, f"no study {name!r}; the studies are {', '.join(STUDIES)}")
    try:
        spec = study.spec(changes.base if changes else None)
    except ValidationError as error:
        raise RequestValidationError(body_errors(error, ("body", "base"))) from None
    return await jobs.submit(spec, client)
