"""No amplification: an answer carries at most 20 errors and says how many more; oversized
input is refused at once with a small answer; the body limit fits real batches."""

from __future__ import annotations

import json
import time

import httpx
import pytest
from fastapi.testclient import TestClient

from cartpole_ftc.batch import MAX_BATCH_RUNS
from cartpole_ftc.bounds import MAX_ERRORS
from cartpole_ftc.settings import Settings

pytestmark = pytest.mark.anyio

JSON = {"content-type": "application/json"}


def assert_capped(detail: list[dict], more: int) -> None:
    """Twenty errors, then one saying how many more there were."""
    assert len(detail) == MAX_ERRORS + 1
    assert all(error["type"] != "more_errors" for error in detail[:-1])
    assert detail[-1] == {
        "type": "more_errors",
        "loc": [],
        "msg": f"{more} more errors not shown; fix these first",
    }


async def test_a_batch_of_10000_bad_runs_is_answered_with_20_errors_and_a_count(
    client: httpx.AsyncClient,
) -> None:
    response = await client.post("/api/batch", json={"runs": [1] * MAX_BATCH_RUNS})
    assert response.status_code == 422
    assert_capped(response.json()["detail"], MAX_BATCH_RUNS - MAX_ERRORS)


async def test_many_unknown_fields_are_capped_too(client: httpx.AsyncClient) -> None:
    body = {f"unknown{i}": 0 for i in range(25)}
    response = await client.post("/api/simulate", json=body)
    assert response.status_code == 422
    assert_capped(response.json()["detail"], 5)


@pytest.mark.parametrize(
    ("path", "body", "kind"),
    [
        ("/api/simulate", {"controller": {"beta": [0] * 600_000}}, "wrong_gain_count"),
        ("/api/batch", {"runs": [{}] * 400_000}, "too_many_runs"),
        ("/api/simulate", {f"k{i}": 0 for i in range(120_000)}, "too_many_fields"),
    ],
    ids=["600k gains", "400k runs", "120k fields"],
)
async def test_a_body_near_the_limit_is_refused_at_once_with_a_small_answer(
    client: httpx.AsyncClient, path: str, body: dict, kind: str
) -> None:
    text = json.dumps(body, separators=(",", ":"))
    assert len(text) < Settings().max_body_bytes  # legal by size: the bounds must catch it
    start = time.perf_counter()
    response = await client.post(path, content=text, headers=JSON)
    seconds = time.perf_counter() - start
    assert response.status_code == 422
    assert [error["type"] for error in response.json()["detail"]] == [kind]
    assert len(response.content) < 1000
    assert seconds < 2  # milliseconds alone; the bound is generous for a loaded machine


async def test_the_body_limit_holds_a_maximal_real_batch_and_refuses_more(
    client: httpx.AsyncClient,
) -> None:
    # 10,000 runs, each overriding six numbers at full precision: what a real sweep sends.
    run = {
        "controller": {"beta": [0.6512345678901234, 0.2312345678901234, 1.2612345678901234, 97.1]},
        "initial_state": {"x": 1.0123456789012345, "theta": 1.0471975511965976},
    }
    batch = json.dumps({"base": {"duration": 0.01}, "runs": [run] * MAX_BATCH_RUNS})
    limit = Settings().max_body_bytes
    assert len(batch) < limit < 8 * 1024 * 1024
    too_big = json.dumps({"runs": [{}] * limit})
    response = await client.post("/api/batch", content=too_big, headers=JSON)
    assert response.status_code == 413


def test_a_websocket_error_is_capped_too(test_client: TestClient) -> None:
    request = {f"unknown{i}": 0 for i in range(25)}
    with test_client.websocket_connect("/api/stream") as ws:
        ws.send_json({"type": "start", "request": request})
        answer = ws.receive_json()
    assert answer["type"] == "error"
    assert_capped(answer["detail"], 5)
