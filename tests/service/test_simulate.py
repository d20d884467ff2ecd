"""POST /api/simulate: the result as JSON or CSV, computed on the worker pool."""

from __future__ import annotations

import asyncio
import csv
import io
import math
import threading

import httpx
import pytest

import cartpole_ftc
from cartpole_ftc.export import result_to_csv
from cartpole_ftc.results import simulate
from cartpole_ftc.schema import MEASURED_COLUMNS, TRAJECTORY_COLUMNS
from cartpole_ftc.service.routes import simulate as simulate_route

from .support import ADDRESS, api_client, make_app, strict_json

pytestmark = pytest.mark.anyio


async def test_a_preset_name_alone_is_a_valid_body(client: httpx.AsyncClient) -> None:
    response = await client.post("/api/simulate", json={"preset": "scenario-1"})
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/json"
    result = strict_json(response.text)
    assert result["status"] == "converged"
    assert result["version"] == cartpole_ftc.__version__
    assert result["request"]["preset"] == "scenario-1"


async def test_the_result_is_the_cores(client: httpx.AsyncClient) -> None:
    body = {"preset": "scenario-2", "controller": {"gamma": 2.0}, "duration": 12.0}
    response = await client.post("/api/simulate", json=body)
    assert response.json() == simulate(body).model_dump(mode="json")


async def test_an_empty_object_runs_the_defaults(client: httpx.AsyncClient) -> None:
    result = (await client.post("/api/simulate", json={})).json()
    assert result["request"] == simulate({}).request.model_dump(mode="json")
    assert result["t_end"] == pytest.approx(40.0)


async def test_the_trajectory_has_every_column_and_sample(client: httpx.AsyncClient) -> None:
    body = {"duration": 2.0, "output_period": 0.05}
    trajectory = (await client.post("/api/simulate", json=body)).json()["trajectory"]
    assert list(trajectory) == list(TRAJECTORY_COLUMNS)
    assert {len(column) for column in trajectory.values()} == {41}
    assert trajectory["t"][:3] == pytest.approx([0.0, 0.05, 0.1])


async def test_a_run_on_a_rig_can_trip_and_returns_what_its_controller_saw(
    client: httpx.AsyncClient,
) -> None:
    body = {"preset": "ip02", "initial_state": {"x": 0.3, "theta": 0.15}, "duration": 2.0}
    result = strict_json((await client.post("/api/simulate", json=body)).text)
    assert result["status"] == "tripped" and "|x| = 0.35" in result["reason"]
    assert list(result["trajectory"]) == list(TRAJECTORY_COLUMNS + MEASURED_COLUMNS)
    assert result["metrics"]["saturation"] > 0 and result["metrics"]["steady_rms"] is None


async def test_goals_are_judged_in_the_answer_and_a_bad_one_is_named(
    client: httpx.AsyncClient,
) -> None:
    body = {"preset": "ip02", "duration": 8.0, "goals": ["settling_time<1", "saturation<0.1"]}
    result = strict_json((await client.post("/api/simulate", json=body)).text)
    metrics = result["metrics"]
    assert result["goals"] == [
        {"goal": "settling_time < 1", "measured": metrics["settling_time"], "passed": False},
        {"goal": "saturation < 0.1", "measured": metrics["saturation"], "passed": True},
    ]
    assert result["request"]["goals"] == [
        {"metric": "settling_time", "op": "<", "value": 1.0},
        {"metric": "saturation", "op": "<", "value": 0.1},
    ]
    plain = strict_json((await client.post("/api/simulate", json={"duration": 1.0})).text)
    assert "goals" not in plain and "goals" not in plain["request"]
    bad = await client.post("/api/simulate", json={"goals": ["peak_force<=17", "speed<3"]})
    assert bad.status_code == 422
    (error,) = bad.json()["detail"]
    assert error["loc"] == ["body", "goals", 1]
    assert error["msg"].startswith("unknown metric 'speed'; a goal names one of settling_time")


async def test_a_diverged_run_ends_early_with_its_reason_and_no_nan(
    client: httpx.AsyncClient,
) -> None:
    response = await client.post("/api/simulate", json={"preset": "paper-gains"})
    result = strict_json(response.text)
    assert result["status"] == "diverged"
    assert "theta_max" in result["reason"]
    assert result["t_end"] < 10.0


async def test_z_outside_the_normal_form_is_null(client: httpx.AsyncClient) -> None:
    # LQR may start beyond |θ| = π/2, where the normal form (8.73) is undefined.
    body = {"controller": {"kind": "lqr"}, "initial_state": {"theta": 1.7}, "duration": 1.0}
    result = strict_json((await client.post("/api/simulate", json=body)).text)
    assert result["trajectory"]["z1"][0] is None
    assert math.isfinite(result["trajectory"]["x"][0])


async def test_csv_is_the_cores_export(client: httpx.AsyncClient) -> None:
    body = {"preset": "scenario-2", "duration": 3.0}
    response = await client.post("/api/simulate", params={"format": "csv"}, json=body)
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("text/csv")
    assert "attachment" in response.headers["content-disposition"]
    assert response.text == result_to_csv(simulate(body))


