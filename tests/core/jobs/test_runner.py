"""Facts about the job runner: results stored, cancel, a bounded queue, interrupted on close,
and listeners told of a job's changes."""

from __future__ import annotations

import json
import threading
import time

import pytest

from cartpole_ftc.analysis.map import MapSpec
from cartpole_ftc.executors import LocalExecutor, WorkersLostError
from cartpole_ftc.jobs.runner import BEAT, JobRunner, JobsFullError
from cartpole_ftc.jobs.store import FINISHED, JobStore
from cartpole_ftc.settings import Settings

SMALL = {
    "base": {"duration": 2.0},
    "axes": [
        {"path": "initial_state.x", "from": -1, "to": 1, "steps": 2},
        {"path": "initial_state.theta", "from": -1, "to": 1, "steps": 2},
    ],
}
# About 20 s of one core, in chunks of ~50 ms: long enough to cancel while it runs.
LONG = {**SMALL, "base": {"duration": 100.0}, "axes": [{**a, "steps": 20} for a in SMALL["axes"]]}


@pytest.fixture
def runner(tmp_path):
    executor = LocalExecutor(workers=2)
    runner = JobRunner(JobStore(tmp_path / "jobs.sqlite3"), lambda client: executor, queued=1)
    yield runner
    runner.close()
    executor.close()


def submit(runner: JobRunner, spec: dict, client: str = "") -> str:
    model = MapSpec.model_validate(spec)
    return runner.submit("map", model.model_dump_json(), model.prepare(Settings()), client).id


def wait_for(runner: JobRunner, job_id: str, statuses: tuple[str, ...], timeout: float = 60):
    deadline = time.monotonic() + timeout
    while (record := runner.store.get(job_id)).status not in statuses:
        assert time.monotonic() < deadline, record
        time.sleep(0.02)
    return record


def test_a_finished_job_has_its_result_and_progress_stored(runner):
    job_id = submit(runner, SMALL)
    record = wait_for(runner, job_id, ("done",))
    assert (record.done, record.total) == (4, 4)
    result = json.loads(runner.store.result(job_id))
    assert len(result["cells"]) == 4 and result["axes"][0]["from"] == -1


def test_progress_is_reported_while_a_job_runs_and_cancel_stops_it(runner):
    job_id = submit(runner, LONG)
    wait_for(runner, job_id, ("running",))
    deadline = time.monotonic() + 30
    while runner.store.get(job_id).done == 0:
        assert time.monotonic() < deadline
        time.sleep(0.05)
    asked = time.monotonic()
    runner.cancel(job_id)
    record = wait_for(runner, job_id, ("cancelled",), timeout=5)
    stopped = time.monotonic() - asked
    assert 0 < record.done < record.total
    assert stopped < 2.0, f"the job took {stopped:.2f} s to stop"  # it had ~20 s of work left


def test_a_full_queue_is_refused_with_the_limit_named(runner):
    first, second = submit(runner, LONG), submit(runner, LONG)
    with pytest.raises(JobsFullError, match="MAX_QUEUED_JOBS"):
        submit(runner, SMALL)
    runner.cancel(second)  # queued behind the first, which runs for ~20 s: cancelled at once
    assert runner.store.get(second).status == "cancelled"
    runner.cancel(first)
    assert wait_for(runner, first, ("cancelled",), timeout=5).status == "cancelled"


@pytest.fixture
def bounded(tmp_path):
    """A runner of 1 running and 5 queued jobs, at most 2 of them one client's."""
    executor = LocalExecutor(workers=2)
    store = JobStore(tmp_path / "jobs.sqlite3")
    runner = JobRunner(store, lambda client: executor, queued=5, client_active=2)
    yield runner
    runner.close()
    executor.close()


def test_a_client_may_have_only_so_many_jobs_and_its_flood_leaves_room_for_others(bounded):
    mine = [submit(bounded, LONG, "A") for _ in range(2)]
    with pytest.raises(JobsFullError, match=r"A has 2 jobs.*MAX_CLIENT_ACTIVE_JOBS"):
        submit(bounded, SMALL, "A")
    others = [submit(bounded, LONG, client) for client in ("B", "C")]
    for job_id in mine + others:
        bounded.cancel(job_id)


def test_a_clients_first_job_is_admitted_past_a_queue_full_of_others(bounded):
    full = [submit(bounded, LONG, client) for client in "AABBCC"]  # 6: the queue is full
    with pytest.raises(JobsFullError, match="MAX_QUEUED_JOBS"):
        submit(bounded, SMALL, "C")  # a client with jobs waits for room
    first = submit(bounded, SMALL, "D")  # one with none does not
    assert bounded.store.get(first).status in ("queued", "running")
    for job_id in full:
        bounded.cancel(job_id)
    assert wait_for(bounded, first, ("done",)).status == "done"


def test_a_job_past_the_wall_time_limit_is_stopped_and_failed_naming_it(tmp_path):
    executor = LocalExecutor(workers=2)
    runner = JobRunner(JobStore(tmp_path / "jobs.sqlite3"), lambda c: executor, max_seconds=0.5)
    job_id = submit(runner, LONG)  # ~20 s of work
    started = time.monotonic()
    record = wait_for(runner, job_id, FINISHED, timeout=10)
    runner.close()
    executor.close()
    assert time.monotonic() - started < 3.0
    assert record.status == "failed" and record.done < record.total
    assert "ran past 0.5 s" in record.error and "CARTPOLE_FTC_JOB_MAX_SECONDS" in record.error


