"""The Dask executor on a real LocalCluster of worker processes: the same results as the
local pool, and a cancel that stops the cluster's tasks."""

from __future__ import annotations

import threading
import time

import pytest

from cartpole_ftc.analysis.map import MapSpec, run_map
from cartpole_ftc.analysis.montecarlo import MonteCarloSpec, run_montecarlo
from cartpole_ftc.executors import CancelledError, LocalExecutor
from cartpole_ftc.settings import Settings

pytestmark = pytest.mark.slow  # a cluster of worker processes: seconds to start and to stop

MONTECARLO = {
    "base": {"preset": "scenario-1", "duration": 5.0},
    "samples": 40,
    "seed": 11,
    "vary": {
        "plant.cart_mass": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True},
        "initial_state.theta": {"dist": "uniform", "low": 0.8, "high": 1.45},
    },
}
MAP = {
    "base": {"preset": "scenario-1", "duration": 5.0},
    "axes": [
        {"path": "initial_state.x", "from": -3, "to": 3, "steps": 5},
        {"path": "initial_state.theta", "from": -1.4, "to": 1.4, "steps": 5},
    ],
}


@pytest.fixture(scope="module")
def cluster():
    # Imported here, not with the module: every run collects this module, and only the slow
    # tier starts a cluster.
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        yield cluster


@pytest.fixture(scope="module")
def remote(cluster):
    from cartpole_ftc.executors.dask import DaskExecutor

    executor = DaskExecutor(cluster.scheduler_address)
    yield executor
    executor.close()


@pytest.fixture(scope="module")
def local():
    executor = LocalExecutor(workers=2)
    yield executor
    executor.close()


def test_a_seeded_montecarlo_is_identical_locally_and_on_the_cluster(remote, local):
    spec = MonteCarloSpec.model_validate(MONTECARLO)
    there = run_montecarlo(spec, remote, Settings())
    here = run_montecarlo(spec, local, Settings())
    assert there.model_dump_json() == here.model_dump_json()
    assert len(set(there.statuses)) > 1  # the runs differ: not a trivially equal result


def test_a_map_is_identical_locally_and_on_the_cluster_with_the_same_progress(remote, local):
    spec = MapSpec.model_validate(MAP)
    counted: list[int] = []
    there = run_map(spec, remote, Settings(), on_runs=counted.append)
    here = run_map(spec, local, Settings())
    assert there.model_dump_json() == here.model_dump_json()
    assert sum(counted) == 25


def slow_chunk(seconds: float) -> float:
    time.sleep(seconds)
    return seconds


def test_cancel_stops_the_clusters_tasks(remote):
    cancel = threading.Event()
    started = time.monotonic()
    threading.Timer(0.5, cancel.set).start()
    with pytest.raises(CancelledError):
        remote.map(slow_chunk, [0.2] * 200, cancel=cancel)  # 20 s of work on two workers
    assert time.monotonic() - started < 2.0

    def tasks(dask_scheduler) -> int:
        return len(dask_scheduler.tasks)

    deadline = time.monotonic() + 5
    while remote.client.run_on_scheduler(tasks) > 0:
        assert time.monotonic() < deadline, "tasks left on the cluster after cancel"
        time.sleep(0.05)
