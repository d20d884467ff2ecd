"""/api/jobs: background jobs over REST and a websocket, kept across restarts."""

from __future__ import annotations

import contextlib
import math
import time

import pytest
from fastapi.testclient import TestClient

from cartpole_ftc.results import resolve
from cartpole_ftc.service import background

from .support import make_app, strict_json

SMALL_MAP = {
    "kind": "map",
    "base": {"preset": "scenario-1", "duration": 2.0},
    "axes": [
        {"path": "initial_state.x", "from": -1, "to": 1, "steps": 3},
        {"path": "initial_state.theta", "from": -1, "to": 1, "steps": 2},
    ],
}
# About 20 s of one core: long enough to watch it run and to stop it.
LONG_MAP = {
    **SMALL_MAP,
    "base": {"duration": 100.0},
    "axes": [{**axis, "steps": 20} for axis in SMALL_MAP["axes"]],
}
MONTECARLO = {
    "kind": "montecarlo",
    "base": {"preset": "scenario-1", "duration": 2.0},
    "samples": 6,
    "seed": 3,
    "vary": {"plant.cart_mass": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True}},
}


@pytest.fixture
def api(tmp_path):
    with TestClient(make_app(data_dir=tmp_path)) as client:
        yield client


def owned(ticket: dict) -> dict[str, str]:
    """The headers that show a job's token."""
    return {"X-Job-Token": ticket["token"]}


def wait_for(api: TestClient, ticket: dict, statuses: tuple[str, ...], timeout: float = 60) -> dict:
    """The job's report once its status is one of ``statuses``."""
    deadline = time.monotonic() + timeout
    url = f"/api/jobs/{ticket['id']}"
    while (job := strict_json(api.get(url, headers=owned(ticket)).text))["status"] not in statuses:
        assert time.monotonic() < deadline, job
        time.sleep(0.05)
    return job


def submit(api: TestClient, spec: dict) -> dict:
    """The ticket of a job queued: its report and its token."""
    response = api.post("/api/jobs", json=spec)
    assert response.status_code == 202, response.text
    return response.json()


def test_a_map_job_is_accepted_then_done_with_its_result(api):
    job = submit(api, SMALL_MAP)
    assert job["status"] in ("queued", "running")
    assert job["urls"] == {
        "self": f"/api/jobs/{job['id']}",
        "events": f"/api/jobs/{job['id']}/events",
    }
    done = wait_for(api, job, ("done",))
    assert done["progress"]["done"] == done["progress"]["total"] == 6
    assert done["progress"]["eta"] == 0.0 and done["progress"]["elapsed"] > 0
    assert [cell["values"] for cell in done["result"]["cells"]][:2] == [[-1.0, -1.0], [-1.0, 1.0]]


def swing_up_map(base: dict) -> dict:
    """A map over the starting state about hanging: θ0 from π − 1 to π, θ̇0 from 0 to 2 rad/s."""
    axes = [
        {"path": "initial_state.theta", "from": math.pi - 1.0, "to": math.pi, "steps": 2},
        {"path": "initial_state.theta_dot", "from": 0.0, "to": 2.0, "steps": 2},
    ]
    return {"kind": "map", "base": base, "axes": axes}


def test_a_swing_ups_map_over_its_starting_state_about_hanging_runs_and_replays(api):
    base = {"preset": "ip02-swing-up", "duration": 15.0, "initial_state": {"x": 0.0}}
    done = wait_for(api, submit(api, swing_up_map(base)), ("done",))
    result = done["result"]
    values = [cell["values"] for cell in result["cells"]]
    assert values == [[math.pi - 1.0, 0.0], [math.pi - 1.0, 2.0], [math.pi, 0.0], [math.pi, 2.0]]
    assert result["cells"][2]["status"] == "never_caught"  # at rest hanging nothing moves
    assert result["counts"]["never_caught"] == 1 and sum(result["counts"].values()) == 4
    for cell in result["cells"]:  # each cell is the run of its own request
        theta, theta_dot = cell["values"]
        start = {"x": 0.0, "theta": theta, "theta_dot": theta_dot}
        replayed = api.post("/api/simulate", json={**base, "initial_state": start}).json()
        assert replayed["status"] == cell["status"]
        assert replayed["metrics"]["settling_time"] == cell["settling_time"]
        assert replayed["metrics"]["peak_force"] == cell["peak_force"]


def test_the_same_map_about_hanging_is_refused_for_a_balancing_law_naming_the_axis(api):
    response = api.post("/api/jobs", json=swing_up_map({"preset": "ip02", "duration": 15.0}))
    assert response.status_code == 422
    error = response.json()["detail"][0]
    assert error["loc"] == ["body", "map", "axes", 0, "from"]
    assert "normal form" in error["msg"]