def test_a_result_longer_than_a_client_may_keep_fails_the_job_naming_the_limit(tmp_path):
    executor = LocalExecutor(workers=2)
    runner = JobRunner(JobStore(tmp_path / "jobs.sqlite3"), lambda c: executor, max_result=1000)
    job_id = submit(runner, SMALL)
    record = wait_for(runner, job_id, FINISHED)
    runner.close()
    executor.close()
    assert record.status == "failed" and "CARTPOLE_FTC_JOB_CLIENT_STORE_MB" in record.error
    assert runner.store.result(job_id) is None


class LostExecutor(LocalExecutor):
    """An executor whose workers are gone (as when the bulk process is killed)."""

    def map(self, fn, items, **options):
        raise WorkersLostError("the bulk process ended during a call")


def test_a_job_whose_workers_are_lost_is_interrupted_not_failed(tmp_path):
    executor = LostExecutor(workers=1)
    runner = JobRunner(JobStore(tmp_path / "jobs.sqlite3"), lambda client: executor)
    record = wait_for(runner, submit(runner, SMALL), FINISHED)
    runner.close()
    executor.close()
    assert record.status == "interrupted" and "workers were lost" in record.error


def test_closing_the_runner_marks_the_running_job_interrupted(tmp_path):
    executor = LocalExecutor(workers=2)
    runner = JobRunner(JobStore(tmp_path / "jobs.sqlite3"), lambda client: executor)
    job_id = submit(runner, LONG)
    wait_for(runner, job_id, ("running",))
    runner.close()
    executor.close()
    assert JobStore(tmp_path / "jobs.sqlite3").get(job_id).status == "interrupted"


class Heard:
    """A listener that keeps the records it is told; ``ended`` is set by a finished one."""

    def __init__(self, fail: bool = False) -> None:
        self.records: list = []
        self.fail = fail
        self.ended = threading.Event()

    def __call__(self, record) -> None:
        self.records.append(record)
        if record.status in FINISHED:
            self.ended.set()
        if self.fail:
            raise RuntimeError("a listener's bug")


def submit_heard(runner: JobRunner, spec: dict, *listeners: Heard) -> str:
    model = MapSpec.model_validate(spec)
    work = model.prepare(Settings())
    first, *others = listeners
    job_id = runner.submit("map", model.model_dump_json(), work, listener=first).id
    for listener in others:
        assert runner.subscribe(job_id, listener)
    return job_id


class PacedExecutor(LocalExecutor):
    """One worker that rests ``pause`` s after each chunk, so a heartbeat sees the progress
    move however fast the machine is."""

    def __init__(self, pause: float) -> None:
        super().__init__(workers=1)
        self.pause = pause

    def map(self, fn, items, **options):
        def paced(item):
            result = fn(item)
            time.sleep(self.pause)
            return result

        return super().map(paced, items, **options)


def test_a_listener_hears_the_start_the_progress_in_order_and_the_end_last(tmp_path):
    executor = PacedExecutor(pause=BEAT / 2)
    runner = JobRunner(JobStore(tmp_path / "jobs.sqlite3"), lambda client: executor, queued=1)
    heard = Heard()
    several_chunks = {**LONG, "axes": [{**axis, "steps": 8} for axis in LONG["axes"]]}
    try:  # 22 chunks, so at least 2.2 s of rests: about ten beats
        job_id = submit_heard(runner, several_chunks, heard)
        assert heard.ended.wait(60)
        wait_for(runner, job_id, ("done",))
        statuses = [record.status for record in heard.records]
        assert statuses[0] == "running" and statuses[-1] == "done"
        assert set(statuses[:-1]) == {"running"}  # one end, and nothing after it
        done = [record.done for record in heard.records]
        assert done == sorted(done) and len(set(done)) > 2  # several steps, never backwards
        assert heard.records[-1] == runner.store.get(job_id)  # the end is the record as stored
    finally:
        runner.close()


def test_a_listener_that_raises_is_dropped_and_the_job_and_the_others_carry_on(runner):
    failing, heard = Heard(fail=True), Heard()
    job_id = submit_heard(runner, SMALL, failing, heard)
    assert heard.ended.wait(60)
    assert wait_for(runner, job_id, ("done",)).done == 4
    assert len(failing.records) == 1  # called once, then unsubscribed
    assert heard.records[-1].status == "done"


def test_unsubscribe_stops_the_calls(runner):
    heard = Heard()
    job_id = submit_heard(runner, LONG, heard)
    deadline = time.monotonic() + 30
    while not any(record.done for record in heard.records):
        assert time.monotonic() < deadline
        time.sleep(0.02)
    runner.unsubscribe(job_id, heard)
    told = len(heard.records)
    later = heard.records[-1].done
    while runner.store.get(job_id).done <= later:  # more progress than it was told: beats went by
        assert time.monotonic() < deadline
        time.sleep(0.02)
    runner.cancel(job_id)
    wait_for(runner, job_id, ("cancelled",))
    assert len(heard.records) == told


def test_a_job_cancelled_while_queued_ends_for_its_listeners_at_once(runner):
    running, queued = Heard(), Heard()
    first = submit_heard(runner, LONG, running)
    second = submit_heard(runner, SMALL, queued)
    runner.cancel(second)
    assert queued.ended.is_set() and queued.records[-1].status == "cancelled"
    runner.cancel(first)
    assert running.ended.wait(5)


def test_there_is_nothing_to_subscribe_to_once_a_job_has_ended(runner):
    heard = Heard()
    job_id = submit_heard(runner, SMALL, heard)
    assert heard.ended.wait(60)
    wait_for(runner, job_id, ("done",))
    assert not runner.subscribe(job_id, Heard())
