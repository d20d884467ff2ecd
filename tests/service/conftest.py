"""Fixtures of the service tests: an app without the 3D page, and clients for it."""

from __future__ import annotations

from collections.abc import AsyncIterator, Iterator

import httpx
import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient

from .support import api_client, frozen_heap, make_app


@pytest.fixture
def anyio_backend() -> str:
    """The async tests run on asyncio, like uvicorn."""
    return "asyncio"


@pytest.fixture
def app() -> FastAPI:
    """A fresh app with the default settings."""
    return make_app()


@pytest.fixture
async def client(app: FastAPI) -> AsyncIterator[httpx.AsyncClient]:
    """An httpx client for ``app``, in-process."""
    async with api_client(app) as client:
        yield client


@pytest.fixture
def test_client(app: FastAPI) -> Iterator[TestClient]:
    """Starlette's test client for ``app`` (for websockets), its lifespan entered."""
    with TestClient(app) as client:
        yield client


@pytest.fixture
def frozen() -> Iterator[None]:
    """For a timing test: the runner's heap out of garbage collection (see frozen_heap)."""
    with frozen_heap():
        yield