async def test_csv_has_metadata_then_a_header_then_one_row_per_sample(
    client: httpx.AsyncClient,
) -> None:
    body = {"duration": 1.0, "output_period": 0.1}
    text = (await client.post("/api/simulate?format=csv", json=body)).text
    lines = text.splitlines()
    comments = [line for line in lines if line.startswith("#")]
    assert lines[: len(comments)] == comments  # the # block leads
    assert any(line.startswith("# status: ") for line in comments)
    assert any(cartpole_ftc.__version__ in line for line in comments)
    rows = list(csv.reader(io.StringIO("\n".join(lines[len(comments) :]))))
    assert rows[0] == list(TRAJECTORY_COLUMNS)
    assert len(rows) - 1 == 11
    assert [float(row[0]) for row in rows[1:3]] == pytest.approx([0.0, 0.1])


async def test_json_is_the_default_format(client: httpx.AsyncClient) -> None:
    explicit = await client.post("/api/simulate?format=json", json={"duration": 1.0})
    implicit = await client.post("/api/simulate", json={"duration": 1.0})
    assert explicit.json() == implicit.json()


async def test_an_unknown_format_is_refused(client: httpx.AsyncClient) -> None:
    response = await client.post("/api/simulate?format=xml", json={})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["query", "format"]


async def test_a_client_at_its_limit_is_answered_503_naming_it_others_are_served() -> None:
    app = make_app(workers=1, max_client_jobs=1, retry_after=3)
    async with api_client(app) as client:
        release = threading.Event()
        blocker = asyncio.create_task(app.state.pool.run(ADDRESS, release.wait, 10))
        await asyncio.sleep(0.05)  # the blocker is this client's one job
        try:
            response = await client.post("/api/simulate", json={"duration": 1.0})
            assert response.status_code == 503
            assert response.headers["retry-after"] == "3"
            (error,) = response.json()["detail"]
            assert error["type"] == "busy"
            assert ADDRESS in error["msg"]
            assert "CARTPOLE_FTC_MAX_CLIENT_JOBS" in error["msg"]
            other = httpx.ASGITransport(app=app, client=("10.0.0.7", 4000))
            async with httpx.AsyncClient(transport=other, base_url="http://test") as neighbour:
                waiting = asyncio.create_task(neighbour.post("/api/simulate", json={}))
                await asyncio.sleep(0.1)
                release.set()  # the one worker frees: the neighbour's run is next
                assert (await waiting).status_code == 200
        finally:
            release.set()
            await blocker
        assert (await client.post("/api/simulate", json={"duration": 1.0})).status_code == 200


async def test_an_unexpected_failure_is_a_clean_json_500(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(*_: object) -> str:
        raise RuntimeError("secret internals")

    monkeypatch.setattr(simulate_route, "render", broken)
    async with api_client(make_app(), reraise=False) as client:
        response = await client.post("/api/simulate", json={})
    assert response.status_code == 500
    assert response.json()["detail"][0]["type"] == "internal_error"
    assert "secret internals" not in response.text  # they stay in the log


async def test_a_kicked_run_downloaded_as_json_replays_exactly(client: httpx.AsyncClient) -> None:
    body = {
        "preset": "scenario-1",
        "duration": 4.0,
        "kicks": [{"time": 2.5, "force": -20, "duration": 0.1}],
    }
    first = (await client.post("/api/simulate", json=body)).json()
    assert first["request"]["kicks"] == [{"time": 2.5, "force": -20.0, "duration": 0.1}]
    again = (await client.post("/api/simulate", json=first["request"])).json()
    assert again["trajectory"] == first["trajectory"]
    calm = (await client.post("/api/simulate", json={**body, "kicks": []})).json()
    assert calm["trajectory"]["x"][-1] != first["trajectory"]["x"][-1]


async def test_the_result_holds_the_error_decades(client: httpx.AsyncClient) -> None:
    metrics = (await client.post("/api/simulate", json={"preset": "lqr-baseline"})).json()[
        "metrics"
    ]
    decades = metrics["error_decades"]
    assert [d["level"] for d in decades] == [10.0**-k for k in range(1, 9)]
    assert decades[2]["time"] == pytest.approx(metrics["settling_time"] - 0.001)


async def test_a_kick_after_the_end_is_refused_naming_it(client: httpx.AsyncClient) -> None:
    body = {"duration": 2.0, "kicks": [{"time": 2.0, "force": 20, "duration": 0.1}]}
    response = await client.post("/api/simulate", json=body)
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["body", "kicks", 0, "time"]


@pytest.mark.parametrize("preset", ["ip02-swing-up", "ip02-swing-up-lqr"])
async def test_a_swing_up_preset_swings_up_and_settles_over_rest(
    client: httpx.AsyncClient, preset: str
) -> None:
    response = await client.post("/api/simulate", json={"preset": preset})
    result = strict_json(response.text)
    metrics, trajectory = result["metrics"], result["trajectory"]
    assert result["status"] == "converged"
    assert metrics["catches"] == 1 and metrics["losses"] == 0
    assert metrics["swing_up_time"] < metrics["settling_time"] < 60.0
    assert metrics["max_cart_excursion"] < 0.35
    swinging = [i for i, mode in enumerate(trajectory["mode"]) if mode == 0]
    assert swinging and all(trajectory["z1"][i] is None for i in swinging)
    assert trajectory["mode"][-1] == 1 and abs(trajectory["energy"][-1]) < 0.05
    assert response.json() == simulate({"preset": preset}).model_dump(mode="json")
