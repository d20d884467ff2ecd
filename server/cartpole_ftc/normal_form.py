"""The global change of coordinates (8.73) that takes the cart–pole into the chain form (8.74).

    z1 = x + l·ln(sec θ + tan θ)      z2 = ẋ + l·θ̇·sec θ      z3 = θ      z4 = θ̇

valid for |θ| < π/2. Along any trajectory ż1 = z2 exactly (d1 = 0) and ż3 = z4 (d3 = 0).
The controller evaluates it with its *nominal* l, which may differ from the plant's.
Units: z1 in m, z2 in m/s, z3 in rad, z4 in rad/s.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, nogil=True)
def to_normal_form(
    x: float, x_dot: float, theta: float, theta_dot: float, l: float
) -> tuple[float, float, float, float]:
    """(z1, z2, z3, z4) of a state, eq. (8.73); NaN outside |θ| < π/2."""
    cos = math.cos(theta)
    if not cos > 0.0:
        return math.nan, math.nan, math.nan, math.nan
    sec = 1.0 / cos
    z1 = x + l * math.log(sec + math.tan(theta))
    z2 = x_dot + l * theta_dot * sec
    return z1, z2, theta, theta_dot


@njit(cache=True, nogil=True)
def from_normal_form(
    z1: float, z2: float, z3: float, z4: float, l: float
) -> tuple[float, float, float, float]:
    """(x, ẋ, θ, θ̇) of a point in z-space: the inverse of (8.73), for |z3| < π/2."""
    sec = 1.0 / math.cos(z3)
    x = z1 - l * math.log(sec + math.tan(z3))
    x_dot = z2 - l * z4 * sec
    return x, x_dot, z3, z4