def test_a_montecarlo_and_a_batch_job_run_too(api):
    mc = wait_for(api, submit(api, MONTECARLO), ("done",))
    assert mc["result"]["samples"] == 6 and len(mc["result"]["success_interval"]) == 2
    batch = {"kind": "batch", "base": {"duration": 1.0}, "grid": {"controller.gamma": [0.5, 2.0]}}
    done = wait_for(api, submit(api, batch), ("done",))
    assert [run["overrides"] for run in done["result"]["runs"]] == [
        {"controller.gamma": 0.5},
        {"controller.gamma": 2.0},
    ]


def test_a_tune_job_of_a_swing_up_answers_what_it_tuned_in_a_field_and_in_words(api):
    spec = {"kind": "tune", "base": {"preset": "ip02-swing-up"}, "budget": 72}
    result = wait_for(api, submit(api, spec), ("done",))["result"]
    assert result["tuned"] == "controller.catch"
    assert result["target"].startswith("the catch controller's gains (controller.catch), for ")
    assert result["controller"]["kind"] == "swingup" and result["feasible"] is True
    assert result["cases_held"] == result["case_count"] == 8
    assert result["controller"]["catch"]["beta"] != resolve(spec["base"]).controller.catch.beta


def test_the_list_shows_the_newest_first_without_results(api):
    first = submit(api, SMALL_MAP)["id"]
    second = submit(api, MONTECARLO)["id"]
    listed = api.get("/api/jobs").json()
    assert [job["id"] for job in listed[:2]] == [second, first]
    assert "result" not in listed[0]


def test_the_events_websocket_pushes_progress_until_the_end(api):
    job = submit(api, LONG_MAP | {"base": {"duration": 20.0}})
    with api.websocket_connect(f"{job['urls']['events']}?token={job['token']}") as ws:
        events = []
        while not events or events[-1]["status"] in ("queued", "running"):
            events.append(ws.receive_json())
    done = [event["progress"]["done"] for event in events]
    assert events[-1]["status"] == "done"
    assert done == sorted(done) and len(set(done)) > 2  # several steps of progress, in order
    assert events[-1]["progress"]["done"] == 400


def test_delete_cancels_a_running_job_quickly(api):
    ticket = submit(api, LONG_MAP)
    wait_for(api, ticket, ("running",))
    asked = time.monotonic()
    assert api.delete(f"/api/jobs/{ticket['id']}", headers=owned(ticket)).status_code == 200
    job = wait_for(api, ticket, ("cancelled",), timeout=5)
    assert time.monotonic() - asked < 2.0  # ~20 s of work were left
    assert job["progress"]["done"] < job["progress"]["total"]
    assert job["result"] is None


@pytest.mark.parametrize(
    ("spec", "loc"),
    [
        ({"kind": "tomography"}, ["body"]),
        (
            {"kind": "map", "axes": [{"path": "x", "from": 0, "to": 1}] * 2},
            ["body", "map", "axes", 1, "path"],
        ),
        (
            {**SMALL_MAP, "base": {"plant": {"cart_mass": -1}}},
            ["body", "map", "base", "plant", "cart_mass"],
        ),
        ({**MONTECARLO, "samples": 0}, ["body", "montecarlo", "samples"]),
        (
            {**MONTECARLO, "vary": {"plant.mass": {"dist": "uniform", "low": 0, "high": 1}}},
            ["body", "montecarlo", "vary", "plant.mass"],
        ),
    ],
)
def test_a_bad_spec_is_422_naming_the_field(api, spec, loc):
    response = api.post("/api/jobs", json=spec)
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == loc


def test_an_unknown_job_is_404(api):
    assert api.get("/api/jobs/nope").status_code == 404
    assert api.delete("/api/jobs/nope").status_code == 404


def test_a_full_queue_is_503_with_retry_after(tmp_path):
    with TestClient(make_app(data_dir=tmp_path, max_queued_jobs=0, retry_after=3)) as api:
        running = submit(api, LONG_MAP)
        response = api.post("/api/jobs", json=SMALL_MAP)
        assert response.status_code == 503
        assert response.headers["Retry-After"] == "3"
        assert "MAX_QUEUED_JOBS" in response.json()["detail"][0]["msg"]
        api.delete(f"/api/jobs/{running['id']}", headers=owned(running))


def test_a_restart_keeps_finished_jobs_and_reports_running_ones_interrupted(tmp_path):
    with TestClient(make_app(data_dir=tmp_path)) as api:
        small = submit(api, SMALL_MAP)
        finished = wait_for(api, small, ("done",))
        running = submit(api, LONG_MAP)
        wait_for(api, running, ("running",))
    with TestClient(make_app(data_dir=tmp_path)) as api:
        again = api.get(f"/api/jobs/{small['id']}", headers=owned(small)).json()
        assert again["status"] == "done" and again["result"] == finished["result"]
        interrupted = api.get(f"/api/jobs/{running['id']}", headers=owned(running)).json()
        assert interrupted["status"] == "interrupted"
        assert interrupted["result"] is None


