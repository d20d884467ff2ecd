"""Helpers of the service tests: apps with chosen limits, clients, a live server, strict JSON."""

from __future__ import annotations

import gc
import json
import time
from collections.abc import AsyncIterator, Callable, Iterator
from contextlib import asynccontextmanager, contextmanager
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from cartpole_ftc.service.app import create_app
from cartpole_ftc.service.server import serving
from cartpole_ftc.settings import Settings

ADDRESS = "127.0.0.1"  # the client address httpx's in-process transport reports


def make_app(*, bulk_process: bool = False, **limits: Any) -> FastAPI:
    """The API alone (no 3D page), with settings overridden by ``limits``.

    Bulk work runs on the pool's workers in this process unless ``bulk_process``: a child
    process takes about a second to start and to end, which only the tests of what it does
    (its memory, its interpreter lock, its life) should pay."""
    return create_app(Settings(**limits), viewer=False, bulk_process=bulk_process)


@asynccontextmanager
async def api_client(app: FastAPI, *, reraise: bool = True) -> AsyncIterator[httpx.AsyncClient]:
    """An httpx client calling ``app`` in-process, its lifespan entered; ``reraise=False``
    to see a server error's answer instead of its exception."""
    async with app.router.lifespan_context(app):
        transport = httpx.ASGITransport(app=app, raise_app_exceptions=reraise)
        async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
            yield client


@contextmanager
def live_server(app: FastAPI) -> Iterator[str]:
    """``app`` under a real uvicorn on a free loopback port; yields ``host:port``."""
    with serving(app) as url:
        yield url.removeprefix("http://")


@contextmanager
def frozen_heap() -> Iterator[None]:
    """The test runner's heap moved out of garbage collection, as ``serve`` does at startup.

    After hundreds of tests the runner's own heap makes a full collection take 100-300 ms,
    a pause that has nothing to do with the service; timing tests run without it.
    """
    gc.collect()
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def wait_until(condition: Callable[[], bool], timeout: float, poll: float = 0.002) -> float:
    """Poll ``condition`` until it holds; the seconds it took (the test fails after ``timeout``)."""
    start = time.perf_counter()
    while not condition():
        if time.perf_counter() - start > timeout:
            pytest.fail(f"condition not met within {timeout} s")
        time.sleep(poll)
    return time.perf_counter() - start


def strict_json(text: str | bytes) -> Any:
    """Parse JSON, failing on NaN and Infinity (which are not JSON)."""

    def refuse(constant: str) -> None:
        raise AssertionError(f"{constant} in JSON")

    return json.loads(text, parse_constant=refuse)
