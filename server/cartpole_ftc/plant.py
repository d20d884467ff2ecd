"""The cart–pole of the chapter's (8.71)–(8.72): the one copy of its physics.

A cart of mass M slides without friction on a horizontal rail, pushed by a horizontal force
u; a pole, modelled as a point mass m at distance l from the pivot, swings freely about the
pivot on the cart.

| index | state | meaning                          | unit  |
|-------|-------|----------------------------------|-------|
| 0     | x     | cart position on the rail        | m     |
| 1     | ẋ     | cart velocity                    | m/s   |
| 2     | θ     | pole angle, 0 upright, π hanging | rad   |
| 3     | θ̇     | pole angular velocity            | rad/s |

With ``den = M + m sin²θ``:

    ẍ = ( m l θ̇² sinθ − m g sinθ cosθ + u ) / den                   = f2 + b2·u
    θ̈ = ( (M+m) g sinθ − m l θ̇² sinθ cosθ − cosθ · u ) / (l · den)  = f4 + b4·u

The system is frictionless, so with u = 0 the energy (see :func:`energy`) is conserved.
The functions are compiled with numba and callable from Python as well.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def accelerations(
    theta: float, theta_dot: float, force: float, M: float, m: float, l: float, g: float
) -> tuple[float, float]:
    """(ẍ in m/s², θ̈ in rad/s²) under a horizontal force on the cart (N), eq. (8.72)."""
    sin, cos = math.sin(theta), math.cos(theta)
    den = M + m * sin * sin
    x_ddot = (m * l * theta_dot * theta_dot * sin - m * g * sin * cos + force) / den
    theta_ddot = ((M + m) * g * sin - m * l * theta_dot * theta_dot * sin * cos - cos * force) / (
        l * den
    )
    return x_ddot, theta_ddot


@njit(cache=True, nogil=True)
def pole_input_gain(theta: float, M: float, m: float, l: float) -> float:
    """b4 = −cosθ / (l (M + m sin²θ)) of (8.72), in rad/(s²·N): how the force moves θ̈."""
    sin = math.sin(theta)
    return -math.cos(theta) / (l * (M + m * sin * sin))


def energy(state: np.ndarray, M: float, m: float, l: float, g: float) -> np.ndarray:
    """Total mechanical energy in J of states shaped (..., 4), potential zero at the pivot.

    E = ½(M+m)ẋ² + m l ẋ θ̇ cosθ + ½ m l² θ̇² + m g l cosθ
    """
    x_dot, theta, theta_dot = state[..., 1], state[..., 2], state[..., 3]
    return (
        0.5 * (M + m) * x_dot**2
        + m * l * x_dot * theta_dot * np.cos(theta)
        + 0.5 * m * l**2 * theta_dot**2
        + m * g * l * np.cos(theta)
    )
