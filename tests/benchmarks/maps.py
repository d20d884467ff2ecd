"""Benchmark of maps and Monte Carlo: ``python -m tests.benchmarks.maps [--no-dask]``.

Prints the time of a 100 × 100 region-of-attraction map of scenario-1 (duration 20 s) on the
local pool [goal ≤ 30 s on 2 cores], of a 1,000-sample Monte Carlo (reported beside it), how
long a cancel takes to stop a running map [goal ≤ 0.5 s], and the same Monte Carlo on a
Dask LocalCluster of two single-threaded worker processes, with its overhead against the
local pool (what moving the runs to a cluster costs).
"""

from __future__ import annotations

import os
import threading
import time

from cartpole_ftc.analysis.map import MapSpec, run_map
from cartpole_ftc.analysis.montecarlo import MonteCarloSpec, run_montecarlo
from cartpole_ftc.executors import CancelledError, Executor, LocalExecutor
from cartpole_ftc.settings import Settings
from tests.benchmarks.arguments import benchmark_parser

WORKERS = 2
MAP = {
    "base": {"preset": "scenario-1", "duration": 20.0},
    "axes": [
        {"path": "initial_state.x", "from": -3.0, "to": 3.0, "steps": 100},
        {"path": "initial_state.theta", "from": -1.4, "to": 1.4, "steps": 100},
    ],
}
MONTECARLO = {
    "base": {
        "preset": "scenario-1",
        "duration": 20.0,
        "disturbance": {"kind": "sine", "t_start": 0.0},
    },
    "samples": 1000,
    "seed": 1,
    "vary": {
        "plant.cart_mass": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True},
        "plant.pole_mass": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True},
        "plant.pole_length": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True},
        "disturbance.amplitude": {"dist": "uniform", "low": 0.0, "high": 5.0},
        "disturbance.frequency": {"dist": "uniform", "low": 0.5, "high": 5.0},
    },
}


class Clock:
    """Wall time and this process's CPU time (all its threads) since it was made."""

    def __init__(self) -> None:
        self.wall, self.cpu = time.perf_counter(), time.process_time()

    def seconds(self) -> float:
        """Wall seconds so far."""
        return time.perf_counter() - self.wall

    def read(self) -> str:
        """'wall W s, CPU C s (C/2 s on 2 idle cores)'."""
        cpu = time.process_time() - self.cpu
        return (
            f"wall {self.seconds():.2f} s, CPU {cpu:.2f} s "
            f"(so {cpu / WORKERS:.2f} s on {WORKERS} idle cores)"
        )


def timed_map(executor: Executor) -> tuple[str, str]:
    """Wall and CPU time of the 100 × 100 map (validation included), and its counts."""
    clock = Clock()
    result = run_map(MapSpec.model_validate(MAP), executor, Settings())
    return clock.read(), str(result.counts)


def timed_montecarlo(executor: Executor) -> tuple[str, float, str]:
    """Wall and CPU time, wall seconds alone, and the success rate of the Monte Carlo."""
    clock = Clock()
    result = run_montecarlo(MonteCarloSpec.model_validate(MONTECARLO), executor, Settings())
    low, high = result.success_interval
    rate = f"success {result.success_rate:.3f} [{low:.3f}, {high:.3f}]"
    return clock.read(), clock.seconds(), rate


def cancel_latency(executor: Executor, after: float = 1.0) -> float:
    """Seconds from setting the cancel flag of a running map until the map has stopped."""
    work = MapSpec.model_validate(MAP).prepare(Settings())  # validated before the timer runs
    cancel = threading.Event()
    asked: list[float] = []

    def stop() -> None:
        asked.append(time.perf_counter())
        cancel.set()

    threading.Timer(after, stop).start()
    try:
        work.execute(executor, cancel=cancel)
    except CancelledError:
        return time.perf_counter() - asked[0]
    raise RuntimeError("the map finished before it was cancelled")


def main(argv: list[str] | None = None) -> None:
    """Run the benchmarks and print one line each."""
    parser = benchmark_parser("tests.benchmarks.maps", __doc__)
    parser.add_argument("--no-dask", action="store_true", help="skip the LocalCluster")
    args = parser.parse_args(argv)
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    local = LocalExecutor(WORKERS)
    run_map(
        MapSpec.model_validate({**MAP, "axes": [{**a, "steps": 2} for a in MAP["axes"]]}),
        local,
        Settings(),
    )
    seconds, counts = timed_map(local)
    print(f"map 100 x 100 of scenario-1, 20 s, {WORKERS} workers: {seconds}")
    print(f"   {counts}   [goal <= 30 s]")
    timing, local_mc, summary = timed_montecarlo(local)
    print(f"Monte Carlo 1,000 samples, 20 s, {WORKERS} workers: {timing} ({summary})")
    print(
        f"cancel of a running map: stopped {cancel_latency(local):.3f} s after the flag"
        "   [goal <= 0.5 s]"
    )
    local.close()
    if not args.no_dask:
        dask_overhead(local_mc)
    print(f"load average after: {os.getloadavg()[0]:.1f}")


def dask_overhead(local_seconds: float) -> None:
    """The Monte Carlo on a LocalCluster of worker processes, against the local pool."""
    from distributed import LocalCluster

    from cartpole_ftc.executors.dask import DaskExecutor

    with LocalCluster(
        n_workers=WORKERS, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        remote = DaskExecutor(cluster.scheduler_address)
        run_montecarlo(
            MonteCarloSpec.model_validate({**MONTECARLO, "samples": 4}), remote, Settings()
        )
        _, seconds, summary = timed_montecarlo(remote)
        remote.close()
    overhead = seconds - local_seconds
    print(
        f"Monte Carlo 1,000 samples on a LocalCluster ({WORKERS} processes x 1 thread): "
        f"{seconds:.2f} s ({summary}); overhead vs the local pool {overhead:+.2f} s "
        f"({overhead / local_seconds:+.0%})"
    )


if __name__ == "__main__":
    main()
