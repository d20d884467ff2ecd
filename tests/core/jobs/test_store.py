"""Facts about the job store."""

from __future__ import annotations

import sqlite3
import time

from cartpole_ftc.jobs import store as store_module
from cartpole_ftc.jobs.store import JobStore


def test_a_job_goes_from_queued_to_running_to_done_with_its_result(tmp_path):
    store = JobStore(tmp_path / "deep" / "jobs.sqlite3")
    record = store.add("map", '{"kind": "map"}', total=10, client="1.2.3.4")
    assert (record.status, record.done, record.total) == ("queued", 0, 10)
    assert store.start(record.id)
    assert not store.beat(record.id, 4)
    assert store.get(record.id).status == "running"
    assert store.get(record.id).done == 4
    store.finish(record.id, "done", done=10, result='{"cells": []}')
    finished = store.get(record.id)
    assert (finished.status, finished.done) == ("done", 10)
    assert finished.finished >= finished.started >= finished.created
    assert store.result(record.id) == '{"cells": []}'


def test_the_file_is_in_wal_mode_and_survives_reopening(tmp_path):
    path = tmp_path / "jobs.sqlite3"
    store = JobStore(path)
    job_id = store.add("batch", "{}", total=1).id
    store.close()
    assert sqlite3.connect(path).execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert JobStore(path).get(job_id).kind == "batch"


def test_a_cancel_of_a_queued_job_ends_it_and_a_running_one_sees_the_flag(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    queued = store.add("map", "{}", total=1).id
    assert store.request_cancel(queued).status == "cancelled"
    assert not store.start(queued)
    running = store.add("map", "{}", total=1).id
    store.start(running)
    assert store.request_cancel(running).status == "running"
    assert store.beat(running, 0)


def test_an_active_job_whose_heartbeat_stopped_is_interrupted(tmp_path, monkeypatch):
    store = JobStore(tmp_path / "jobs.sqlite3")
    job_id = store.add("map", "{}", total=3).id
    store.start(job_id)
    monkeypatch.setattr(store_module, "STALE_AFTER", 0.0)
    time.sleep(0.01)
    reopened = JobStore(tmp_path / "jobs.sqlite3")  # as a restarted server would
    record = reopened.get(job_id)
    assert record.status == "interrupted"
    assert "stopped" in record.error


def test_finished_jobs_expire_by_age_then_by_total_size(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    ids = []
    for _ in range(3):
        job_id = store.add("map", "{}", total=1).id
        store.start(job_id)
        store.finish(job_id, "done", result="x" * 1000)
        ids.append(job_id)
    active = store.add("map", "{}", total=1).id
    assert store.expire(max_age=3600, max_bytes=2500) == 1
    assert store.get(ids[0]) is None and store.get(ids[1]) is not None
    assert store.expire(max_age=0, max_bytes=10**9) == 2
    assert [record.id for record in store.list()] == [active]
