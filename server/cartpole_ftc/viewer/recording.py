"""One simulated run as the page plays it: the core's samples plus the disturbance force.

The samples are the core's (:func:`cartpole_ftc.systems.registry.run`), in the order of its
system's columns; the disturbance column d(t) (N on the cart, N·m on the wheel's motor,
kicks included) is evaluated with the core's own
:func:`~cartpole_ftc.disturbances.external_force`, so the arrow shows the force the
simulation added. Between samples the pose is interpolated linearly. A pose has the cart's
x (0 for the inertia wheel, which has no cart) and the wheel's angle φ (0 for the cart–pole).
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from cartpole_ftc.disturbances import forces_at, loop_inputs
from cartpole_ftc.rig.schema import Rig
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import Run
from cartpole_ftc.systems.registry import run


@dataclass(frozen=True)
class Pose:
    """What the 3D view shows at one instant: cart x (m), pole θ (rad), forces (N, or
    torques N·m), the wheel's angle φ relative to the pendulum (rad)."""

    t: float
    x: float
    theta: float
    u: float
    d: float
    phi: float = 0.0


@dataclass(frozen=True)
class Recording:
    """A validated request, its run and the disturbance at every sample."""

    request: SimulationRequest
    run: Run
    disturbance: np.ndarray

    @classmethod
    def of(cls, request: SimulationRequest) -> Recording:
        """Simulate ``request`` (a whole 40 s run takes milliseconds)."""
        outcome = run(request)
        return cls(request, outcome, disturbance_column(request, outcome.samples[:, 0]))

    @property
    def t(self) -> np.ndarray:
        """Sample times, s."""
        return self.run.samples[:, 0]

    @property
    def end(self) -> float:
        """Time of the last sample, s (earlier than the duration when the run diverged)."""
        return float(self.run.samples[-1, 0])

    def column(self, name: str) -> np.ndarray:
        """One column of the samples by its name in ``TRAJECTORY_COLUMNS`` (or, for a run
        on a rig, in ``MEASURED_COLUMNS``; for a swing-up, ``mode`` and ``energy``)."""
        return self.run.samples[:, self._columns[name]]

    @cached_property
    def _columns(self) -> dict[str, int]:
        """Each column's index: a rig's measured columns and a swing-up's come after the
        trajectory's, which come first either way."""
        return {name: index for index, name in enumerate(self.run.columns)}

    @property
    def sensed(self) -> bool:
        """Whether the controller saw the state through the rig's sensors (then the
        measured columns differ from the true state)."""
        rig = self.request.rig
        return isinstance(rig, Rig) and rig.sensors is not None  # the wheel's rig has none

    @cached_property
    def _table(self) -> tuple[list[float], ...]:
        """t, x, θ, u, d and φ as lists (x or φ zero where the system has none): a pose is
        read up to 60 times a second in every tab, and a bisection of a list costs a
        microsecond where numpy's calls on strided columns cost tens."""
        zeros = [0.0] * len(self.t)
        table = [
            self.column(name).tolist() if name in self._columns else zeros
            for name in ("t", "x", "theta", "u", "phi")
        ]
        return (*table[:4], self.disturbance.tolist(), table[4])

    def rows_until(self, t: float) -> int:
        """How many samples have t_k ≤ t (at least one)."""
        return max(1, bisect_right(self._table[0], t))

    def pose(self, t: float) -> Pose:
        """The pose at time ``t`` s, interpolated between samples (as ``np.interp``, held
        at the ends); forces are held."""
        times, x, theta, u, d, phi = self._table
        held = self.rows_until(t) - 1
        return Pose(
            t=t,
            x=_between(times, x, held, t),
            theta=_between(times, theta, held, t),
            u=u[held],
            d=d[held],
            phi=_between(times, phi, held, t),
        )


def _between(times: list[float], values: list[float], j: int, t: float) -> float:
    """``values`` at ``t`` linearly between samples j and j + 1, in np.interp's arithmetic."""
    if j + 1 >= len(times) or t <= times[0]:
        return values[j]
    if t == times[j]:
        return values[j]
    slope = (values[j + 1] - values[j]) / (times[j + 1] - times[j])
    return slope * (t - times[j]) + values[j]


def disturbance_column(request: SimulationRequest, times: np.ndarray) -> np.ndarray:
    """d(t_k) in N at the sample times, as the simulator adds it to the cart force."""
    return forces_at(times, request.control_period, *loop_inputs(request))
