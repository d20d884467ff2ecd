"""WS /api/stream: meta, paced frames and done; pause, resume, speed, stop and replace."""

from __future__ import annotations

import threading
import time
from typing import Any

import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from cartpole_ftc.results import resolve, simulate
from cartpole_ftc.schema import MEASURED_COLUMNS, TRAJECTORY_COLUMNS
from cartpole_ftc.service import streaming

from .support import make_app, strict_json, wait_until

SHORT = {"preset": "scenario-1", "duration": 2.0}


def receive(ws: Any) -> dict[str, Any]:
    """The next message, parsed strictly (no NaN)."""
    return strict_json(ws.receive_text())


def receive_until(ws: Any, kind: str) -> list[dict[str, Any]]:
    """Messages up to and including the first of type ``kind``."""
    messages = [receive(ws)]
    while messages[-1]["type"] != kind:
        messages.append(receive(ws))
    return messages


def columns(frames: list[dict[str, Any]]) -> dict[str, list]:
    """Frames messages joined into one column-wise trajectory."""
    assert all(frame["type"] == "frames" for frame in frames)
    return {name: [v for frame in frames for v in frame[name]] for name in TRAJECTORY_COLUMNS}


def play(ws: Any, request: dict, speed: float = 0) -> list[dict[str, Any]]:
    """Start a run and collect its messages up to done."""
    ws.send_json({"type": "start", "request": request, "speed": speed})
    return receive_until(ws, "done")


