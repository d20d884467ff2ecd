"""Facts about the job runner: results stored, cancel, a bounded queue, interrupted on close."""

from __future__ import annotations

import json
import time

import pytest

from cartpole_ftc.analysis.map import MapSpec
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.jobs.runner import JobRunner, JobsFullError
from cartpole_ftc.jobs.store import JobStore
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


def submit(runner: JobRunner, spec: dict) -> str:
    model = MapSpec.model_validate(spec)
    return runner.submit("map", model.model_dump_json(), model.prepare(Settings())).id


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
    runner.cancel(first)
    runner.cancel(second)
    assert runner.store.get(second).status == "cancelled"


def test_closing_the_runner_marks_the_running_job_interrupted(tmp_path):
    executor = LocalExecutor(workers=2)
    runner = JobRunner(JobStore(tmp_path / "jobs.sqlite3"), lambda client: executor)
    job_id = submit(runner, LONG)
    wait_for(runner, job_id, ("running",))
    runner.close()
    executor.close()
    assert JobStore(tmp_path / "jobs.sqlite3").get(job_id).status == "interrupted"
