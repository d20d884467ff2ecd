"""Benchmark of the service under load: ``python -m tests.benchmarks.service [--runs N]``.

Starts ``serve`` (the API alone) in a process of its own on a free loopback port, posts a
batch of 1,000 ``scenario-1`` runs (40 s each) and, while it executes, times
``GET /api/health`` every 20 ms (goal: every answer < 100 ms): the batch runs in the bulk
process, so the server's loop stays free. Prints the batch's wall time and the health
answers' median, p95 and max.
"""

from __future__ import annotations

import asyncio
import statistics

from cartpole_ftc.classroom.server import server_process
from tests.benchmarks.arguments import benchmark_parser
from tests.support.health import health_during_batch


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its numbers."""
    parser = benchmark_parser("tests.benchmarks.service", __doc__)
    parser.add_argument("--runs", type=int, default=1000, help="runs in the batch (1000)")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error(f"--runs {args.runs}: must be 1 or more")
    with server_process(viewer=False) as served:
        latencies, elapsed = asyncio.run(health_during_batch(served.url, args.runs))
    if not latencies:
        raise SystemExit(f"the batch of {args.runs} runs ended before health was asked")
    ms = sorted(1e3 * s for s in latencies)
    print(
        f"batch of {args.runs} scenario-1 runs: {elapsed:.2f} s; GET /api/health meanwhile: "
        f"{len(ms)} answers, median {statistics.median(ms):.1f} ms, "
        f"p95 {ms[int(0.95 * (len(ms) - 1))]:.1f} ms, max {ms[-1]:.1f} ms   [goal < 100 ms]"
    )


if __name__ == "__main__":
    main()
