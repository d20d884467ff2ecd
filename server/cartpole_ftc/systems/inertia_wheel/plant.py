"""The inertia-wheel (reaction-wheel) pendulum of Spong, Corke & Lozano, "Nonlinear control
of the Reaction Wheel Pendulum", Automatica 37 (2001) 1845–1851: the one copy of its physics.

A pendulum swings about a fixed pivot; at its end a motor spins a wheel. The motor's torque
τ acts between pendulum and wheel, so the pendulum is moved only by the wheel's reaction.

| index | state | meaning                                              | unit  |
|-------|-------|------------------------------------------------------|-------|
| 0     | θ     | pendulum angle, 0 upright                            | rad   |
| 1     | θ̇     | pendulum angular velocity                            | rad/s |
| 2     | φ     | wheel angle relative to the pendulum                 | rad   |
| 3     | φ̇     | wheel speed relative to the pendulum (the motor's)   | rad/s |

Parameters: J_p the pendulum's inertia about the pivot without the wheel's own spin (the
wheel's mass counted as a point at its axle), I_w the wheel's inertia about its axle, m̄ the
mass moment (total mass times the pivot-to-centre-of-mass distance, kg·m), g.

Equations (Lagrange). The wheel's absolute angle is θ + φ, so

    T = ½ J_p θ̇² + ½ I_w (θ̇ + φ̇)²        V = m̄ g cos θ

and with the torque τ on φ (none on θ: the motor's reaction is inside the system):

    d11 θ̈ + I_w φ̈ − m̄ g sin θ = 0        I_w θ̈ + I_w φ̈ = τ,        d11 = J_p + I_w,

Spong's d11 q̈1 + d12 q̈2 − m̄ g sin q1 = 0, d21 q̈1 + d22 q̈2 = τ with d12 = d21 = d22 = I_w.
Subtracting the second from the first gives the accelerations

    θ̈ = (m̄ g sin θ − τ) / J_p            φ̈ = τ / I_w − θ̈.

With τ = 0 the wheel's absolute angular momentum I_w(θ̇ + φ̇) is constant (its derivative
is τ) and the energy :func:`energy` is conserved. The functions are compiled with numba
and callable from Python as well.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def accelerations(
    theta: float, torque: float, J_p: float, I_w: float, mbar: float, g: float
) -> tuple[float, float]:
    """(θ̈, φ̈) in rad/s² under the motor's torque (N·m); the inertias in kg·m², m̄ in kg·m."""
    theta_ddot = (mbar * g * math.sin(theta) - torque) / J_p
    return theta_ddot, torque / I_w - theta_ddot


@njit(cache=True, nogil=True)
def rates(s, torque, plant):
    """ṡ of the state ``s`` = (θ, θ̇, φ, φ̇) under ``torque`` (N·m); ``plant`` as
    :func:`~cartpole_ftc.systems.inertia_wheel.loop.plant_parameters` orders it."""
    J_p, I_w, mbar, g = plant[0], plant[1], plant[2], plant[3]
    theta_ddot, phi_ddot = accelerations(s[0], torque, J_p, I_w, mbar, g)
    return s[1], theta_ddot, s[3], phi_ddot


def energy(state: np.ndarray, J_p: float, I_w: float, mbar: float, g: float) -> np.ndarray:
    """Total mechanical energy in J of states shaped (..., 4), potential zero at the pivot.

    E = ½ d11 θ̇² + I_w θ̇ φ̇ + ½ I_w φ̇² + m̄ g cos θ,   d11 = J_p + I_w
    """
    theta, theta_dot, phi_dot = state[..., 0], state[..., 1], state[..., 3]
    d11 = J_p + I_w
    return (
        0.5 * d11 * theta_dot**2
        + I_w * theta_dot * phi_dot
        + 0.5 * I_w * phi_dot**2
        + mbar * g * np.cos(theta)
    )


def wheel_momentum(state: np.ndarray, I_w: float) -> np.ndarray:
    """The wheel's absolute angular momentum I_w(θ̇ + φ̇), kg·m²/s, of states (..., 4)."""
    return I_w * (state[..., 1] + state[..., 3])
