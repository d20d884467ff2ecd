"""What the page reads of a swing-up's run (``controller.kind = "swingup"``): θ wrapped for
its charts, its modes as strips, the upright energy, and the catch and loss it had.

The core records θ as the plant integrates it, unwrapped (a pole swung up over the top ends
near 2π); the charts draw it wrapped to (−π, π], as the switch reads it, and break the line
where it wraps rather than draw a stroke from +π to −π across the chart. The trajectory's
``mode`` is 0 swinging and 1 balancing from t_k on, and ``energy`` is the pole's, J, zero
upright at rest (:mod:`cartpole_ftc.controllers.swingup`). Pure numpy over a
:class:`~cartpole_ftc.simulator.Run`; angles in rad, times in s.
"""

from __future__ import annotations

import math

import numpy as np

from cartpole_ftc.controllers.swingup import BALANCING, wrapped_angles
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import Run


def is_swing_up(request: SimulationRequest) -> bool:
    """Whether the request's controller swings the pole up before it balances it."""
    return request.controller.kind == "swingup"


def wrapped_with_breaks(theta: np.ndarray) -> np.ndarray:
    """θ wrapped to (−π, π] with NaN at each sample where the wrapped value jumps by more
    than π from the one before (it crossed ±π, hanging down), so a chart breaks its line
    there; rad. NaN in ``theta`` stays NaN."""
    angle = wrapped_angles(theta)
    jumps = np.abs(np.diff(angle)) > math.pi
    angle[1:][jumps] = np.nan
    return angle


def column(run: Run, name: str) -> np.ndarray:
    """One column of a run's samples by its name (``mode``, ``energy``, …)."""
    return run.samples[:, run.columns.index(name)]


def mode_strip(run: Run, mode: int) -> np.ndarray:
    """1 at the samples in ``mode`` (SWINGING or BALANCING), 0 elsewhere: filled down to 0,
    a strip that shows when the run was in that mode. Zeros, not gaps: uPlot closes a fill
    across a gap with a slanted edge."""
    return np.where(column(run, "mode") == mode, 1.0, 0.0)


def mode_at(run: Run, t: float) -> int:
    """The mode at time ``t`` s: that of the last sample at or before it."""
    times = run.samples[:, 0]
    row = max(0, int(np.searchsorted(times, t, side="right")) - 1)
    return int(column(run, "mode")[row])


def mode_name(mode: int) -> str:
    """``swinging`` or ``balancing``."""
    return "balancing" if mode == BALANCING else "swinging"


def playing_mode(run: Run, t: float) -> str:
    """What the status line says of the mode at ``t`` s while a run plays: ``swinging`` or
    ``balancing`` for a swing-up, nothing for another run."""
    return mode_name(mode_at(run, t)) if run.swing is not None else ""


def caught_angle(run: Run) -> float | None:
    """|θ| wrapped at the first catch, rad: the true θ between the samples either side of
    the catch time (the switch read the measured θ); None if it never caught."""
    first = run.swing[2] if run.swing is not None else None
    if first is None:
        return None
    theta = np.interp(first, run.samples[:, 0], column(run, "theta"))
    return float(abs(wrapped_angles(theta)))


def lost_at(run: Run) -> float | None:
    """The time (s) of the sample from which a run caught at least once was back to
    swinging for good after its last catch; None if it balanced to the end or never caught."""
    return run.loss_time
