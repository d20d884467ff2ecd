"""Bounded under load: the loop stays free during a batch, a full pool answers 503, a
disconnected stream stops at once, and 50 streams at speed 1 all arrive whole and in order.

The stream tests run against a real uvicorn on a free loopback port.
"""

from __future__ import annotations

import asyncio
import itertools
import json
import time
from typing import Any

import pytest
from websockets.asyncio.client import connect

from cartpole_ftc.classroom.server import server_process
from cartpole_ftc.results import simulate
from tests.support.health import health_during_batch

from .support import api_client, live_server, make_app, wait_until

pytestmark = pytest.mark.anyio

STREAMS = 50
STREAM_REQUEST = {"preset": "scenario-1", "duration": 10.0, "output_period": 0.01}


async def test_health_keeps_answering_while_a_batch_executes() -> None:
    # Were the batch on the event loop, health could not answer until it ended: 200 runs
    # last a few seconds, time for a hundred probes. How fast it answers during a 1,000-run
    # batch (goal < 100 ms) is measured by python -m tests.benchmarks.service.
    with server_process(viewer=False) as served:
        latencies, _ = await health_during_batch(served.url, runs=200)
    assert len(latencies) >= 20


async def test_a_saturated_client_is_refused_instead_of_queueing() -> None:
    app = make_app(workers=2, max_client_jobs=4)
    heavy = {"duration": 300.0, "output_period": 0.1}  # 300,000 control steps each
    async with api_client(app) as client:
        answers = await asyncio.gather(
            *(client.post("/api/simulate", json=heavy) for _ in range(12))
        )
    statuses = sorted(response.status_code for response in answers)
    assert set(statuses) == {200, 503}
    assert statuses.count(200) >= 4  # the client's four jobs were admitted
    assert all(r.headers["retry-after"] == "1" for r in answers if r.status_code == 503)
    assert app.state.pool.in_flight == 0


async def stream_one(address: str, request: dict[str, Any]) -> tuple[list[dict], float]:
    """Start a run at speed 1 and collect its messages to done; also the wall time, s."""
    async with connect(f"ws://{address}/api/stream") as ws:
        start = time.perf_counter()
        await ws.send(json.dumps({"type": "start", "request": request, "speed": 1}))
        received = []
        while not received or received[-1]["type"] != "done":
            received.append(json.loads(await ws.recv()))
        return received, time.perf_counter() - start


@pytest.mark.slow  # a class of streams played at speed 1 for 10 s
@pytest.mark.usefixtures("frozen")
async def test_50_streams_at_speed_1_deliver_every_frame_in_order() -> None:
    expected_t = simulate(STREAM_REQUEST).trajectory.t
    with live_server(make_app(max_client_streams=STREAMS)) as address:
        outcomes = await asyncio.gather(
            *(stream_one(address, STREAM_REQUEST) for _ in range(STREAMS))
        )
    for received, elapsed in outcomes:
        meta, *frames, done = received
        assert meta["type"] == "meta"
        assert meta["samples"] == len(expected_t)
        assert done["type"] == "done"
        t = [value for frame in frames for value in frame["t"]]
        assert t == expected_t  # every sample, once, in order
        steps = [b - a for a, b in itertools.pairwise(t)]
        assert min(steps) == pytest.approx(0.01) and max(steps) == pytest.approx(0.01)
        assert 9.5 < elapsed < 20  # paced at speed 1: 10 s of simulated time


@pytest.mark.usefixtures("frozen")
async def test_a_disconnect_over_tcp_stops_the_run_within_half_a_second() -> None:
    app = make_app()
    with live_server(app) as address:
        async with connect(f"ws://{address}/api/stream") as ws:
            start = {"type": "start", "request": {"duration": 600.0}, "speed": 1}
            await ws.send(json.dumps(start))
            while json.loads(await ws.recv())["type"] != "frames":
                pass
            (session,) = app.state.streams.sessions
            run = session.task
        gone = time.perf_counter()  # the socket is closed
        await asyncio.to_thread(wait_until, lambda: run.done(), 2)
        elapsed = time.perf_counter() - gone
        assert run.cancelled()
        assert not app.state.streams.sessions
        assert app.state.pool.in_flight == 0
    assert elapsed < 0.5
