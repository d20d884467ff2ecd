"""Facts about the job store."""

from __future__ import annotations

import sqlite3
import time

import pytest

from cartpole_ftc.jobs import store as store_module
from cartpole_ftc.jobs.store import MAX_BEST, JobStore, open_store

# The file as the first version of the store made it: no ``best`` column, user_version 0.
VERSION_1 = """
CREATE TABLE jobs (
    id TEXT PRIMARY KEY, kind TEXT NOT NULL, client TEXT NOT NULL, status TEXT NOT NULL,
    spec TEXT NOT NULL, total INTEGER NOT NULL, done INTEGER NOT NULL DEFAULT 0,
    created REAL NOT NULL, started REAL, finished REAL, heartbeat REAL NOT NULL,
    cancel INTEGER NOT NULL DEFAULT 0, error TEXT, result TEXT, size INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX jobs_created ON jobs (created);
INSERT INTO jobs (id, kind, client, status, spec, total, done, created, started, finished,
                  heartbeat, result, size)
VALUES ('old', 'map', '', 'done', '{}', 4, 4, 1.0, 2.0, 3.0, 3.0, '{"cells": []}', 13);
"""
BEST = '{"objective": 4.12, "objective_kind": "settling_time", "beta": [1, 0.3, 4, 74]}'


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


