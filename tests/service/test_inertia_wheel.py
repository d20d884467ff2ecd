"""The inertia-wheel pendulum over REST: a preset, its result, its errors."""

from __future__ import annotations

import httpx
import pytest
from fastapi.testclient import TestClient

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


def test_a_wheel_run_streams_its_own_columns_and_request(test_client: TestClient) -> None:
    body = {"preset": "wheel-catch", "duration": 1.0}
    with test_client.websocket_connect("/api/stream") as ws:
        ws.send_json({"type": "start", "request": body, "speed": 0})
        messages = [strict_json(ws.receive_text())]
        while messages[-1]["type"] != "done":
            messages.append(strict_json(ws.receive_text()))
    meta, *frames, done = messages
    expected = simulate(body)
    assert meta["request"] == expected.request.model_dump(mode="json")
    assert meta["request"]["system"] == "inertia_wheel"
    assert meta["columns"] == list(expected.trajectory.columns())
    joined = {name: [v for frame in frames for v in frame[name]] for name in meta["columns"]}
    assert joined == expected.trajectory.model_dump()
    assert done["status"] == expected.status


async def test_a_wheel_run_downloads_as_csv_with_its_columns(client: httpx.AsyncClient) -> None:
    body = {"preset": "wheel-catch", "duration": 0.1}
    response = await client.post("/api/simulate?format=csv", json=body)
    assert response.status_code == 200
    lines = response.text.splitlines()
    header = next(line for line in lines if not line.startswith("#"))
    assert header == ",".join(simulate(body).trajectory.columns())
    assert "# the inertia wheel's force is the motor's torque, N·m" in "\n".join(lines)
