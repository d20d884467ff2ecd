"""Benchmark of the swing-up and catch: ``python -m tests.benchmarks.swing_up``.

Prints, for the two IP02 swing-up presets (hanging at rest, one encoder count off π, on the
±0.35 m track with the 10 V motor), the swing-up time (the first catch), the catches and
losses, the peak |u|, the largest |x|, the share of periods at the actuator's limit and the
settling time after the last catch; then the wall time of a 30 × 30 map of
``ip02-swing-up`` over the swing's energy gain × the catch angle on the local pool, with its
counts [goal ≤ 30 s on 2 cores].
"""

from __future__ import annotations

import os
import time

from cartpole_ftc import simulate
from cartpole_ftc.analysis.map import MapSpec, run_map
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.settings import Settings
from tests.benchmarks.arguments import benchmark_parser

WORKERS = 2
PRESETS = ("ip02-swing-up", "ip02-swing-up-lqr")
MAP = {
    "base": {"preset": "ip02-swing-up"},
    "axes": [
        {"path": "controller.swing.energy_gain", "from": 10.0, "to": 100.0, "steps": 30},
        {"path": "controller.catch.angle", "from": 0.15, "to": 0.6, "steps": 30},
    ],
}


def preset_line(name: str) -> str:
    """One preset's swing-up, in one line."""
    run = simulate({"preset": name})
    m = run.metrics
    settled = "never" if m.settling_time is None else f"{m.settling_time:.2f} s"
    caught = "never" if m.swing_up_time is None else f"{m.swing_up_time:.2f} s"
    return (
        f"{name}: {run.status}; caught at {caught}, {m.catches} catch(es), {m.losses} loss(es); "
        f"peak |u| {m.peak_force:.1f} N, max |x| {m.max_cart_excursion:.3f} m, "
        f"{100 * m.saturation:.2f} % at the limit; settled {settled}"
    )


def timed_map() -> tuple[float, str]:
    """Wall seconds of the 30 × 30 map (validation included) and its counts."""
    executor = LocalExecutor(WORKERS)
    small = {**MAP, "axes": [{**axis, "steps": 2} for axis in MAP["axes"]]}
    run_map(MapSpec.model_validate(small), executor, Settings())  # compiled and warm
    started = time.perf_counter()
    result = run_map(MapSpec.model_validate(MAP), executor, Settings())
    seconds = time.perf_counter() - started
    executor.close()
    return seconds, str(result.counts)


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print one line each."""
    benchmark_parser("tests.benchmarks.swing_up", __doc__).parse_args(argv)
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    for name in PRESETS:
        print(preset_line(name))
    seconds, counts = timed_map()
    print(f"map 30 x 30 of ip02-swing-up (energy gain x catch angle), {WORKERS} workers:")
    print(f"   wall {seconds:.2f} s, {counts}   [goal <= 30 s]")


if __name__ == "__main__":
    main()
