"""The cart–pole of the chapter's (8.71)–(8.72), with a pole of its own inertia and friction:
the one copy of its physics.

A cart of mass M slides on a horizontal rail, pushed by a horizontal force u; a pole of mass
m, its centre of mass at distance l from the pivot and its moment of inertia J about that
centre, swings about the pivot on the cart. J = 0 is the chapter's point mass.

| index | state | meaning                          | unit  |
|-------|-------|----------------------------------|-------|
| 0     | x     | cart position on the rail        | m     |
| 1     | ẋ     | cart velocity                    | m/s   |
| 2     | θ     | pole angle, 0 upright, π hanging | rad   |
| 3     | θ̇     | pole angular velocity            | rad/s |

Friction, all zero in the chapter: viscous on the cart, b (N·s/m); Coulomb on the cart,
F_c (N), smoothed as F_c·tanh(ẋ/v_s) with v_s = ``COULOMB_VELOCITY`` = 0.01 m/s (a true
sign(ẋ) would make the right-hand side discontinuous, which no fixed-step RK4 integrates
honestly; :func:`damping_time` bounds the step that keeps the smoothed one non-stiff);
viscous at the pivot, c (N·m·s/rad).

Derivation (Lagrange). The pole's centre is at (x + l sinθ, l cosθ), so

    T = ½(M+m)ẋ² + m l ẋ θ̇ cosθ + ½(m l² + J)θ̇²        V = m g l cosθ

and with the generalised forces F = u − b ẋ − F_c tanh(ẋ/v_s) on x and τ = −c θ̇ on θ:

    (M+m) ẍ + m l cosθ θ̈ − m l θ̇² sinθ = F
    m l cosθ ẍ + (m l² + J) θ̈ − m g l sinθ = τ

Solved for the accelerations, with λ = J/(m l²) and ``den = M + m sin²θ + λ(M+m)``:

    ẍ = ( m l θ̇² sinθ − m g sinθ cosθ + F + λ(F + m l θ̇² sinθ) − cosθ·τ/l ) / den
    θ̈ = ( (M+m) g sinθ − m l θ̇² sinθ cosθ − cosθ·F + (M+m)·τ/(m l) ) / (l · den)

With J = 0 and no friction these are (8.72) term for term; the code adds J's and the
pivot's terms only when they are not zero, the Coulomb term likewise, and b·ẋ = 0 changes
no bit, so that it computes exactly the chapter's numbers there:

    ẍ = ( m l θ̇² sinθ − m g sinθ cosθ + u ) / den                   = f2 + b2·u
    θ̈ = ( (M+m) g sinθ − m l θ̇² sinθ cosθ − cosθ · u ) / (l · den)  = f4 + b4·u

The energy (see :func:`energy`) is conserved without friction and u, and friction never
raises it. The controller's normal form (8.73) keeps the chapter's point-mass model: a real
pole's J and the friction are uncertainties it must absorb. The functions are compiled with
numba and callable from Python as well.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

COULOMB_VELOCITY = 0.01  # m/s: v_s of the smoothed Coulomb friction F_c·tanh(ẋ/v_s)


@njit(cache=True, nogil=True)
def accelerations(
    theta: float,
    theta_dot: float,
    force: float,
    M: float,
    m: float,
    l: float,
    g: float,
    x_dot: float = 0.0,
    J: float = 0.0,
    b: float = 0.0,
    F_c: float = 0.0,
    c: float = 0.0,
) -> tuple[float, float]:
    """(ẍ in m/s², θ̈ in rad/s²) under a horizontal force on the cart (N).

    ``x_dot`` (m/s) matters only to the cart's friction: viscous ``b`` (N·s/m) and Coulomb
    ``F_c`` (N, smoothed); ``J`` is the pole's inertia about its centre (kg·m²), ``c`` the
    pivot's viscous friction (N·m·s/rad). Left at 0 they give the chapter's (8.72).
    """
    sin, cos = math.sin(theta), math.cos(theta)
    cart = force - b * x_dot
    if F_c != 0.0:  # tanh is dear, and the chapter's plant has no such friction
        cart -= F_c * math.tanh(x_dot / COULOMB_VELOCITY)
    whirl = m * l * theta_dot * theta_dot * sin  # the pole's centripetal pull on the cart
    den = M + m * sin * sin
    x_num = whirl - m * g * sin * cos + cart
    theta_num = (M + m) * g * sin - m * l * theta_dot * theta_dot * sin * cos - cos * cart
    if J != 0.0 or c != 0.0:  # the pole's own inertia and the pivot's friction
        lam = J / (m * l * l)
        torque = -c * theta_dot
        den += lam * (M + m)
        x_num += lam * (cart + whirl) - cos * torque / l
        theta_num += (M + m) * torque / (m * l)
    return x_num / den, theta_num / (l * den)


def damping_time(inertia: float, damping: float) -> float:
    """inertia/damping in s: the time constant a viscous friction gives the motion it brakes
    (kg over N·s/m, or kg·m² over N·m·s/rad); infinite without friction.

    RK4 integrates such a friction faithfully, not merely stably, with steps no longer than
    this. The smoothed Coulomb friction acts near ẋ = 0 as a viscous one of F_c/v_s N·s/m.
    """
    return math.inf if damping == 0.0 else inertia / damping


@njit(cache=True, nogil=True)
def pole_input_gain(theta: float, M: float, m: float, l: float) -> float:
    """b4 = −cosθ / (l (M + m sin²θ)) of (8.72), in rad/(s²·N): how the force moves θ̈."""
    sin = math.sin(theta)
    return -math.cos(theta) / (l * (M + m * sin * sin))


def energy(state: np.ndarray, M: float, m: float, l: float, g: float, J: float = 0.0) -> np.ndarray:
    """Total mechanical energy in J of states shaped (..., 4), potential zero at the pivot.

    E = ½(M+m)ẋ² + m l ẋ θ̇ cosθ + ½(m l² + J)θ̇² + m g l cosθ
    """
    x_dot, theta, theta_dot = state[..., 1], state[..., 2], state[..., 3]
    return (
        0.5 * (M + m) * x_dot**2
        + m * l * x_dot * theta_dot * np.cos(theta)
        + 0.5 * m * l**2 * theta_dot**2
        + m * g * l * np.cos(theta)
        + 0.5 * J * theta_dot**2
    )
