"""The rig table: ``python -m tests.benchmarks.rig_table``.

Measures, on the ``ip02`` bench, the finite-time law (preset ``ip02``) against the LQR
(``ip02-lqr``), and prints the two markdown tables that the README and /about quote:

1. from the presets' start (θ0 = 0.1 rad): settling time within the presets' 5e-3 band,
   peak force, saturation, chatter and the steady RMS of x and θ over the last quarter; and
   how many of 25 starts (x0 in {−0.2 … 0.2} m by θ0 in {−0.2 … 0.2} rad) trip the rig;
2. the decades' floor, the smallest error level 1e-1 … 1e-8 that the error stays below for
   the run's last quarter, and the pole's steady RMS, with the IP02's encoders, with the
   same filtered-difference velocities but no counting (``cart_resolution`` and
   ``angle_resolution`` null), with the true state (``sensors`` null), and with the true
   state on a pole without its own inertia (J = 0, the controller's point-mass model).

Every run is deterministic (no noise is drawn), so the numbers do not depend on the machine;
tests/test_readme.py and tests/web/test_about.py check that both pages quote these tables.
"""

from __future__ import annotations

import math
from collections import Counter
from typing import Any

from cartpole_ftc.batch import BatchRequest, evaluate
from cartpole_ftc.results import simulate
from cartpole_ftc.schema import Metrics
from tests.benchmarks.arguments import benchmark_parser

CONTROLLERS = {"finite-time law (`ip02`)": "ip02", "LQR (`ip02-lqr`)": "ip02-lqr"}
STARTS = {
    "initial_state.x": [-0.2, -0.1, 0.0, 0.1, 0.2],
    "initial_state.theta": [-0.2, -0.1, 0.05, 0.1, 0.2],
}
SENSORS: dict[str, dict[str, Any]] = {
    "IP02 encoders": {},
    "no counting": {"rig": {"sensors": {"cart_resolution": None, "angle_resolution": None}}},
    "true state": {"rig": {"sensors": None}},
    # the controller's point-mass model made right: what is left is the sampled loop's own
    "true state, J = 0": {"rig": {"sensors": None}, "plant": {"pole_inertia": 0.0}},
}


def trips(preset: str) -> int:
    """How many of the 25 STARTS trip the rig under ``preset``."""
    runs = evaluate(BatchRequest(base={"preset": preset}, grid=STARTS)).runs
    return Counter(run.status for run in runs)["tripped"]


def floor(metrics: Metrics, duration: float) -> float | None:
    """The smallest error level that the error stays below over the run's last quarter
    (it was last above it before then); None if it stays below none of them."""
    held = [
        d.level for d in metrics.error_decades if d.time is not None and d.time < 0.75 * duration
    ]
    return min(held) if held else None


def bench_rows() -> list[str]:
    """The first table: one row per controller."""
    rows = [
        "| on `ip02` | settling (5e-3) | peak force | saturation | chatter | steady RMS x | "
        "steady RMS θ | trips of 25 starts |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, preset in CONTROLLERS.items():
        m = simulate({"preset": preset}).metrics
        rows.append(
            f"| {name} | {m.settling_time:.2f} s | {m.peak_force:.1f} N | "
            f"{100 * m.saturation:.1f} % | {m.chatter:.2f} N | {m.steady_rms.x * 1e3:.2f} mm | "
            f"{m.steady_rms.theta * 1e3:.2f} mrad | {trips(preset)} |"
        )
    return rows


def floor_rows() -> list[str]:
    """The second table: the floor and the pole's steady RMS for each controller and sensor."""
    rows = [
        "| floor of the error (steady RMS θ) | " + " | ".join(SENSORS) + " |",
        "|---|" + "---:|" * len(SENSORS),
    ]
    for name, preset in CONTROLLERS.items():
        cells = []
        for change in SENSORS.values():
            result = simulate({"preset": preset, **change})
            level = floor(result.metrics, result.request.duration)
            shown = "none" if level is None else f"1e{round(math.log10(level))}"
            cells.append(f"{shown} ({result.metrics.steady_rms.theta:.1e} rad)")
        rows.append(f"| {name} | " + " | ".join(cells) + " |")
    return rows


def main(argv: list[str] | None = None) -> None:
    """Print both tables, as the README and /about quote them."""
    benchmark_parser("tests.benchmarks.rig_table", __doc__).parse_args(argv)
    print("\n".join(bench_rows()))
    print()
    print("\n".join(floor_rows()))


if __name__ == "__main__":
    main()