def test_a_run_is_meta_then_frames_then_done(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        messages = play(ws, SHORT)
    expected = simulate(SHORT)
    meta, *frames, done = messages
    assert meta["type"] == "meta"
    assert meta["request"] == resolve(SHORT).model_dump(mode="json")
    assert meta["columns"] == list(TRAJECTORY_COLUMNS)
    assert meta["samples"] == len(expected.trajectory.t)
    assert meta["t_end"] == expected.t_end
    assert columns(frames) == expected.trajectory.model_dump()
    assert done == {
        "type": "done",
        "status": expected.status,
        "reason": expected.reason,
        "metrics": expected.metrics.model_dump(),
    }
    assert [d["level"] for d in done["metrics"]["error_decades"]] == [10.0**-k for k in range(1, 9)]


def test_a_run_on_a_rig_streams_what_its_controller_saw_and_how_it_tripped(
    test_client: TestClient,
) -> None:
    tripping = {"preset": "ip02", "initial_state": {"x": 0.3, "theta": 0.15}, "duration": 2.0}
    with test_client.websocket_connect("/api/stream") as ws:
        meta, *frames, done = play(ws, tripping)
    expected = simulate(tripping)
    assert meta["columns"] == list(TRAJECTORY_COLUMNS + MEASURED_COLUMNS)
    joined = {name: [v for frame in frames for v in frame[name]] for name in meta["columns"]}
    assert joined == expected.trajectory.model_dump()
    assert done["status"] == "tripped" == expected.status
    assert done["reason"].startswith("the cart reached the end of the track")


def test_a_run_without_a_rig_streams_no_measured_columns(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        _, *frames, _ = play(ws, SHORT)
    assert not any(name in frame for frame in frames for name in MEASURED_COLUMNS)


def test_a_diverged_run_is_streamed_to_its_end(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        *_, done = play(ws, {"preset": "paper-gains"})
    assert done["status"] == "diverged"
    assert "theta_max" in done["reason"]


def test_speed_zero_sends_a_long_run_at_once_in_bounded_messages(
    test_client: TestClient,
) -> None:
    start = time.perf_counter()
    with test_client.websocket_connect("/api/stream") as ws:
        meta, *frames, _ = play(ws, {"duration": 40.0}, speed=0)
    assert time.perf_counter() - start < 5  # 40 s of simulated time, not paced
    assert len(columns(frames)["t"]) == meta["samples"] == 4001
    assert max(len(frame["t"]) for frame in frames) <= streaming.BURST_ROWS


def test_frames_are_paced_at_speed_times_wall_time(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        start = time.perf_counter()
        play(ws, {"duration": 2.0}, speed=4)
        elapsed = time.perf_counter() - start
    assert 0.4 < elapsed < 1.5  # 2 s of simulated time at 4 × wall time is 0.5 s


def test_a_speed_message_changes_the_pace_of_the_run(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        start = time.perf_counter()
        ws.send_json({"type": "start", "request": {"duration": 20.0}, "speed": 1})
        receive_until(ws, "frames")
        ws.send_json({"type": "speed", "value": 50})
        meta_to_done = receive_until(ws, "done")
        elapsed = time.perf_counter() - start
    assert elapsed < 5  # 20 s at speed 1 would take 20 s
    assert len(columns(meta_to_done[:-1])["t"]) > 1900  # every remaining sample


def test_pause_holds_the_frames_until_resume(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        start = time.perf_counter()
        ws.send_json({"type": "start", "request": {"duration": 1.0}, "speed": 1})
        first = receive_until(ws, "frames")
        ws.send_json({"type": "pause"})
        time.sleep(0.6)
        ws.send_json({"type": "resume"})
        rest = receive_until(ws, "done")
        elapsed = time.perf_counter() - start
    t = columns([m for m in first + rest if m["type"] == "frames"])["t"]
    assert t == simulate({"duration": 1.0}).trajectory.t  # all of them, once, in order
    assert elapsed > 1.5  # 1 s of simulated time plus 0.6 s paused


def test_no_frames_advance_while_paused(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        ws.send_json({"type": "start", "request": {"duration": 10.0}, "speed": 1})
        receive_until(ws, "frames")
        ws.send_json({"type": "pause"})
        time.sleep(0.5)
        ws.send_json({"type": "stop"})
        until_stopped = receive_until(ws, "stopped")
    t = columns(until_stopped[:-1])["t"]
    assert not t or t[-1] < 0.3  # unpaused, the run would have reached t ≈ 0.5 s


def test_stop_ends_the_run_and_the_socket_stays_usable(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        ws.send_json({"type": "start", "request": {"duration": 60.0}, "speed": 1})
        receive_until(ws, "frames")
        ws.send_json({"type": "stop"})
        until_stopped = receive_until(ws, "stopped")
        assert {m["type"] for m in until_stopped[:-1]} <= {"frames"}
        meta, *_, done = play(ws, SHORT)
    assert meta["type"] == "meta"
    assert done["type"] == "done"


def test_stop_without_a_run_is_acknowledged(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        ws.send_json({"type": "stop"})
        assert receive(ws) == {"type": "stopped"}


def test_a_new_start_replaces_the_current_run(test_client: TestClient) -> None:
    first = {"duration": 60.0, "initial_state": {"x": 1.0}}
    second = {"duration": 3.0, "initial_state": {"x": -0.5}}
    with test_client.websocket_connect("/api/stream") as ws:
        ws.send_json({"type": "start", "request": first, "speed": 1})
        receive_until(ws, "frames")
        ws.send_json({"type": "start", "request": second, "speed": 0})
        before = receive_until(ws, "meta")
        meta, *frames, done = [before[-1], *receive_until(ws, "done")]
    assert all(m["type"] == "frames" and m["x"][0] > 0.9 for m in before[:-1])  # the first run
    assert meta["request"]["initial_state"]["x"] == -0.5
    assert columns(frames) == simulate(second).trajectory.model_dump()
    assert done["status"] == simulate(second).status


def test_a_bad_message_is_answered_and_the_socket_stays_open(test_client: TestClient) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        ws.send_text("{not json")
        assert receive(ws)["type"] == "error"
        *_, done = play(ws, SHORT)
    assert done["type"] == "done"


def test_two_clients_get_their_own_runs(test_client: TestClient) -> None:
    a, b = {"duration": 1.0, "initial_state": {"x": 0.3}}, {"duration": 1.0}
    with (
        test_client.websocket_connect("/api/stream") as one,
        test_client.websocket_connect("/api/stream") as two,
    ):
        one.send_json({"type": "start", "request": a, "speed": 2})
        two.send_json({"type": "start", "request": b, "speed": 2})
        got_a, got_b = receive_until(one, "done"), receive_until(two, "done")
    assert columns(got_a[1:-1]) == simulate(a).trajectory.model_dump()
    assert columns(got_b[1:-1]) == simulate(b).trajectory.model_dump()


def test_clients_beyond_max_streams_are_turned_away() -> None:
    with (
        TestClient(make_app(max_streams=1)) as client,
        client.websocket_connect("/api/stream") as first,
    ):
        with client.websocket_connect("/api/stream") as second:
            error = receive(second)
            with pytest.raises(WebSocketDisconnect) as closed:
                second.receive_text()
        assert error["type"] == "error"
        assert error["detail"][0]["type"] == "too_many_streams"
        assert closed.value.code == streaming.TRY_AGAIN_LATER
        *_, done = play(first, SHORT)  # the first client is unaffected
        assert done["type"] == "done"


def test_one_client_beyond_its_own_stream_limit_is_turned_away_naming_it() -> None:
    with (
        TestClient(make_app(max_client_streams=2)) as client,
        client.websocket_connect("/api/stream") as first,
        client.websocket_connect("/api/stream"),
    ):
        with client.websocket_connect("/api/stream") as third:
            error = receive(third)
            with pytest.raises(WebSocketDisconnect) as closed:
                third.receive_text()
        assert error["detail"][0]["type"] == "too_many_streams"
        assert "CARTPOLE_FTC_MAX_CLIENT_STREAMS" in error["detail"][0]["msg"]
        assert closed.value.code == streaming.TRY_AGAIN_LATER
        *_, done = play(first, SHORT)
        assert done["type"] == "done"


def test_an_idle_stream_is_closed_but_a_playing_one_is_not() -> None:
    with TestClient(make_app(stream_idle_timeout=0.3)) as client:
        with client.websocket_connect("/api/stream") as playing:
            # A run of 1 s at speed 1 outlasts the timeout: it plays to its end.
            playing.send_json({"type": "start", "request": {"duration": 1.0}, "speed": 1})
            kinds = []
            while not kinds or kinds[-1] != "done":
                kinds.append(receive(playing)["type"])
            assert kinds[0] == "meta"
            with pytest.raises(WebSocketDisconnect) as closed:
                playing.receive_text()  # then nothing is playing, and it is idle
        assert closed.value.code == streaming.GOING_AWAY


def only_session(app: FastAPI) -> streaming.StreamSession:
    """The app's one streaming session."""
    (session,) = app.state.streams.sessions
    return session


@pytest.mark.usefixtures("frozen")
def test_a_disconnect_mid_run_cancels_it_within_half_a_second(
    app: FastAPI, test_client: TestClient
) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        ws.send_json({"type": "start", "request": {"duration": 600.0}, "speed": 1})
        receive_until(ws, "frames")
        run = only_session(app).task
        ws.close()
        elapsed = wait_until(lambda: run.done() and not app.state.streams.sessions, timeout=2)
    assert run.cancelled()
    assert elapsed < 0.5
    assert app.state.pool.in_flight == 0


@pytest.mark.usefixtures("frozen")
def test_a_disconnect_drops_a_simulation_still_waiting_for_a_worker(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls = []
    monkeypatch.setattr(streaming, "run", lambda request: calls.append(request))
    app = make_app(workers=1)
    with TestClient(app) as client:
        release = threading.Event()
        blocker = client.portal.start_task_soon(app.state.pool.run, "other", release.wait, 10)
        wait_until(lambda: app.state.pool.in_flight == 1, timeout=2)
        with client.websocket_connect("/api/stream") as ws:
            ws.send_json({"type": "start", "request": SHORT})
            wait_until(lambda: only_session(app).task is not None, timeout=2)
            run = only_session(app).task
            ws.close()
            elapsed = wait_until(run.done, timeout=2)
        release.set()
        blocker.result(timeout=5)
        wait_until(lambda: app.state.pool.in_flight == 0, timeout=2)
    assert elapsed < 0.5
    assert calls == []  # the simulation never ran
