"""Benchmark of the simulation core: ``python -m tests.benchmarks.simulation``.

Measures, on this machine:

1. a fresh process's first run (import, loading the compiled loop from numba's cache, one
   ``scenario-2`` run), in a subprocess (goal ≤ 3 s);
2. one ``scenario-2`` run (40 s at 1 ms: 40,000 control steps), median after warm-up
   (goal ≤ 10 ms), and one ``ip02`` run (40 s at 2 ms, 20,000 control steps, with the rig in
   the loop: encoders, the filtered difference, the DC motor, the track), in the same order;
3. 1,000 ``scenario-1`` runs with different gains, as one batch on every core (goal
   ≤ 10 s);
4. the same sampled-data closed loop driven by python-control's ``input_output_response``
   (a discrete-time ``nlsys`` whose update is the same controller and RK4 step), and the
   ratio: python-control (the test extra) is the reference for the loop's speed.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time

import numpy as np

from cartpole_ftc.batch import BatchRequest, evaluate
from cartpole_ftc.controllers.api import exponents, force, gain_roots, virtual_law
from cartpole_ftc.disturbances import KINDS
from cartpole_ftc.normal_form import to_normal_form
from cartpole_ftc.plant import pole_input_gain
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import _rk4_step, plant_parameters, run
from tests.benchmarks.arguments import benchmark_parser

FIRST_RUN = """
import time
t0 = time.perf_counter()
from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
run(resolve({"preset": "scenario-2"}))
print(time.perf_counter() - t0)
"""


def first_run_seconds() -> float:
    """Wall time of import + first scenario-2 run in a new interpreter."""
    out = subprocess.run(
        [sys.executable, "-c", FIRST_RUN], check=True, capture_output=True, text=True
    )
    return float(out.stdout.strip().splitlines()[-1])


def single_run_ms(repeats: int, preset: str = "scenario-2") -> tuple[float, float]:
    """(median, minimum) wall time in ms of one run of ``preset`` in the compiled loop."""
    request = resolve({"preset": preset})
    run(request)  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run(request)
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e3, min(times) * 1e3


def batch_seconds(count: int, workers: int) -> tuple[float, int]:
    """(wall time in s, number converged) of ``count`` scenario-1 runs with random gains."""
    rng = np.random.default_rng(0)
    default = np.array(SimulationRequest().controller.beta)
    runs = [
        {"controller.beta": (default * rng.uniform(0.7, 1.3, 4)).tolist()} for _ in range(count)
    ]
    batch = BatchRequest(base={"preset": "scenario-1"}, runs=runs)
    start = time.perf_counter()
    result = evaluate(batch, workers=workers)
    elapsed = time.perf_counter() - start
    return elapsed, sum(r.status == "converged" for r in result.runs)


def python_control_seconds(request: SimulationRequest) -> tuple[float, float]:
    """(wall time in s, max state difference from ours) of the loop in python-control."""
    import control as ct  # the test extra

    plant, ctrl, dist = request.plant, request.controller, request.disturbance
    q, S = exponents(4, ctrl.ell)
    beta = np.asarray(ctrl.beta)
    roots = gain_roots(beta, q)
    params = plant_parameters(plant)
    window = np.array(
        [dist.amplitude, dist.frequency, dist.phase, dist.t_start, dist.t_end or np.inf]
    )
    ts, l_nominal = request.control_period, request.nominal.pole_length

    def update(t, state, _u, _params):
        x, x_dot, theta, theta_dot, g_hat = state
        z = np.array(to_normal_form(x, x_dot, theta, theta_dot, l_nominal))
        v, sigma = virtual_law(z, ctrl.x_ref, beta[-1], roots, q, S, g_hat)
        u = force(v, pole_input_gain(theta, plant.cart_mass, plant.pole_mass, l_nominal))
        step = round(t / ts)
        following = _rk4_step(
            (x, x_dot, theta, theta_dot),
            t,
            step,
            u,
            params,
            ts,
            (KINDS[dist.kind], window, np.zeros(1)),
        )
        return [*following, g_hat + ts * ctrl.gamma * abs(sigma)]

    system = ct.nlsys(update, None, states=5, inputs=1, outputs=5, dt=ts)
    times = np.arange(request.control_steps + 1) * ts
    s0 = request.initial_state
    start = time.perf_counter()
    response = ct.input_output_response(
        system, times, 0.0, [s0.x, s0.x_dot, s0.theta, s0.theta_dot, ctrl.g_hat0]
    )
    elapsed = time.perf_counter() - start
    ours = run(request).samples
    every = request.steps_per_output
    theirs = response.states[:4, ::every].T
    rows = min(len(ours), len(theirs))
    return elapsed, float(np.max(np.abs(ours[:rows, 1:5] - theirs[:rows])))


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its numbers."""
    parser = benchmark_parser("tests.benchmarks.simulation", __doc__)
    parser.add_argument("--repeats", type=int, default=50, help="single-run repetitions")
    parser.add_argument("--batch", type=int, default=1000, help="runs in the batch")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--skip-python-control", action="store_true")
    args = parser.parse_args(argv)

    print(f"machine: {os.cpu_count()} cores, Python {sys.version.split()[0]}")
    print(
        f"first run in a fresh process (import + cached compile + run): "
        f"{first_run_seconds():.2f} s   [goal <= 3 s]"
    )
    median, best = single_run_ms(args.repeats)
    print(
        f"scenario-2, 40,000 control steps: median {median:.2f} ms, min {best:.2f} ms "
        f"over {args.repeats} runs   [goal <= 10 ms]"
    )
    rig_median, rig_best = single_run_ms(args.repeats, "ip02")
    print(
        f"ip02, 20,000 control steps with sensors, filter, motor and track: median "
        f"{rig_median:.2f} ms, min {rig_best:.2f} ms over {args.repeats} runs   [same order]"
    )
    elapsed, converged = batch_seconds(args.batch, args.workers)
    print(
        f"batch of {args.batch} scenario-1 runs, random gains ±30 %, {args.workers} workers: "
        f"{elapsed:.2f} s ({converged} converged)   [goal <= 10 s]"
    )
    if not args.skip_python_control:
        seconds, difference = python_control_seconds(resolve({"preset": "scenario-2"}))
        print(
            f"python-control input_output_response, same loop: {seconds:.2f} s "
            f"(max state difference from ours {difference:.1e}); "
            f"ratio {seconds * 1e3 / median:.0f}x slower"
        )


if __name__ == "__main__":
    main()