def events_of(api: TestClient, job: dict) -> list[dict]:
    """The reports a job's events websocket sends until it ends."""
    with api.websocket_connect(f"{job['urls']['events']}?token={job['token']}") as ws:
        events = [ws.receive_json()]
        while events[-1]["status"] in ("queued", "running"):
            events.append(ws.receive_json())
    return events


def test_the_events_of_a_job_run_here_are_pushed_by_the_runner_not_polled(api, monkeypatch):
    # a poller would look once a minute
    monkeypatch.setattr(api.app.state.background.watch, "period", 60.0)
    started = time.monotonic()
    events = events_of(api, submit(api, LONG_MAP | {"base": {"duration": 20.0}}))  # ~4 s of work
    assert events[-1]["status"] == "done" and time.monotonic() - started < 50
    assert len({event["progress"]["done"] for event in events}) > 2  # steps between the looks


def test_the_events_of_a_job_another_process_runs_are_read_from_the_shared_store(tmp_path):
    with (
        TestClient(make_app(data_dir=tmp_path)) as runs,
        TestClient(make_app(data_dir=tmp_path)) as api,
    ):
        job = submit(runs, LONG_MAP | {"base": {"duration": 20.0}})
        events = events_of(api, job)
    done = [event["progress"]["done"] for event in events]
    assert events[-1]["status"] == "done" and done[-1] == 400
    assert done == sorted(done) and len(set(done)) > 2


def test_a_clients_flood_is_503_naming_the_limit_and_another_clients_first_job_is_taken(tmp_path):
    app = make_app(data_dir=tmp_path, max_client_active_jobs=2, max_queued_jobs=2)
    with TestClient(app, client=("10.0.0.2", 1)) as flooder:
        flood = [submit(flooder, LONG_MAP) for _ in range(2)]
        refused = flooder.post("/api/jobs", json=SMALL_MAP)
        assert refused.status_code == 503 and "Retry-After" in refused.headers
        assert "CARTPOLE_FTC_MAX_CLIENT_ACTIVE_JOBS" in refused.json()["detail"][0]["msg"]
        for address in ("10.0.0.3", "10.0.0.4"):  # the queue is full, but not of theirs
            first = TestClient(app, client=(address, 1)).post("/api/jobs", json=SMALL_MAP)
            assert first.status_code == 202, first.text
        for ticket in flood:
            flooder.delete(f"/api/jobs/{ticket['id']}", headers=owned(ticket))


def test_the_app_starts_with_a_fresh_store_when_its_file_is_damaged(tmp_path, caplog):
    (tmp_path / background.STORE_FILE).write_bytes(b"not a database" * 500)
    with TestClient(make_app(data_dir=tmp_path)) as api:
        assert api.get("/api/health").status_code == 200
        assert api.get("/api/jobs").json() == []
        wait_for(api, submit(api, SMALL_MAP), ("done",))
    (aside,) = tmp_path.glob(f"{background.STORE_FILE}.corrupt-*")
    assert aside.read_bytes() == b"not a database" * 500 and str(aside) in caplog.text


def counted(store, name: str, calls: list[str]):
    """The store's method ``name``, each call of it noted in ``calls``."""
    method = getattr(store, name)

    def call(*args):
        calls.append(name)
        return method(*args)

    return call


def test_the_sockets_following_jobs_another_process_runs_share_one_reader(tmp_path, monkeypatch):
    with (
        TestClient(make_app(data_dir=tmp_path)) as runs,
        TestClient(make_app(data_dir=tmp_path, max_client_streams=6)) as api,
    ):
        jobs = [submit(runs, LONG_MAP | {"base": {"duration": 20.0}}) for _ in range(2)]
        service = api.app.state.background
        urls = [f"{job['urls']['events']}?token={job['token']}" for job in jobs for _ in range(3)]
        with contextlib.ExitStack() as stack:
            sockets = [stack.enter_context(api.websocket_connect(url)) for url in urls]
            for ws in sockets:
                assert ws.receive_json()["status"] in ("queued", "running")
            reads: list[str] = []  # the store's reads of jobs by the app serving the sockets
            for name in ("get", "get_many"):
                monkeypatch.setattr(service.store, name, counted(service.store, name, reads))
            started = time.monotonic()
            time.sleep(2.0)
            periods = (time.monotonic() - started) / service.watch.period
        assert set(reads) == {"get_many"}  # never a socket's own read
        assert len(reads) <= periods + 1  # one read a period, for six sockets
        for job in jobs:
            runs.delete(f"/api/jobs/{job['id']}", headers=owned(job))
