"""GET /api/health."""

from __future__ import annotations

import httpx
import pytest

import cartpole_ftc

pytestmark = pytest.mark.anyio


async def test_health_is_ok_with_the_version(client: httpx.AsyncClient) -> None:
    response = await client.get("/api/health")
    assert response.status_code == 200
    assert response.json() == {"status": "ok", "version": cartpole_ftc.__version__}


async def test_health_answers_only_get(client: httpx.AsyncClient) -> None:
    assert (await client.post("/api/health")).status_code == 405
