"""How the service answers what it cannot do: 422 for bad input, 503 when busy, never a crash.

Every refusal of input has FastAPI's standard shape, ``{"detail": [{"loc", "msg", "type"},
...]}``, with ``loc`` naming the field path from ``body``. Error details echo the offending
input, made JSON-safe (NaN and Infinity become the strings ``"nan"`` and ``"inf"``, deep or
long structures are cut short), so an answer never contains a NaN. An answer lists at most
20 errors, then says how many more there were.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exception_handlers import http_exception_handler
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import ValidationError
from starlette.exceptions import HTTPException
from starlette.routing import Match

from cartpole_ftc.bounds import capped, more_errors_message
from cartpole_ftc.jobs.runner import JobsFullError
from cartpole_ftc.jobs.specs import ResultTooLargeError
from cartpole_ftc.service.pool import PoolFullError

log = logging.getLogger(__name__)

ECHO_DEPTH = 3  # levels of an input echoed back in an error detail
ECHO_ITEMS = 20  # items of a list or object echoed back
ECHO_CHARS = 200  # characters of a string echoed back


def install(app: FastAPI) -> None:
    """Register the service's exception handlers on ``app``."""
    app.add_exception_handler(RequestValidationError, _invalid_request)
    app.add_exception_handler(HTTPException, _http_error)
    app.add_exception_handler(RecursionError, _too_deep)
    app.add_exception_handler(PoolFullError, _busy)
    app.add_exception_handler(JobsFullError, _busy)
    app.add_exception_handler(ResultTooLargeError, _too_large)
    app.add_exception_handler(Exception, _internal)


def body_errors(error: ValidationError, prefix: tuple[str | int, ...] = ("body",)) -> list[dict]:
    """The errors of a ValidationError raised past FastAPI's own parsing, located under ``body``."""
    return [
        {**item, "loc": (*prefix, *item["loc"])}
        for item in error.errors(include_url=False, include_context=True)
    ]


def detail(errors: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Validation errors as JSON-safe ``{loc, msg, type[, input][, ctx]}`` dictionaries, at
    most :data:`~cartpole_ftc.bounds.MAX_ERRORS` of them, then one ``more_errors`` item
    saying how many were left out."""
    shown, more = capped(errors)
    out = []
    for error in shown:
        item = {
            "type": str(error.get("type", "value_error")),
            "loc": [part if isinstance(part, int) else str(part) for part in error.get("loc", ())],
            "msg": str(error.get("msg", "")),
        }
        for key in ("input", "ctx"):
            if key in error:
                item[key] = echo(error[key])
        out.append(item)
    if more:
        out.append({"type": "more_errors", "loc": [], "msg": more_errors_message(more)})
    return out


def refusal(status_code: int, loc: tuple[str, ...], kind: str, message: str) -> JSONResponse:
    """A one-error answer in the standard shape."""
    errors = [{"type": kind, "loc": loc, "msg": message}]
    return JSONResponse({"detail": detail(errors)}, status_code=status_code)


def echo(value: Any, depth: int = 0) -> Any:
    """``value`` made JSON-safe and short, for echoing back in an error detail."""
    if value is None or isinstance(value, bool | int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, str):
        return value if len(value) <= ECHO_CHARS else value[:ECHO_CHARS] + "…"
    if depth >= ECHO_DEPTH:
        return "…"
    if isinstance(value, Mapping):
        items = list(value.items())[:ECHO_ITEMS]
        return {str(key): echo(item, depth + 1) for key, item in items}
    if isinstance(value, list | tuple):
        return [echo(item, depth + 1) for item in value[:ECHO_ITEMS]]
    return echo(str(value), depth)


async def _invalid_request(request: Request, exc: RequestValidationError) -> JSONResponse:
    errors = exc.errors()
    sent = request.headers.get("content-type")
    unread = [e for e in errors if tuple(e.get("loc", ())) == ("body",) and e["type"] != "missing"]
    if unread and not is_json(sent):
        # Without the JSON media type the body was read as bytes, not parsed: say why.
        got = f"{sent!r}" if sent else "none"
        message = f"the body must be JSON sent with Content-Type: application/json (got {got})"
        return refusal(415, ("header", "content-type"), "unsupported_media_type", message)
    return JSONResponse({"detail": detail(errors)}, status_code=422)


def is_json(content_type: str | None) -> bool:
    """Whether a Content-Type header names JSON (application/json or application/*+json)."""
    media = (content_type or "").split(";")[0].strip().lower()
    return media == "application/json" or (
        media.startswith("application/") and media.endswith("+json")
    )


async def _http_error(request: Request, exc: HTTPException) -> Any:
    # FastAPI answers 400 when the body is JSON it cannot decode into Python (an integer of
    # more than 4,300 digits, nesting deeper than the decoder's recursion limit): that is
    # bad input like any other, so it gets the same 422 as malformed JSON.
    if exc.status_code == 400 and isinstance(exc.__cause__, ValueError | RecursionError):
        message = f"the body is not usable JSON: {exc.__cause__}"
        return refusal(422, ("body",), "json_invalid", message)
    if exc.status_code == 405:  # Starlette names only the first route of the path in Allow
        exc.headers = {"Allow": ", ".join(_allowed_methods(request))}
    return await http_exception_handler(request, exc)


def _allowed_methods(request: Request) -> list[str]:
    methods: set[str] = set()
    for route in request.app.router.routes:
        match, _ = route.matches({**request.scope, "method": "GET"})
        if match != Match.NONE and getattr(route, "methods", None):
            methods |= route.methods
    return sorted(methods)


async def _too_deep(_: Request, exc: RecursionError) -> JSONResponse:
    return refusal(422, ("body",), "too_deep", "the body is nested too deeply to process")


async def _busy(_: Request, exc: PoolFullError | JobsFullError) -> JSONResponse:
    response = refusal(503, (), "busy", str(exc))
    response.headers["Retry-After"] = str(exc.retry_after)
    return response


async def _too_large(_: Request, exc: ResultTooLargeError) -> JSONResponse:
    return refusal(413, (), "result_too_large", str(exc))


async def _internal(request: Request, exc: Exception) -> JSONResponse:
    log.exception("unexpected error answering %s %s", request.method, request.url.path)
    return refusal(500, (), "internal_error", "the server failed to answer; this is a bug")
