"""The messages of ``WS /api/stream``, both ways, as JSON text.

Client → server (validated here; a bad one is answered with an ``error`` message)::

    {"type": "start", "request": {...}, "speed": 1.0}   start a run (replaces the current one)
    {"type": "pause"}  {"type": "resume"}               freeze or resume simulated time
    {"type": "speed", "value": 4}                       simulated seconds per wall second
    {"type": "stop"}                                    end the current run

Server → client::

    {"type": "meta", "request": resolved, "columns": [...], "samples": n, "t_end": s}
    {"type": "frames", "t": [...], "x": [...], ...}      samples in column form, in order
    {"type": "done", "status": ..., "reason": ..., "metrics": {...}}
    {"type": "stopped"}                                 the run was ended by ``stop``
    {"type": "error", "detail": [{"loc", "msg", "type"}, ...]}

``speed`` 0 means as fast as possible. Numbers are never NaN or Infinity: z values outside
the normal form's domain are null.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, TypeAdapter, ValidationError
from pydantic_core import to_json

from cartpole_ftc.results import metrics_of, trajectory_of
from cartpole_ftc.schema import SimulationRequest, Strict
from cartpole_ftc.service.errors import detail
from cartpole_ftc.settings import get_settings
from cartpole_ftc.simulator import Run

MAX_SPEED = 1000.0  # simulated seconds per wall second
# A start message with a full request is about 1 kB; uvicorn closes a socket sending more
# than this, and the check here holds wherever else the protocol is served.
MAX_MESSAGE_CHARS = get_settings().max_message_bytes

Speed = Annotated[
    float, Field(ge=0, le=MAX_SPEED, description="simulated s per wall s; 0: as fast as possible")
]


class Start(Strict):
    """Start a run, replacing the current one."""

    type: Literal["start"]
    request: SimulationRequest = Field(default_factory=SimulationRequest)
    speed: Speed = 1.0


class Pause(Strict):
    """Freeze simulated time; no frames are sent until ``resume``."""

    type: Literal["pause"]


class Resume(Strict):
    """Let simulated time run again."""

    type: Literal["resume"]


class SetSpeed(Strict):
    """Change the pace of the current run."""

    type: Literal["speed"]
    value: Speed


class Stop(Strict):
    """End the current run; the server answers ``stopped``."""

    type: Literal["stop"]


Command = Start | Pause | Resume | SetSpeed | Stop
_COMMANDS: TypeAdapter[Command] = TypeAdapter(
    Annotated[Command, Field(discriminator="type")]  # type: ignore[arg-type]
)
_TAGS = {"start", "pause", "resume", "speed", "stop"}


class BadMessageError(Exception):
    """A client message that is not a valid command; ``detail`` says why, field by field."""

    def __init__(self, errors: list[dict[str, Any]]) -> None:
        super().__init__(errors)
        self.detail = detail(errors)


def parse(data: str | bytes) -> Command:
    """The command a client sent; raises BadMessageError naming the field and the rule."""
    if len(data) > MAX_MESSAGE_CHARS:
        limit = f"a message may hold at most {MAX_MESSAGE_CHARS} characters"
        raise BadMessageError([_error((), "too_large", limit)])
    try:
        return _COMMANDS.validate_json(data)
    except ValidationError as error:
        errors = [_relocated(item) for item in error.errors(include_url=False)]
        raise BadMessageError(errors) from None
    except RecursionError:
        raise BadMessageError([_error((), "too_deep", "the message nests too deeply")]) from None


def meta(request: SimulationRequest, outcome: Run) -> dict[str, Any]:
    """What a run is: its resolved request, the frames' columns, how many samples follow."""
    return {
        "type": "meta",
        "request": request,
        "columns": list(outcome.columns),
        "samples": len(outcome.samples),
        "t_end": float(outcome.samples[-1, 0]),
    }


def frames(rows: np.ndarray, names: tuple[str, ...] | None = None) -> dict[str, Any]:
    """Consecutive samples in column form; ``names`` are their columns (a cart–pole's by
    their number if None)."""
    columns = dict(trajectory_of(rows, names))
    return {"type": "frames", **{name: v for name, v in columns.items() if v is not None}}


def done(outcome: Run) -> dict[str, Any]:
    """How the run ended."""
    return {
        "type": "done",
        "status": outcome.status,
        "reason": outcome.reason,
        "metrics": metrics_of(outcome),
    }


def stopped() -> dict[str, Any]:
    """The acknowledgement of ``stop``."""
    return {"type": "stopped"}


def error(errors: list[dict[str, Any]]) -> dict[str, Any]:
    """A refusal, in the same shape as the REST API's 422 detail."""
    return {"type": "error", "detail": errors}


def encode(message: dict[str, Any]) -> str:
    """A message as JSON text; a non-finite number would become null, never NaN."""
    return to_json(message, inf_nan_mode="null").decode()


def _relocated(item: Any) -> dict[str, Any]:
    # The discriminated union puts the command's tag first in the location: drop it, so a
    # location reads as the message's own field path (request, controller, beta).
    loc = tuple(item["loc"])
    if loc and loc[0] in _TAGS:
        loc = loc[1:]
    elif item["type"] in {"union_tag_invalid", "union_tag_not_found"}:
        loc = ("type",)
    return {**item, "loc": loc}


def _error(loc: tuple[str, ...], kind: str, message: str) -> dict[str, Any]:
    return {"type": kind, "loc": loc, "msg": message}
