"""Request bodies decoded by msgspec, answered as the standard library's json would be."""

from __future__ import annotations

import json
import math

import httpx
import pytest

from cartpole_ftc.service.json_body import decode

pytestmark = pytest.mark.anyio

BODIES = [
    b'{"preset": "scenario-1", "duration": 10.0, "kicks": []}',
    b'{"controller": {"beta": [1, 2.5, -3e-4, 1E2]}, "x": null, "t": true}',
    b'{"a": "\\u00e9\\n\\"", "a": 2}',  # a repeated key: the last wins, as in json
    b"[" + b",".join(b"0.1" for _ in range(10_000)) + b"]",
    b'{"big": 123456789012345678901234567890}',  # past 64 bits: json's turn
    b'{"lone": "\\ud800"}',
]


@pytest.mark.parametrize("body", BODIES)
def test_a_body_decodes_as_json_decodes_it(body: bytes) -> None:
    assert decode(body) == json.loads(body)


def test_nan_is_decoded_so_that_validation_names_its_field() -> None:
    assert math.isnan(decode(b'{"duration": NaN}')["duration"])


@pytest.mark.parametrize("body", [b'{"duration": 10.0', b'{"duration" 1}', b"\xff"])
def test_a_malformed_body_raises_what_json_raises(body: bytes) -> None:
    def raised(decoder) -> tuple[type, str]:
        try:
            decoder(body)
        except ValueError as error:  # JSONDecodeError, or UnicodeDecodeError for b"\xff"
            return type(error), str(error)
        raise AssertionError("decoded")

    assert raised(decode) == raised(json.loads)


async def test_the_routes_answer_nan_and_malformed_bodies_as_before(
    client: httpx.AsyncClient,
) -> None:
    headers = {"content-type": "application/json"}
    nan = await client.post("/api/simulate", content=b'{"duration": NaN}', headers=headers)
    assert nan.status_code == 422
    assert nan.json()["detail"][0]["loc"] == ["body", "duration"]
    broken = await client.post("/api/batch", content=b'{"runs": [', headers=headers)
    assert broken.status_code == 422
    assert broken.json()["detail"][0]["type"] == "json_invalid"
