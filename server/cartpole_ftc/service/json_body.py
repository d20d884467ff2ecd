"""Request bodies decoded by msgspec: five times faster than the standard library's json.

A route's body is decoded on the event loop before the route runs, and json.loads holds
the loop (and the interpreter) 80 ms for a 1.8 MB body on the 2-core machine: every other
request waits that long. msgspec decodes it in 16 ms. A body msgspec refuses is decoded by
json.loads after all, so that what the standard library accepts (NaN, which validation then
refuses naming its field) and how it reports malformed JSON (``json_invalid`` at a
character) stay as they were. Used as the ``route_class`` of the routers that take bodies
(FastAPI's documented way to customise a route's request).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Coroutine
from typing import Any

import msgspec
from fastapi import Request, Response
from fastapi.routing import APIRoute


class _JSONRequest(Request):
    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            self._json = decode(await self.body())
        return self._json


def decode(body: bytes) -> Any:
    """A JSON body's value; json.JSONDecodeError as the standard library raises it."""
    try:
        return msgspec.json.decode(body)
    except msgspec.DecodeError:
        return json.loads(body)


class JSONRoute(APIRoute):
    """A route whose JSON body is decoded by :func:`decode`."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def decoded(request: Request) -> Response:
            return await handler(_JSONRequest(request.scope, request.receive))

        return decoded
