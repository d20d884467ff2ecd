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

KINDS = {"none": 0, "sine": 1, "step": 2, "noise": 3}


def noise_samples(seed: int, amplitude: float, steps: int) -> np.ndarray:
    """The noise force w_k·A (N) for each of ``steps`` control periods."""
    return amplitude * np.random.default_rng(seed).standard_normal(steps)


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
