"""POST /api/batch: runs listed or spanned by a grid, run in chunks on the worker pool."""

from __future__ import annotations

import asyncio
import gc
import json
import threading
import time

import httpx
import pytest

from cartpole_ftc.batch import BatchRequest, chunks, evaluate
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest

from .support import ADDRESS, api_client, live_server, make_app, strict_json, wait_until

pytestmark = pytest.mark.anyio

BASE = {"preset": "scenario-1", "duration": 20.0}


async def post(client: httpx.AsyncClient, body: dict) -> dict:
    """POST /api/batch, expecting success."""
    response = await client.post("/api/batch", json=body)
    assert response.status_code == 200, response.text
    return strict_json(response.text)


async def test_listed_runs_come_back_in_order_with_their_overrides(
    client: httpx.AsyncClient,
) -> None:
    runs = [{"controller.gamma": 2.0}, {"initial_state": {"theta": 0.2}}, {}]
    result = await post(client, {"base": BASE, "runs": runs})
    assert result["count"] == 3
    assert [run["overrides"] for run in result["runs"]] == runs


async def test_the_results_are_the_cores(client: httpx.AsyncClient) -> None:
    body = {"base": BASE, "runs": [{"controller.beta[0]": 0.6}, {"controller": {"kind": "lqr"}}]}
    result = await post(client, body)
    assert result == evaluate(BatchRequest(**body)).model_dump(mode="json")


async def test_a_run_has_status_reason_and_metrics_but_no_trajectory_by_default(
    client: httpx.AsyncClient,
) -> None:
    runs = [{}, {"controller.beta": [13, 12, 11, 20]}]
    first, second = (await post(client, {"base": BASE, "runs": runs}))["runs"]
    assert (first["status"], first["reason"]) == ("converged", None)
    assert second["status"] == "diverged"
    assert second["reason"]
    assert first["metrics"]["settling_time"] > 0
    assert len(first["metrics"]["error_decades"]) == 8
    assert [d["time"] for d in second["metrics"]["error_decades"]] == [None] * 8  # diverged
    assert first["trajectory"] is None


async def test_trajectories_come_when_asked_for(client: httpx.AsyncClient) -> None:
    body = {"base": BASE, "runs": [{}], "include_trajectories": True}
    (run,) = (await post(client, body))["runs"]
    alone = (await client.post("/api/simulate", json=BASE)).json()
    assert run["trajectory"] == alone["trajectory"]


async def test_a_grid_spans_the_cartesian_product_last_path_fastest(
    client: httpx.AsyncClient,
) -> None:
    grid = {"controller.gamma": [0.5, 1.0], "initial_state.theta": [0.1, 0.2, 0.3]}
    result = await post(client, {"base": BASE, "grid": grid})
    assert result["count"] == 6
    assert [run["overrides"] for run in result["runs"]] == [
        {"controller.gamma": gamma, "initial_state.theta": theta}
        for gamma in (0.5, 1.0)
        for theta in (0.1, 0.2, 0.3)
    ]


async def test_a_grid_value_takes_effect(client: httpx.AsyncClient) -> None:
    grid = {"initial_state.theta": [0.1, 0.9]}
    small, large = (await post(client, {"base": BASE, "grid": grid}))["runs"]
    assert small["metrics"]["peak_force"] < large["metrics"]["peak_force"]


async def test_listed_runs_come_before_the_grid(client: httpx.AsyncClient) -> None:
    body = {"base": BASE, "runs": [{"duration": 1.0}], "grid": {"controller.gamma": [3.0, 4.0]}}
    overrides = [run["overrides"] for run in (await post(client, body))["runs"]]
    assert overrides == [{"duration": 1.0}, {"controller.gamma": 3.0}, {"controller.gamma": 4.0}]


async def test_the_largest_batch_is_accepted(client: httpx.AsyncClient) -> None:
    tiny = {"duration": 0.01, "output_period": 0.01}
    body = {"base": tiny, "grid": {"controller.gamma": [1.0 + i / 10_000 for i in range(10_000)]}}
    result = await post(client, body)
    assert result["count"] == len(result["runs"]) == 10_000
    assert result["runs"][-1]["overrides"] == {"controller.gamma": 1.0 + 9_999 / 10_000}


async def test_a_batch_costing_too_many_steps_is_refused() -> None:
    async with api_client(make_app(max_batch_steps=100_000)) as client:
        body = {"base": {"duration": 40.0}, "grid": {"controller.gamma": [1.0, 2.0, 3.0]}}
        response = await client.post("/api/batch", json=body)
    assert response.status_code == 422
    (error,) = response.json()["detail"]
    assert (error["loc"], error["type"]) == (["body", "grid"], "too_many_steps")
    assert "120000" in error["msg"]


