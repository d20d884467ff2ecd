"""The rail's end stops and the pole's watchdog: a lab rig stops the run when either is hit.

Checked at every control instant on the true state: |x| beyond the track's half-length
(m), or |θ| beyond the watchdog's angle limit (rad). ``limits`` = [half_length, angle_limit],
infinite where the rig has none.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

CLEAR, TRACK_END, ANGLE_LIMIT = 0, 1, 2
NO_LIMITS = np.array([math.inf, math.inf])


@njit(cache=True, nogil=True)
def tripped(x: float, theta: float, limits: np.ndarray) -> int:
    """TRACK_END when |x| > limits[0] (m), ANGLE_LIMIT when |θ| > limits[1] (rad), else
    CLEAR; the track is checked first."""
    if abs(x) > limits[0]:
        return TRACK_END
    if abs(theta) > limits[1]:
        return ANGLE_LIMIT
    return CLEAR


def trip_reason(trip: int, limits: np.ndarray, x: float, theta: float, t: float) -> str:
    """Why the run tripped, naming the limit, the position and the time."""
    if trip == TRACK_END:
        return (
            f"the cart reached the end of the track (half_length {limits[0]:g} m), "
            f"|x| = {abs(x):.4g} m, at t = {t:.4g} s"
        )
    return (
        f"the pole passed the watchdog's angle_limit ({limits[1]:.4g} rad), "
        f"|θ| = {abs(theta):.4g} rad, at t = {t:.4g} s"
    )
