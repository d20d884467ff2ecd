"""External forces on the cart, each acting only inside its window t_start ≤ t < t_end.

| kind  | force (N) inside the window                                          |
|-------|----------------------------------------------------------------------|
| none  | 0                                                                     |
| sine  | A·sin(ωt + φ), ω in rad/s, φ in rad (scenario 2: A = 1, ω = 2)        |
| step  | A                                                                     |
| noise | A·w_k, w_k standard normal drawn per control period from ``seed``      |

Sine and step are evaluated at each Runge–Kutta stage time; noise is held over each control
period, so a run is reproducible from its seed.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from cartpole_ftc.schema import Disturbance

KINDS = {"none": 0, "sine": 1, "step": 2, "noise": 3}


def noise_samples(seed: int, amplitude: float, steps: int) -> np.ndarray:
    """The noise force w_k·A (N) for each of ``steps`` control periods."""
    return amplitude * np.random.default_rng(seed).standard_normal(steps)


def loop_inputs(disturbance: Disturbance, steps: int) -> tuple[int, np.ndarray, np.ndarray]:
    """(kind, params, noise) as :func:`disturbance_force` takes them, for a run of ``steps``
    control periods; a window without an end lasts for ever."""
    d = disturbance
    t_end = math.inf if d.t_end is None else d.t_end
    params = np.array([d.amplitude, d.frequency, d.phase, d.t_start, t_end], dtype=np.float64)
    noise = noise_samples(d.seed, d.amplitude, steps) if d.kind == "noise" else np.zeros(1)
    return KINDS[d.kind], params, noise


@njit(cache=True, nogil=True)
def forces_at(
    times: np.ndarray, period: float, kind: int, params: np.ndarray, noise: np.ndarray
) -> np.ndarray:
    """The force in N at each of ``times`` (s), as the loop adds it at the start of the control
    period that begins there."""
    steps = max(noise.shape[0], 1)
    out = np.empty_like(times)
    for i in range(times.shape[0]):
        step = min(round(times[i] / period), steps - 1) if kind == 3 else 0
        out[i] = disturbance_force(times[i], step, kind, params, noise)
    return out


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
