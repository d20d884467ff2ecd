"""The inertia-wheel pendulum over REST: a preset, its result, its errors."""

from __future__ import annotations

import httpx
import pytest

from cartpole_ftc.results import simulate

from .support import strict_json

pytestmark = pytest.mark.anyio


async def test_a_wheel_preset_simulates_and_echoes_its_request(client: httpx.AsyncClient) -> None:
    response = await client.post("/api/simulate", json={"preset": "wheel-catch"})
    assert response.status_code == 200
    result = strict_json(response.text)
    assert result["status"] == "converged"
    assert result["request"]["system"] == "inertia_wheel"
    assert "pendulum_inertia" in result["request"]["plant"]
    assert "phi_dot" in result["trajectory"] and "x" not in result["trajectory"]
    assert result == simulate({"preset": "wheel-catch"}).model_dump(mode="json")


async def test_a_cart_field_on_a_wheel_request_is_a_422_naming_it(
    client: httpx.AsyncClient,
) -> None:
    body = {"system": "inertia_wheel", "plant": {"cart_mass": 2.0}}
    response = await client.post("/api/simulate", json=body)
    assert response.status_code == 422
    assert ["plant", "cart_mass"] in [error["loc"][-2:] for error in response.json()["detail"]]


async def test_the_wheel_presets_are_listed_with_their_requests(client: httpx.AsyncClient) -> None:
    listed = {p["name"]: p for p in (await client.get("/api/presets")).json()}
    assert listed["wheel-lqr"]["request"]["controller"]["kind"] == "lqr"
    assert listed["wheel-lqr"]["request"]["system"] == "inertia_wheel"
