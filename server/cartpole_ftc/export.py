"""A result as CSV: a ``#`` block of metadata, a header row, one row per output sample.

The same text serves the CLI's ``--out run.csv``, ``POST /api/simulate?format=csv`` and the
page's download. Empty fields are z values outside the normal form's domain.
"""

from __future__ import annotations

import csv
import io
import json
from typing import Any

from cartpole_ftc.schema import SimulationResult


def result_to_csv(result: SimulationResult) -> str:
    """The CSV text of a result."""
    out = io.StringIO()
    for line in _metadata(result):
        out.write(f"# {line}\n")
    writer = csv.writer(out, lineterminator="\n")
    names = result.trajectory.columns()
    writer.writerow(names)
    columns = [getattr(result.trajectory, name) for name in names]
    for row in zip(*columns, strict=True):
        writer.writerow("" if value is None else repr(value) for value in row)
    return out.getvalue()


def _metadata(result: SimulationResult) -> list[str]:
    metrics = result.metrics.model_dump()
    return [
        f"cartpole-ftc {result.version}",
        f"status: {result.status}",
        f"reason: {result.reason or ''}",
        f"t_end: {result.t_end!r}",
        *(f"{name}: {_text(value)}" for name, value in metrics.items()),
        f"request: {result.request.model_dump_json()}",
        "row k holds the state at t_k and the force u_k applied over [t_k, t_k + control_period)",
        "u_min and u_max bound the force over the row's bin [t_k, t_k + output_period)",
        *_wheel_lines(result),
        *_rig_lines(result),
        *_swing_lines(result),
    ]


def _rig_lines(result: SimulationResult) -> list[str]:
    if getattr(result.trajectory, "x_measured", None) is None:  # an inertia wheel has none
        return []
    return ["x_measured … theta_dot_estimated are what the controller saw at t_k (the rig's)"]


def _wheel_lines(result: SimulationResult) -> list[str]:
    if result.request.system != "inertia_wheel":
        return []
    return ["the inertia wheel's force is the motor's torque, N·m; phi is the wheel's angle"]


def _swing_lines(result: SimulationResult) -> list[str]:
    if getattr(result.trajectory, "mode", None) is None:
        return []
    return [
        "mode is 0 swinging, 1 balancing; energy is the pole's, J, 0 upright at rest; "
        "z1 … z4 are empty while swinging"
    ]


def _text(value: Any) -> str:
    """A metric as text: empty for null, JSON for a list or an object, the exact float
    otherwise."""
    if value is None:
        return ""
    if isinstance(value, list | dict):
        return json.dumps(value, separators=(",", ":"))
    return repr(value)
