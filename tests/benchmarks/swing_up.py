"""Benchmark of the swing-up and catch: ``python -m tests.benchmarks.swing_up``.

Prints, for the two IP02 swing-up presets (hanging at rest, one encoder count off π, on the
±0.35 m track with the 10 V motor), the swing-up time (the first catch), the catches and
losses, the peak |u|, the largest |x|, the share of periods at the actuator's limit and the
settling time after the last catch; then the wall times of two 30 × 30 maps of
``ip02-swing-up`` on the local pool, with their counts [goal ≤ 30 s on 2 cores]: over the
swing's energy gain × the catch angle, and over the starting state about hanging, θ0 in
π ± 1 rad × θ̇0 in ±3 rad/s (the page's first axes for a swing-up); and the search of the
catch's gains over the ±20 % corners of M, m and l that found the preset's catch
(``cartpole-ftc tune --preset ip02-swing-up --budget 3000 --seed 0`` from the ip02 preset's
gains), with its wall time, worst case and the gains it finds.
"""

from __future__ import annotations

import math
import os
import time

from cartpole_ftc import simulate
from cartpole_ftc.analysis.map import MapSpec, run_map
from cartpole_ftc.analysis.tune import TuneSpec, tune
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.presets import IP02_BETA
from cartpole_ftc.settings import Settings
from tests.benchmarks.arguments import benchmark_parser

WORKERS = 2
PRESETS = ("ip02-swing-up", "ip02-swing-up-lqr")
MAP = {
    "base": {"preset": "ip02-swing-up"},
    "axes": [
        {"path": "controller.swing.energy_gain", "from": 1.0, "to": 20.0, "steps": 30},
        {"path": "controller.catch.angle", "from": 0.15, "to": 0.6, "steps": 30},
    ],
}
START_MAP = {
    "base": {"preset": "ip02-swing-up"},
    "axes": [
        {"path": "initial_state.theta", "from": math.pi - 1, "to": math.pi + 1, "steps": 30},
        {"path": "initial_state.theta_dot", "from": -3.0, "to": 3.0, "steps": 30},
    ],
}
CATCH_TUNE = {
    "base": {"preset": "ip02-swing-up", "controller": {"catch": {"beta": IP02_BETA}}},
    "budget": 3000,
    "seed": 0,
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


def timed_map(spec: dict) -> tuple[float, str]:
    """Wall seconds of a map (validation included) and its counts."""
    executor = LocalExecutor(WORKERS)
    small = {**spec, "axes": [{**axis, "steps": 2} for axis in spec["axes"]]}
    run_map(MapSpec.model_validate(small), executor, Settings())  # compiled and warm
    started = time.perf_counter()
    result = run_map(MapSpec.model_validate(spec), executor, Settings())
    seconds = time.perf_counter() - started
    executor.close()
    return seconds, str(result.counts)


def tune_line() -> str:
    """The search of the catch's gains over the corners, in one line."""
    executor = LocalExecutor(WORKERS)
    started = time.perf_counter()
    result = tune(TuneSpec.model_validate(CATCH_TUNE), executor)
    seconds = time.perf_counter() - started
    executor.close()
    beta = ", ".join(f"{b:.6g}" for b in result.controller.balancing.beta)
    found = "none feasible" if result.objective is None else f"worst case {result.objective:.2f} s"
    peak = max(case.metrics.peak_force for case in result.cases)
    return (
        f"tune of the catch ({result.tuned}) from the ip02 gains, {result.case_count} corners, "
        f"seed 0: {result.evaluations} runs in {seconds:.2f} s, {found} "
        f"({result.cases_held} of {result.case_count} held, the start {result.start_cases_held}), "
        f"peak |u| {peak:.1f} N, β = ({beta})"
    )


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print one line each."""
    benchmark_parser("tests.benchmarks.swing_up", __doc__).parse_args(argv)
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    for name in PRESETS:
        print(preset_line(name))
    for spec, axes in ((MAP, "energy gain x catch angle"), (START_MAP, "theta0 x theta_dot0")):
        seconds, counts = timed_map(spec)
        print(f"map 30 x 30 of ip02-swing-up ({axes}), {WORKERS} workers:")
        print(f"   wall {seconds:.2f} s, {counts}   [goal <= 30 s]")
    print(tune_line())


if __name__ == "__main__":
    main()
