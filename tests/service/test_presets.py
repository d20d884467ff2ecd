"""GET /api/presets."""

from __future__ import annotations

import httpx
import pytest

from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve

pytestmark = pytest.mark.anyio


async def test_every_preset_is_listed_in_order(client: httpx.AsyncClient) -> None:
    listed = (await client.get("/api/presets")).json()
    assert [preset["name"] for preset in listed] == list(PRESETS)


async def test_a_preset_has_its_title_description_and_full_request(
    client: httpx.AsyncClient,
) -> None:
    for listed in (await client.get("/api/presets")).json():
        preset = PRESETS[listed["name"]]
        assert listed["title"] == preset.title
        assert listed["description"] == preset.description
        assert listed["request"] == resolve({"preset": preset.name}).model_dump(mode="json")


async def test_a_listed_request_simulates_as_its_preset(client: httpx.AsyncClient) -> None:
    listed = (await client.get("/api/presets")).json()
    scenario = next(preset for preset in listed if preset["name"] == "scenario-2")
    full = (await client.post("/api/simulate", json=scenario["request"])).json()
    by_name = (await client.post("/api/simulate", json={"preset": "scenario-2"})).json()
    assert full == by_name
