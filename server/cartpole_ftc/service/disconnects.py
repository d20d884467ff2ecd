"""Work a client has stopped waiting for is cancelled.

Starlette runs a route to its end whether or not its client is still there: a batch of
10,000 runs (a minute of both cores) would go on for a client that closed its connection
after a second. :func:`unless_disconnected` runs a route's work while polling the
connection, and cancels the work (its chunks not started are dropped from the pool, see
:mod:`.pool`) once the client has gone.
"""

from __future__ import annotations

import asyncio
from collections.abc import Coroutine
from contextlib import suppress
from typing import Any, TypeVar

from fastapi import Request, Response

T = TypeVar("T")

POLL = 0.25  # s between two looks at the connection
CLIENT_GONE = 499  # nginx's "client closed request": logged, never received


async def unless_disconnected(
    request: Request, work: Coroutine[Any, Any, T], poll: float = POLL
) -> T | Response:
    """``work``'s result, or, if the client disconnects first, ``work`` cancelled and an
    answer nobody will read (status 499, for the access log)."""
    task = asyncio.ensure_future(work)
    try:
        while True:
            done, _ = await asyncio.wait({task}, timeout=poll)
            if done:
                return task.result()
            if await request.is_disconnected():
                task.cancel()
                with suppress(asyncio.CancelledError):
                    await task
                return Response(status_code=CLIENT_GONE)
    finally:
        task.cancel()  # the route itself was cancelled (shutdown): so is its work
