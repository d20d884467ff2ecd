"""The inertia-wheel pendulum's LQR baseline, on its nominal model linearised upright.

τ = −K s, s = (θ, θ̇, φ, φ̇), K from the continuous-time algebraic Riccati equation with
Q = diag(q) (in the inverse squares of rad, rad/s, rad, rad/s) and R = r (1/(N·m)²). The
linearisation differentiates the plant's own equations
(:mod:`~cartpole_ftc.systems.inertia_wheel.plant`), so the physics is written once:

    θ̈ ≈ (m̄ g θ − τ)/J_p        φ̈ ≈ τ/I_w − θ̈.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from cartpole_ftc.controllers.lqr import riccati_gain
from cartpole_ftc.systems.inertia_wheel.plant import accelerations

_STEP = 1e-6  # central-difference step; the error is O(step²)


def linearise(J_p: float, I_w: float, mbar: float, g: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of ṡ = A s + B τ about s = 0, τ = 0, by central differences of the plant."""

    def ddot(theta: float, torque: float) -> np.ndarray:
        return np.array(accelerations(theta, torque, J_p, I_w, mbar, g))

    by_theta = (ddot(_STEP, 0.0) - ddot(-_STEP, 0.0)) / (2 * _STEP)
    by_torque = (ddot(0.0, _STEP) - ddot(0.0, -_STEP)) / (2 * _STEP)
    A = np.zeros((4, 4))
    A[0, 1] = A[2, 3] = 1.0
    A[[1, 3], 0] = by_theta
    B = np.zeros((4, 1))
    B[[1, 3], 0] = by_torque
    return A, B


def lqr_gain(J_p: float, I_w: float, mbar: float, g: float, q: list[float], r: float) -> np.ndarray:
    """The state-feedback gain K (shape (4,), N·m per unit of each state)."""
    args = (float(J_p), float(I_w), float(mbar), float(g), tuple(map(float, q)), float(r))
    return _gain(*args).copy()


@lru_cache(maxsize=256)
def _gain(
    J_p: float, I_w: float, mbar: float, g: float, q: tuple[float, ...], r: float
) -> np.ndarray:
    return riccati_gain(*linearise(J_p, I_w, mbar, g), q, r)
