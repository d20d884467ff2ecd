"""From a request to the public result: validation, the run, and the result's JSON form.

The result holds only finite numbers, so its JSON never has NaN or Infinity: a run that
diverges ends early with its status, and z values outside the normal form's domain are null.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import cartpole_ftc
from cartpole_ftc.goals import assess
from cartpole_ftc.schema import (
    WHEEL_COLUMNS,
    ErrorDecade,
    Metrics,
    SimulationRequest,
    SimulationResult,
    SteadyRMS,
    Trajectory,
    WheelTrajectory,
    columns_of,
)
from cartpole_ftc.simulator import Run
from cartpole_ftc.systems.registry import run

_Z_COLUMNS = {"z1", "z2", "z3", "z4"}


def resolve(request: SimulationRequest | dict[str, Any]) -> SimulationRequest:
    """A validated request from a model or a plain dictionary (raises ValidationError)."""
    if isinstance(request, SimulationRequest):
        return request
    return SimulationRequest.model_validate(request)


def warm_up() -> None:
    """Load the compiled loop (from numba's cache, or compile it once) for every controller,
    so that a process's first run is as fast as every later one."""
    for system in ("cartpole", "inertia_wheel"):
        for kind in ("api", "lqr", "none"):
            run(resolve({"system": system, "controller": {"kind": kind}, "duration": 0.01}))


def simulate(request: SimulationRequest | dict[str, Any]) -> SimulationResult:
    """Run one simulation and return its result, trajectory included."""
    resolved = resolve(request)
    outcome = run(resolved)
    metrics = metrics_of(outcome)
    return SimulationResult.model_construct(
        status=outcome.status,
        reason=outcome.reason,
        t_end=float(outcome.samples[-1, 0]),
        metrics=metrics,
        trajectory=trajectory_of(outcome.samples, outcome.columns),
        request=resolved,
        version=cartpole_ftc.__version__,
        goals=assess(resolved.goals, metrics) if resolved.goals else None,
    )


def metrics_of(outcome: Run) -> Metrics:
    """The summary numbers of a run."""
    return Metrics(
        settling_time=outcome.settling_time,
        settling_tolerance=outcome.settling_tolerance,
        peak_force=outcome.peak_force,
        control_energy=outcome.control_energy,
        iae_x=outcome.iae_x,
        iae_theta=outcome.iae_theta,
        max_cart_excursion=outcome.max_cart_excursion,
        final_g_hat=outcome.final_g_hat,
        error_decades=[
            ErrorDecade(level=level, time=time) for level, time in outcome.error_decades
        ],
        saturation=outcome.saturation,
        chatter=outcome.chatter,
        steady_rms=None
        if outcome.steady_rms is None
        else SteadyRMS(x=outcome.steady_rms[0], theta=outcome.steady_rms[1]),
        **_swing_metrics(outcome),
    )


def _swing_metrics(outcome: Run) -> dict[str, Any]:
    """A swing-up's metrics (none for another run)."""
    if outcome.swing is None:
        return {}
    catches, losses, first, last = outcome.swing
    return {
        "swing_up_time": first,
        "catches": catches,
        "losses": losses,
        "last_catch_time": last,
    }


def trajectory_of(
    samples: np.ndarray, names: tuple[str, ...] | None = None
) -> Trajectory | WheelTrajectory:
    """Column-wise samples (a run's, or rows of it); NaN (z outside |θ| < π/2) becomes None.
    ``names`` are the samples' columns (:attr:`Run.columns`); without them, a cart–pole's by
    their number: a run with a rig has what its controller saw after the trajectory's
    columns, a swing-up its mode and energy last."""
    names = columns_of(samples.shape[1]) if names is None else names
    columns: dict[str, list[float | None]] = {}
    for name, column in zip(names, samples.T, strict=True):
        values = column.astype(int).tolist() if name == "mode" else column.tolist()
        if name in _Z_COLUMNS and not np.isfinite(column).all():
            values = [v if np.isfinite(v) else None for v in values]
        columns[name] = values
    model = WheelTrajectory if names == WHEEL_COLUMNS else Trajectory
    return model.model_construct(**columns)
