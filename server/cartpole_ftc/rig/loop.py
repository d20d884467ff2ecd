"""A request's rig as the compiled loop takes it: numbers and arrays, the ideal one if null."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from cartpole_ftc.rig import actuator, sensors
from cartpole_ftc.rig.delay import delay_line
from cartpole_ftc.rig.schema import Actuator, Rig, Sensors


class LoopRig(NamedTuple):
    """The rig's stages as the compiled functions take them (``*rig``)."""

    limits: np.ndarray  # [track half-length m, watchdog angle rad], inf for none
    actuator: int  # a kind of rig.actuator
    actuator_params: np.ndarray  # [limit N or V, force per volt N/V, back-EMF N·s/m]
    sensing: bool  # whether the controller sees anything but the true state
    resolution: np.ndarray  # [m, rad] per encoder count, 0 for none
    noise: np.ndarray  # per control instant [m, rad] (sensors.noise_table)
    velocity: int  # a kind of rig.sensors
    filter: np.ndarray  # coefficients of the filtered difference
    delay_line: np.ndarray  # d + 1 slots for a delay of d control periods


def loop_rig(rig: Rig | None, control_period: float, steps: int) -> LoopRig:
    """The arrays of a validated rig for a run of ``steps`` control periods."""
    rig = rig or Rig()
    kind, params = actuator_arrays(rig.actuator)
    return LoopRig(
        _limits(rig),
        kind,
        params,
        rig.sensors is not None,
        *_sensing(rig.sensors, control_period, steps),
        delay_line(rig.delay),
    )


def _limits(rig: Rig) -> np.ndarray:
    track = math.inf if rig.track is None else rig.track.half_length
    return np.array([track, math.inf if rig.angle_limit is None else rig.angle_limit])


def actuator_arrays(a: Actuator | None) -> tuple[int, np.ndarray]:
    """(kind, params) of a rig's actuator as the compiled functions of
    :mod:`~cartpole_ftc.rig.actuator` take them; the ideal one for none."""
    if a is None:
        return actuator.IDEAL, actuator.NO_PARAMS
    if a.kind == "force":
        return actuator.FORCE, np.array([a.limit, 0.0, 0.0])
    return actuator.DC_MOTOR, np.array([a.voltage_limit, a.force_per_volt, a.back_emf])


def _sensing(
    s: Sensors | None, control_period: float, steps: int
) -> tuple[np.ndarray, np.ndarray, int, np.ndarray]:
    """(resolution, noise, velocity kind, filter) of the sensors; the true state for none."""
    if s is None:
        return np.zeros(2), np.zeros((1, 2)), sensors.EXACT, sensors.NO_FILTER
    resolution = np.array([s.cart_resolution or 0.0, s.angle_resolution or 0.0])
    noise = sensors.noise_table(s.seed, s.noise.x, s.noise.theta, steps)
    v = s.velocity
    if v.kind == "exact":
        return resolution, noise, sensors.EXACT, sensors.NO_FILTER
    coeffs = sensors.difference_filter(v.cutoff, v.damping, control_period)
    return resolution, noise, sensors.FILTERED_DIFFERENCE, coeffs