def test_the_best_so_far_is_kept_with_the_progress_and_after_the_end(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    job_id = store.add("tune", "{}", total=100).id
    store.start(job_id)
    assert store.get(job_id).best is None
    store.beat(job_id, 8, BEST)
    assert (store.get(job_id).done, store.get(job_id).best) == (8, BEST)
    store.beat(job_id, 16)  # no news: the best so far stays
    assert (store.get(job_id).done, store.get(job_id).best) == (16, BEST)
    better = BEST.replace("4.12", "3.9")
    store.finish(job_id, "cancelled", done=20, best=better)
    store.close()
    assert JobStore(tmp_path / "jobs.sqlite3").get(job_id).best == better


def test_a_best_so_far_longer_than_the_limit_is_refused(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    job_id = store.add("tune", "{}", total=1).id
    with pytest.raises(ValueError, match=f"at most {MAX_BEST}"):
        store.beat(job_id, 0, "x" * (MAX_BEST + 1))


def test_a_file_of_the_first_version_opens_with_its_jobs_and_takes_a_best(tmp_path):
    path = tmp_path / "jobs.sqlite3"
    old = sqlite3.connect(path)
    old.executescript(VERSION_1)
    old.close()
    store = JobStore(path)
    record = store.get("old")
    assert (record.kind, record.status, record.done, record.best) == ("map", "done", 4, None)
    assert store.result("old") == '{"cells": []}'
    job_id = store.add("tune", "{}", total=10).id
    store.start(job_id)
    store.beat(job_id, 5, BEST)
    assert store.get(job_id).best == BEST
    store.close()
    again = JobStore(path)  # a second opening finds it current and changes nothing
    assert [r.id for r in again.list()] == [job_id, "old"]
    version = sqlite3.connect(path).execute("PRAGMA user_version").fetchone()[0]
    assert version == store_module.VERSION


def finished(store: JobStore, client: str, size: int) -> str:
    """A done job of ``client`` whose result is ``size`` characters (spec: 2)."""
    job_id = store.add("batch", "{}", total=1, client=client).id
    store.start(job_id)
    store.finish(job_id, "done", result="x" * size)
    return job_id


def test_a_flooding_clients_oldest_results_go_first_not_anothers(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    alices = finished(store, "A", 1000)  # the oldest of all
    bobs = [finished(store, "B", 1290) for _ in range(2)]
    assert store.expire(max_age=3600, max_bytes=3000) == 1
    assert store.get(alices) is not None  # not the oldest of all, but the flooder's oldest
    assert store.get(bobs[0]) is None and store.get(bobs[1]) is not None


def test_each_client_keeps_at_most_its_share(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    bobs = [finished(store, "B", 500) for _ in range(3)]
    alices = finished(store, "A", 500)
    assert store.expire(max_age=3600, max_bytes=10**9, client_bytes=1100) == 1
    assert [store.get(job_id) is None for job_id in bobs] == [True, False, False]
    assert store.get(alices) is not None
    assert store.stored("B") == 2 * 502 and store.stored("A") == 502


def test_a_cancelled_jobs_spec_counts_towards_the_size(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    job_id = store.add("batch", "s" * 5000, total=1, client="B").id
    store.request_cancel(job_id)
    assert store.stored("B") == 5000
    assert store.expire(max_age=3600, max_bytes=4000) == 1 and store.get(job_id) is None


def test_delete_removes_a_finished_job_and_its_result_but_not_an_active_one(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    done = finished(store, "A", 10)
    active = store.add("map", "{}", total=1, client="A").id
    assert store.delete(done) and store.get(done) is None and store.result(done) is None
    assert not store.delete(active) and store.get(active).status == "queued"
    assert not store.delete("nope")


def test_the_listing_of_a_client_or_of_owners_shows_only_theirs(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    mine = store.add("map", "{}", total=1, client="A", owner="h1").id
    held = store.add("map", "{}", total=1, client="B", owner="h2").id
    store.add("map", "{}", total=1, client="C", owner="h3")
    assert [r.id for r in store.list(client="A")] == [mine]
    assert [r.id for r in store.list(client="A", owners=["h2"])] == [held, mine]
    assert len(store.list()) == 3


@pytest.mark.parametrize("damage", ["garbled", "truncated"])
def test_a_damaged_file_is_moved_aside_and_a_fresh_store_opened(tmp_path, damage, caplog):
    path = tmp_path / "jobs.sqlite3"
    store = JobStore(path)
    for _ in range(50):
        finished(store, "A", 4000)
    store.close()
    data = path.read_bytes()
    path.write_bytes(b"\x5a" * 4096 + data[4096:] if damage == "garbled" else data[:9000])
    (tmp_path / "jobs.sqlite3-wal").unlink(missing_ok=True)
    with pytest.raises(sqlite3.DatabaseError):  # what the service met before
        JobStore(path).check()
    fresh = open_store(path)
    assert fresh.list() == []
    (aside,) = tmp_path.glob("jobs.sqlite3.corrupt-*[0-9]")  # its journal beside it, if any
    assert aside.read_bytes()[4096:9000] == data[4096:9000]  # kept as it was, for inspection
    assert str(aside) in caplog.text and "could not be read" in caplog.text
    assert fresh.add("map", "{}", total=1).status == "queued"


def test_a_result_is_read_a_chunk_at_a_time_as_it_was_when_the_reading_began(tmp_path):
    store = JobStore(tmp_path / "jobs.sqlite3")
    text = '{"runs": [' + ",".join(f'"{i}·"' for i in range(20_000)) + "]}"  # not ASCII only
    job_id = store.add("batch", "{}", total=1).id
    store.start(job_id)
    store.finish(job_id, "done", result=text)
    chunks = store.result_chunks(job_id, size=4096)
    first = next(chunks)
    assert store.delete(job_id)  # deleted while it is being read: the reader sees it whole
    data = first + b"".join(chunks)
    assert len(first) == 4096 and data.decode() == text
    assert store.result_chunks(job_id) is None
    assert store.result_chunks(store.add("map", "{}", total=1).id) is None  # no result yet


def test_a_store_busy_in_another_process_is_not_taken_for_a_damaged_one(tmp_path, monkeypatch):
    path = tmp_path / "jobs.sqlite3"
    job_id = finished(JobStore(path), "A", 10)
    holder = sqlite3.connect(path, isolation_level=None)
    holder.execute("BEGIN EXCLUSIVE")  # another process writing, for longer than we wait
    monkeypatch.setattr(store_module, "BUSY_TIMEOUT", 0.1)
    with pytest.raises(sqlite3.OperationalError, match="locked"):
        open_store(path)
    holder.execute("ROLLBACK")
    assert not list(tmp_path.glob("*corrupt*"))
    assert open_store(path).get(job_id).status == "done"
