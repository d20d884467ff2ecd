"""Swinging the pole up by energy control, and the modes of a swing-up-and-catch controller.

The pole's energy, in Åström & Furuta's convention ("Swinging up a pendulum by energy
control", Automatica 36 (2000) 287–295), zero upright at rest:

    E = ½ J_p θ̇² + m g l (cos θ − 1)        J_p = J + m l² (kg·m², about the pivot)

so hanging at rest E = −2 m g l. With the cart's acceleration a (the pivot's), the pole's
own equation J_p θ̈ = m g l sin θ − m l a cos θ gives Ė = −m l a θ̇ cos θ: the cart can
only pump energy while θ̇ cos θ ≠ 0.

The variant used is the smooth law with a cart-centring term, the one of Chung & Hauser
(Automatica 31, 1995) and of Tedrake's Underactuated Robotics, in acceleration:

    a = sat_{a_max}( k_E · (E − E_0) · θ̇ cos θ ) − k_x (x − x_ref) − k_v ẋ

Why this one and not Åström–Furuta's bang-bang sat(k E sign(θ̇ cos θ)): a track of ±0.35 m
leaves no room for a cart that pumps at the actuator's limit, and the sign of θ̇ cos θ, read
through encoders and a filtered velocity, flickers near its zeros, which the bang-bang law
turns into full-force chatter. The smooth law makes Ė = −m l k_E (E − E_0) θ̇² cos² θ (with
the centring term off and no friction), so E rises monotonically toward E_0 from below and
falls toward it from above; the centring spring-damper (k_x in 1/s², k_v in 1/s) keeps the
cart on its rail at the price of more swings. Åström and Furuta aim at E_0 = 0; the target
here is a margin E_0 ≥ 0 above it (J), because the friction the law does not model, and
the centring term, which works against the pump, leave a swing aimed at 0 settling short
of upright. At rest hanging, θ̇ = 0 gives a = 0: the smooth
law needs a nudge to start, as any motion of the pole grows from there.

The target rises by itself (``energy_step``, J): the law measures E with the controller's
model, so on a plant whose pole is heavier or shorter than the model says the same E_0 is short
of the true upright energy, and on a lighter or longer one well past it. On the IP02 the
±20 % corners of m and l put the true m g l/J_p from −14 % to +17 % of the model's; a fixed
E_0 that brings the stiffest corner's pole up (≈ 0.25 J, a sixth of 2 m g l) throws the
softest one over the top at 5 rad/s, faster than the catch can hold inside the track. So the
law starts at E_0 = ``energy_margin`` and each time the pole turns back in the upper half
(|θ| < π/2, θ θ̇ > 0 after moving up) without having been caught, it adds ``energy_step`` to
E_0: it climbs in steps to the least target that brings this plant's pole to the catch, which
then arrives at about the same speed whatever the corner. One step per visit to the upper
half: the latch re-arms only below the horizontal, so a noisy θ̇ near the turning point raises
it once. A catch keeps the target reached (a pole lost again needs as much).

The acceleration is asked of the cart through the controller's model (partial feedback
linearisation of the collocated coordinate): with θ̈ from the pole's equation,

    F = (M + m) a + m l cos θ · θ̈ − m l θ̇² sin θ,   θ̈ = (m g l sin θ − m l a cos θ)/J_p

in N, with the nominal M, m, l and the pole's J. Units: k_E in m/s² per J per rad/s,
a_max in m/s².
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

SWINGING, BALANCING = 0, 1
# The swing parameters as the compiled loop takes them (an array in this order).
ENERGY_GAIN, ENERGY_MARGIN, ACCEL_LIMIT, CART_GAIN, CART_DAMPING = range(5)
CATCH_ANGLE, RELEASE_ANGLE = 5, 6
MODEL_M, MODEL_m, MODEL_l, MODEL_J, MODEL_g = range(7, 12)
ENERGY_STEP = 12
N_SWING = 13


@njit(cache=True, nogil=True)
def wrapped(theta: float) -> float:
    """θ wrapped to (−π, π], rad: 0 upright, whichever turn the pole is on."""
    turned = (theta + math.pi) % (2.0 * math.pi)  # in [0, 2π)
    if turned == 0.0:
        turned = 2.0 * math.pi
    return turned - math.pi


def wrapped_angles(theta: np.ndarray) -> np.ndarray:
    """:func:`wrapped`, element by element: θ wrapped to (−π, π], rad."""
    return math.pi - np.mod(math.pi - np.asarray(theta, dtype=np.float64), 2.0 * math.pi)


@njit(cache=True, nogil=True)
def pole_energy(theta: float, theta_dot: float, m: float, l: float, g: float, J: float) -> float:
    """E = ½(J + m l²)θ̇² + m g l (cos θ − 1) in J: 0 upright at rest, −2 m g l hanging."""
    return 0.5 * (J + m * l * l) * theta_dot * theta_dot + m * g * l * (math.cos(theta) - 1.0)


@njit(cache=True, nogil=True)
def swing_acceleration(
    x_error: float, x_dot: float, theta: float, theta_dot: float, swing, target: float
) -> float:
    """The cart acceleration the swing law asks for, m/s², aiming at the energy ``target``
    (E_0, J; see the module docstring)."""
    m, l, g, J = swing[MODEL_m], swing[MODEL_l], swing[MODEL_g], swing[MODEL_J]
    energy = pole_energy(theta, theta_dot, m, l, g, J)
    pump = swing[ENERGY_GAIN] * (energy - target) * theta_dot * math.cos(theta)
    limit = swing[ACCEL_LIMIT]
    pump = min(max(pump, -limit), limit)
    return pump - swing[CART_GAIN] * x_error - swing[CART_DAMPING] * x_dot


@njit(cache=True, nogil=True)
def swing_force(
    x_error: float, x_dot: float, theta: float, theta_dot: float, swing, target: float
) -> float:
    """The force, N, that gives the model's cart the swing law's acceleration toward the
    energy ``target`` (J)."""
    M, m, l, g = swing[MODEL_M], swing[MODEL_m], swing[MODEL_l], swing[MODEL_g]
    a = swing_acceleration(x_error, x_dot, theta, theta_dot, swing, target)
    sin, cos = math.sin(theta), math.cos(theta)
    pole_inertia = swing[MODEL_J] + m * l * l
    theta_ddot = (m * g * l * sin - m * l * a * cos) / pole_inertia
    return (M + m) * a + m * l * cos * theta_ddot - m * l * theta_dot * theta_dot * sin


@njit(cache=True, nogil=True)
def raised_target(
    target: float, armed: bool, theta: float, theta_dot: float, swing
) -> tuple[float, bool]:
    """(E_0 in J, armed) after reading θ wrapped (rad) and θ̇ (rad/s) while swinging: one
    ``energy_step`` more when the pole turns back in the upper half, armed again once it is
    below the horizontal (see the module docstring)."""
    if abs(theta) > 0.5 * math.pi:
        return target, True
    if armed and theta * theta_dot > 0.0:  # moving away from upright: it turned back
        return target + swing[ENERGY_STEP], False
    return target, armed


@njit(cache=True, nogil=True)
def next_mode(mode: int, angle: float, swing) -> int:
    """The mode after reading |θ| wrapped (``angle``, rad): the catch when it falls below
    the catch angle, the release when it passes the catch angle plus the hysteresis."""
    if mode == SWINGING and angle < swing[CATCH_ANGLE]:
        return BALANCING
    if mode == BALANCING and angle > swing[RELEASE_ANGLE]:
        return SWINGING
    return mode
