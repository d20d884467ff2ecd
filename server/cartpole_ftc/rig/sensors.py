"""What the controller sees: counted positions, noise, and velocities estimated from them.

Positions: Gaussian noise (seeded, drawn per control period) is added to the true x and θ,
then an encoder counts them, x_m = r·round((x + n)/r) with r its resolution (22.75 µm and
2π/4096 rad on the IP02): a measured position is an exact multiple of the resolution.

Velocities are the true ones (EXACT), or a filtered difference of the measured positions
(FILTERED_DIFFERENCE), as on Quanser's rigs: the filtered derivative

    H(s) = ω² s / (s² + 2ζω s + ω²)          ω = 2π·cutoff (rad/s), ζ the damping

discretised by the bilinear transform s → K (1 − z⁻¹)/(1 + z⁻¹), K = 2/Ts (not prewarped:
so that a ramp reads its exact slope; the cutoff moves by (ωTs)²/12, 0.13 % at 10 Hz and
500 Hz). With a0 = K² + 2ζωK + ω²:

    v_k = b0 (y_k − y_{k−2}) − a1 v_{k−1} − a2 v_{k−2}
    b0 = ω²K/a0,  a1 = 2(ω² − K²)/a0,  a2 = (K² − 2ζωK + ω²)/a0

a central difference over two periods, low-passed. The filter starts at rest on the first
measurement (y_{−1} = y_{−2} = y_0, v = 0): like a real one, it does not know the initial
velocity. A ramp of slope v reads exactly v once the transient is over.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

EXACT, FILTERED_DIFFERENCE = 0, 1
NO_FILTER = np.zeros(3)


def difference_filter(cutoff: float, damping: float, period: float) -> np.ndarray:
    """[b0, a1, a2] of the filtered difference for a cutoff in Hz and a period in s."""
    w = 2.0 * math.pi * cutoff
    K = 2.0 / period
    a0 = K * K + 2.0 * damping * w * K + w * w
    return np.array(
        [w * w * K / a0, 2.0 * (w * w - K * K) / a0, (K * K - 2.0 * damping * w * K + w * w) / a0]
    )


def noise_table(seed: int, sigma_x: float, sigma_theta: float, steps: int) -> np.ndarray:
    """Noise on [x (m), θ (rad)] for each of the control instants 0 … steps, shape
    (steps + 1, 2); one row of zeros without noise. Row k does not depend on ``steps``."""
    if sigma_x == 0.0 and sigma_theta == 0.0:
        return np.zeros((1, 2))
    draws = np.random.default_rng(seed).standard_normal((steps + 1, 2))
    return draws * np.array([sigma_x, sigma_theta])


@njit(cache=True, nogil=True)
def counted(value: float, resolution: float) -> float:
    """``value`` as an encoder of ``resolution`` counts it (nearest count); 0: uncounted."""
    if resolution == 0.0:
        return value
    return resolution * np.rint(value / resolution)


@njit(cache=True, nogil=True)
def filtered_difference(y: float, memory: np.ndarray, coeffs: np.ndarray) -> float:
    """The velocity estimate for the new measurement ``y``; ``memory`` holds
    [y_{k−1}, y_{k−2}, v_{k−1}, v_{k−2}] and is moved on by one period."""
    v = coeffs[0] * (y - memory[1]) - coeffs[1] * memory[2] - coeffs[2] * memory[3]
    memory[1], memory[0] = memory[0], y
    memory[3], memory[2] = memory[2], v
    return v


@njit(cache=True, nogil=True)
def at_rest(memory: np.ndarray, y: float) -> None:
    """Start a filter on its first measurement, as if it had always read it."""
    memory[0] = memory[1] = y
    memory[2] = memory[3] = 0.0


@njit(cache=True, nogil=True)
def sense(s, k, resolution, noise, kind, coeffs, memory):
    """(x_m, ẋ_m, θ_m, θ̇_m) at control step k of the true state ``s`` = (x, ẋ, θ, θ̇):
    ``resolution`` = [m, rad] per count, ``noise`` from :func:`noise_table`, ``memory`` the
    two filters' (shape (2, 4)), started at k = 0."""
    row = k if noise.shape[0] > 1 else 0
    x = counted(s[0] + noise[row, 0], resolution[0])
    theta = counted(s[2] + noise[row, 1], resolution[1])
    if kind == EXACT:
        return x, s[1], theta, s[3]
    if k == 0:
        at_rest(memory[0], x)
        at_rest(memory[1], theta)
    return (
        x,
        filtered_difference(x, memory[0], coeffs),
        theta,
        filtered_difference(theta, memory[1], coeffs),
    )
