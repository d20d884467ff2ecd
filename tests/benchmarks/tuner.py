"""Benchmark of the tuner: ``python -m tests.benchmarks.tuner [--budget N] [--seed S]``.

From the hand-tuned gains (preset ``hand-tuned``, the request's default), with the default
cases (the 8 corners of ±20 % on M, m, l, the chapter's initial state) and a budget of
3,000 runs, it reports the worst-case settling time of the start and of the tuned gains over
the corners, their peak |u| and max |x| against the limits (300 N, 10 m), the runs spent,
the wall time and the CPU time of all threads, and the goal (worst case ≤ 4.0 s in ≤ 60 s on
2 cores). Then it starts the same search again, cancels it after one second and measures
how long the work takes to stop.

Wall time depends on what else runs on the machine; the CPU time does much less, and CPU
time / workers is what the wall time would be on otherwise idle cores.
"""

from __future__ import annotations

import os
import threading
import time

from pydantic import ValidationError

from cartpole_ftc.analysis.tune import TuneResult, TuneSpec, tune
from cartpole_ftc.executors import CancelledError, LocalExecutor
from cartpole_ftc.settings import get_settings
from tests.benchmarks.arguments import benchmark_parser

START = {"preset": "hand-tuned"}  # the gains scenario-1 had before they were tuned
GOAL_SETTLING = 4.0  # s, worst case over the corners
GOAL_SECONDS = 60.0  # s on 2 cores


def timed_tune(spec: TuneSpec, workers: int) -> tuple[TuneResult, float, float]:
    """(result, wall s, CPU s of the whole process) of one search."""
    executor = LocalExecutor(workers)
    wall, cpu = time.perf_counter(), time.process_time()
    try:
        result = tune(spec, executor)
    finally:
        executor.close()
    return result, time.perf_counter() - wall, time.process_time() - cpu


def cancel_latency(spec: TuneSpec, workers: int, after: float = 1.0) -> float:
    """Seconds from setting the cancel flag until the search has stopped all its work."""
    cancel = threading.Event()
    executor = LocalExecutor(workers)
    stopped: list[float] = []

    def search() -> None:
        try:
            tune(spec, executor, cancel=cancel)
        except CancelledError:
            stopped.append(time.perf_counter())

    thread = threading.Thread(target=search)
    thread.start()
    time.sleep(after)
    asked = time.perf_counter()
    cancel.set()
    thread.join()
    executor.close()
    return (stopped[0] if stopped else time.perf_counter()) - asked


def report(result: TuneResult, spec: TuneSpec, wall: float, cpu: float, workers: int) -> list[str]:
    """The benchmark's lines for one search."""
    worst_u = max(c.metrics.peak_force for c in result.cases)
    worst_x = max(c.metrics.max_cart_excursion for c in result.cases)
    objective = result.objective
    reached = objective is not None and objective <= GOAL_SETTLING
    return [
        f"start (hand-tuned gains): worst-case settling {result.start_objective} s",
        f"tuned: beta = {[round(b, 4) for b in result.controller.beta]}",
        f"tuned: worst-case settling {objective} s over {len(result.cases)} cases, "
        f"peak |u| {worst_u:.1f} N (limit {result.peak_force_limit:g} N), "
        f"max |x| {worst_x:.2f} m (limit {result.excursion_limit:g} m)",
        f"runs: {result.evaluations} of {result.budget}, {result.generations} generations; "
        f"stopped: {result.stopped}",
        f"wall: {wall:.1f} s on {workers} workers; CPU (all threads): {cpu:.1f} s, "
        f"so {cpu / workers:.1f} s on {workers} idle cores",
        f"goal: worst case ≤ {GOAL_SETTLING} s: {'yes' if reached else 'NO'}; "
        f"≤ {GOAL_SECONDS:.0f} s: wall {'yes' if wall <= GOAL_SECONDS else 'NO'}, "
        f"CPU/{workers} {'yes' if cpu / workers <= GOAL_SECONDS else 'NO'}",
    ]


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its report."""
    parser = benchmark_parser("tests.benchmarks.tuner", __doc__)
    parser.add_argument("--budget", type=int, default=3000, help="runs (default 3000)")
    parser.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    parser.add_argument("--workers", type=int, default=get_settings().workers)
    args = parser.parse_args(argv)
    spec = TuneSpec(base=START, budget=args.budget, seed=args.seed)
    try:
        spec.prepare()  # a budget too small for one generation is refused before the timing
    except ValidationError as error:
        parser.error(f"--budget {args.budget}: {error.errors()[0]['msg']}")
    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    timed_tune(TuneSpec(budget=24, seed=args.seed, popsize=2), 1)  # load the compiled loop
    result, wall, cpu = timed_tune(spec, args.workers)
    for line in report(result, spec, wall, cpu, args.workers):
        print(line)
    print(f"cancel: the work stopped {cancel_latency(spec, args.workers):.3f} s after cancel")
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
