"""A job is its submitter's: its token reads, cancels, deletes and follows it; the listing
shows a caller its own jobs; anyone else gets 404, as for a job that does not exist."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from .support import make_app
from .test_background import LONG_MAP, SMALL_MAP, owned, submit, wait_for

ALICE = ("10.0.0.2", 50000)
BOB = ("10.0.0.3", 50000)


@pytest.fixture
def app(tmp_path):
    app = make_app(data_dir=tmp_path)
    with TestClient(app):  # the lifespan, once; the clients below share it
        yield app


def client(app, address) -> TestClient:
    return TestClient(app, client=address)


def test_the_202_answer_carries_the_id_and_a_secret_token(app):
    first, second = submit(client(app, ALICE), SMALL_MAP), submit(client(app, ALICE), SMALL_MAP)
    assert len(first["id"]) == 32 and len(first["token"]) >= 32
    assert first["token"] != second["token"]
    record = app.state.background.store.get(first["id"])
    assert record.owner and first["token"] not in (record.owner, record.spec)  # a hash is kept


def test_another_client_can_neither_read_nor_cancel_nor_list_a_job(app):
    alice, bob = client(app, ALICE), client(app, BOB)
    job = submit(alice, LONG_MAP)
    url = f"/api/jobs/{job['id']}"
    for answer in (bob.get(url), bob.delete(url), bob.get(url, headers={"X-Job-Token": "x"})):
        assert answer.status_code == 404
        assert answer.json()["detail"] == alice.get("/api/jobs/nope").json()["detail"].replace(
            "'nope'", repr(job["id"])
        )  # the very answer a job that never existed gets: nothing confirmed
    assert bob.get("/api/jobs").json() == []
    assert [listed["id"] for listed in alice.get("/api/jobs").json()] == [job["id"]]
    assert "token" not in alice.get("/api/jobs").json()[0]
    assert wait_for(alice, job, ("running",))["status"] == "running"  # Bob's DELETE did nothing
    assert alice.delete(url, headers=owned(job)).status_code == 200


def test_the_address_alone_lists_but_does_not_read(app):
    alice = client(app, ALICE)
    job = submit(alice, SMALL_MAP)
    assert alice.get(f"/api/jobs/{job['id']}").status_code == 404
    assert alice.get(f"/api/jobs/{job['id']}?token={job['token']}").status_code == 200


def test_a_token_lists_its_job_from_any_address(app):
    job = submit(client(app, ALICE), SMALL_MAP)
    other = submit(client(app, ALICE), SMALL_MAP)
    bob = client(app, BOB)
    listed = bob.get("/api/jobs", headers=owned(job)).json()
    assert [item["id"] for item in listed] == [job["id"]]
    both = bob.get("/api/jobs", headers={"X-Job-Token": f"{job['token']}, {other['token']}"})
    assert {item["id"] for item in both.json()} == {job["id"], other["id"]}


def test_delete_of_a_finished_job_removes_it_and_its_result(app):
    alice = client(app, ALICE)
    job = submit(alice, SMALL_MAP)
    wait_for(alice, job, ("done",))
    url = f"/api/jobs/{job['id']}"
    deleted = alice.delete(url, headers=owned(job))
    assert deleted.status_code == 200 and deleted.json()["status"] == "done"
    assert alice.get(url, headers=owned(job)).status_code == 404
    assert app.state.background.store.get(job["id"]) is None
    assert alice.get("/api/jobs").json() == []


def test_the_events_websocket_needs_the_token(app):
    alice = client(app, ALICE)
    job = submit(alice, SMALL_MAP)
    with alice.websocket_connect(job["urls"]["events"]) as ws:
        assert ws.receive_json() == {
            "type": "error",
            "detail": f"no job {job['id']!r} of yours (it never existed, has expired or is "
            "another's)",
        }
    with alice.websocket_connect(f"{job['urls']['events']}?token={job['token']}") as ws:
        assert ws.receive_json()["id"] == job["id"]


def test_the_events_websocket_refuses_a_foreign_or_null_origin(app):
    alice = client(app, ALICE)
    job = submit(alice, SMALL_MAP)
    url = f"{job['urls']['events']}?token={job['token']}"
    for origin in ("http://evil.example", "null"):
        with (
            pytest.raises(WebSocketDisconnect) as closed,
            alice.websocket_connect(url, headers={"Origin": origin}) as ws,
        ):
            ws.receive_json()
        assert closed.value.code == 1008


def test_the_events_websockets_count_against_the_clients_streams(tmp_path):
    app = make_app(data_dir=tmp_path, max_client_streams=2)
    with TestClient(app, client=ALICE) as alice:
        job = submit(alice, LONG_MAP)
        url = f"{job['urls']['events']}?token={job['token']}"
        with alice.websocket_connect(url) as one, alice.websocket_connect(url) as two:
            one.receive_json(), two.receive_json()
            with alice.websocket_connect(url) as three:
                refused = three.receive_json()
                assert "CARTPOLE_FTC_MAX_CLIENT_STREAMS" in refused["detail"][0]["msg"]
            with client(app, BOB).websocket_connect(url) as other:  # another client's own
                assert other.receive_json()["id"] == job["id"]
        alice.delete(f"/api/jobs/{job['id']}", headers=owned(job))


def test_a_batch_whose_trajectories_a_client_could_not_keep_is_refused_413_up_front(tmp_path):
    app = make_app(data_dir=tmp_path, job_client_store_mb=1)
    # 20 runs of 10 s at 10 ms: 20 × 1,001 samples, at least 2 MB of JSON.
    runs = [{"initial_state": {"theta": 0.1 + 0.01 * i}} for i in range(20)]
    big = {"kind": "batch", "base": {"duration": 10.0}, "runs": runs}
    with TestClient(app) as api:
        refused = api.post("/api/jobs", json={**big, "include_trajectories": True})
        assert refused.status_code == 413
        message = refused.json()["detail"][0]["msg"]
        assert "20020 trajectory samples" in message
        assert "CARTPOLE_FTC_JOB_CLIENT_STORE_MB" in message
        assert api.get("/api/jobs").json() == []  # nothing was queued
        assert api.post("/api/jobs", json=big).status_code == 202  # summaries only: kept
