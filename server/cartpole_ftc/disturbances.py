"""External forces on the cart, each acting only inside its window t_start ≤ t < t_end.

| kind  | force (N) inside the window                                          |
|-------|----------------------------------------------------------------------|
| none  | 0                                                                     |
| sine  | A·sin(ωt + φ), ω in rad/s, φ in rad (scenario 2: A = 1, ω = 2)        |
| step  | A                                                                     |
| noise | A·w_k, w_k standard normal drawn per control period from ``seed``      |

Sine and step are evaluated at each Runge–Kutta stage time; noise is held over each control
period, so a run is reproducible from its seed.

Kicks (the request's ``kicks``) are short pulses added to the same force: each pushes with
its force F (N) for time ≤ t < time + duration. Like the noise, and like u itself, a kick is
held over each control period, at its mean over that period: the plant receives exactly the
pulse's impulse F·duration wherever it starts, and a kick changes nothing before its time.
:func:`loop_inputs` is the one place a request becomes the loop's external forces.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numba import njit

from cartpole_ftc.schema import Kick, SimulationRequest

KINDS = {"none": 0, "sine": 1, "step": 2, "noise": 3}


class LoopInputs(NamedTuple):
    """A run's external forces as the compiled functions take them (``*inputs``)."""

    kind: int  # a value of KINDS
    params: np.ndarray  # [amplitude, frequency, phase, t_start, t_end]
    noise: np.ndarray  # the noise force per control period, N
    kicks: np.ndarray  # one row per kick: [start s, end s, force N]


def noise_samples(seed: int, amplitude: float, steps: int) -> np.ndarray:
    """The noise force w_k·A (N) for each of ``steps`` control periods."""
    return amplitude * np.random.default_rng(seed).standard_normal(steps)


def loop_inputs(request: SimulationRequest) -> LoopInputs:
    """The external forces of a validated request: its disturbance window (one without an
    end lasts for ever) and its kicks."""
    d = request.disturbance
    t_end = math.inf if d.t_end is None else d.t_end
    params = np.array([d.amplitude, d.frequency, d.phase, d.t_start, t_end], dtype=np.float64)
    steps = request.control_steps
    noise = noise_samples(d.seed, d.amplitude, steps) if d.kind == "noise" else np.zeros(1)
    return LoopInputs(KINDS[d.kind], params, noise, kick_table(request.kicks))


def kick_table(kicks: Sequence[Kick]) -> np.ndarray:
    """Kicks as rows [start s, end s, force N], shape (len(kicks), 3)."""
    table = np.zeros((len(kicks), 3))
    for row, kick in zip(table, kicks, strict=True):
        row[:] = (kick.time, kick.time + kick.duration, kick.force)
    return table


@njit(cache=True, nogil=True)
def forces_at(
    times: np.ndarray,
    period: float,
    kind: int,
    params: np.ndarray,
    noise: np.ndarray,
    kicks: np.ndarray,
) -> np.ndarray:
    """The external force in N at each of ``times`` (s), as the loop adds it at the start of
    the control period that begins there: the disturbance plus the held kicks."""
    steps = max(noise.shape[0], 1)
    out = np.empty_like(times)
    for i in range(times.shape[0]):
        step = min(round(times[i] / period), steps - 1) if kind == 3 else 0
        out[i] = disturbance_force(times[i], step, kind, params, noise)
        out[i] += held_kick_force(times[i], period, kicks)
    return out


@njit(cache=True, nogil=True)
def held_kick_force(t: float, period: float, kicks: np.ndarray) -> float:
    """The kicks' mean force over the control period [t, t + period) s, N: each kick's F
    weighted by the part of the period its pulse [start, end) covers; overlapping kicks add."""
    total = 0.0
    for i in range(kicks.shape[0]):
        overlap = min(t + period, kicks[i, 1]) - max(t, kicks[i, 0])
        if overlap > 0.0:
            total += kicks[i, 2] * overlap
    return total / period


@njit(cache=True, nogil=True)
def disturbance_force(
    t: float, step: int, kind: int, params: np.ndarray, noise: np.ndarray
) -> float:
    """Force in N at time ``t`` s within control period ``step``.

    ``params`` = [amplitude, frequency, phase, t_start, t_end].
    """
    if kind == 0 or t < params[3] or t >= params[4]:
        return 0.0
    if kind == 1:
        return params[0] * math.sin(params[1] * t + params[2])
    if kind == 2:
        return params[0]
    return noise[step]