async def test_trajectories_of_too_many_samples_are_refused() -> None:
    async with api_client(make_app(max_batch_samples=5_000)) as client:
        runs = [{}, {}]  # 4,001 samples each
        body = {"base": {"duration": 40.0}, "runs": runs, "include_trajectories": True}
        response = await client.post("/api/batch", json=body)
        assert response.status_code == 422
        (error,) = response.json()["detail"]
        assert (error["loc"], error["type"]) == (
            ["body", "include_trajectories"],
            "too_many_samples",
        )
        del body["include_trajectories"]
        assert (await client.post("/api/batch", json=body)).status_code == 200


async def test_a_batch_is_refused_503_when_its_client_is_at_its_limit() -> None:
    app = make_app(workers=1, max_client_jobs=1)
    async with api_client(app) as client:
        release = threading.Event()
        blocker = asyncio.create_task(app.state.pool.run(ADDRESS, release.wait, 10))
        await asyncio.sleep(0.05)
        try:
            response = await client.post("/api/batch", json={"base": {}, "runs": [{}]})
            assert response.status_code == 503
            assert response.headers["retry-after"] == "1"
        finally:
            release.set()
            await blocker


async def test_a_batch_leaves_the_pool_idle(app, client: httpx.AsyncClient) -> None:
    await post(client, {"base": BASE, "grid": {"controller.gamma": [1.0, 2.0, 3.0, 4.0]}})
    assert app.state.pool.in_flight == 0


def test_chunks_group_consecutive_runs_by_control_steps() -> None:
    planned = [({"i": i}, resolve({"duration": 1.0 + i % 3})) for i in range(10)]
    grouped = list(chunks(planned, steps=4_000))
    assert [item for chunk in grouped for item in chunk] == planned
    assert all(sum(r.control_steps for _, r in chunk) >= 4_000 for chunk in grouped[:-1])
    assert all(sum(r.control_steps for _, r in chunk[:-1]) < 4_000 for chunk in grouped)


@pytest.mark.usefixtures("frozen")  # what is older is left uncounted, and quick to skip
async def test_the_server_process_holds_no_validated_requests_during_a_batch() -> None:
    # 10,000 validated requests weigh about 47 MB (4.7 kB each), and a client may have ten
    # batches at once: the server keeps only the runs' costs, and the bulk process validates
    # each chunk again as it runs it, so the server's own heap holds no validated request.
    def held() -> int:
        gc.collect()  # count what is held, not garbage waiting for the collector
        return sum(isinstance(o, SimulationRequest) for o in gc.get_objects())

    counts: list[int] = []
    running = threading.Event()

    def count_while_running() -> None:
        while not running.wait(0.05):
            counts.append(held())

    body = {"base": {"duration": 0.5}, "grid": {"initial_state.x": [0.01] * 3_000}}
    before = held()  # what earlier tests left
    counter = threading.Thread(target=count_while_running)
    async with api_client(make_app(bulk_process=True)) as client:
        counter.start()
        try:
            response = await client.post("/api/batch", json=body)
        finally:
            running.set()
            counter.join()
    assert response.status_code == 200
    assert response.json()["count"] == 3_000
    assert len(counts) >= 5  # counted all along the batch (about 1 s on 2 cores)
    assert max(counts) - before <= 0  # validated and held here: 3,000


async def test_a_client_that_leaves_cancels_its_batch() -> None:
    # A minute of both cores, asked for and abandoned half a second later.
    body = json.dumps({"base": {"duration": 40.0}, "grid": {"initial_state.x": [0.5] * 10_000}})
    app = make_app(bulk_process=True)
    with live_server(app) as address:
        # Started with the server: a call waiting for it to start could not be cancelled.
        await asyncio.to_thread(wait_until, lambda: app.state.pool.bulk.alive, 30, 0.05)
        host, port = address.rsplit(":", 1)
        reader, writer = await asyncio.open_connection(host, int(port))
        writer.write(
            f"POST /api/batch HTTP/1.1\r\nHost: {address}\r\nContent-Type: application/json\r\n"
            f"Content-Length: {len(body)}\r\n\r\n{body}".encode()
        )
        await writer.drain()
        await asyncio.to_thread(wait_until, lambda: app.state.pool.in_flight == 1, 5)
        await asyncio.sleep(0.5)
        writer.close()
        gone = time.perf_counter()
        await asyncio.to_thread(wait_until, lambda: app.state.pool.in_flight == 0, 5)
        elapsed = time.perf_counter() - gone
        assert await reader.read() == b""  # nothing was answered
    assert elapsed < 1.0
