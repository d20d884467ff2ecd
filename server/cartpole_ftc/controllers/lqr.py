"""The classical baseline: LQR on the nominal model linearised about the upright equilibrium.

u = −K (s − s_ref), s = [x, ẋ, θ, θ̇], s_ref = [x_ref, 0, 0, 0], K from the continuous-time
algebraic Riccati equation with Q = diag(q) and R = r. The linearisation differentiates the
plant's own equations (:mod:`cartpole_ftc.plant`) so the physics is written once.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.linalg import LinAlgError
from scipy.linalg import solve_continuous_are

from cartpole_ftc.plant import accelerations

_STEP = 1e-6  # central-difference step; the error is O(step²)
NO_GAIN = "no LQR gain stabilises this model"


def linearise(M: float, m: float, l: float, g: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of ṡ = A s + B u about s = 0, u = 0, by central differences of (8.72)."""

    def rates(theta: float, theta_dot: float, u: float) -> np.ndarray:
        return np.array(accelerations(theta, theta_dot, u, M, m, l, g))

    columns = {
        "theta": (rates(_STEP, 0, 0) - rates(-_STEP, 0, 0)) / (2 * _STEP),
        "theta_dot": (rates(0, _STEP, 0) - rates(0, -_STEP, 0)) / (2 * _STEP),
        "u": (rates(0, 0, _STEP) - rates(0, 0, -_STEP)) / (2 * _STEP),
    }
    A = np.zeros((4, 4))
    A[0, 1] = A[2, 3] = 1.0
    A[[1, 3], 2] = columns["theta"]
    A[[1, 3], 3] = columns["theta_dot"]
    B = np.zeros((4, 1))
    B[[1, 3], 0] = columns["u"]
    return A, B


def lqr_gain(M: float, m: float, l: float, g: float, q: list[float], r: float) -> np.ndarray:
    """The state-feedback gain K (shape (4,), N per unit of each state)."""
    return _gain(float(M), float(m), float(l), float(g), tuple(map(float, q)), float(r)).copy()


# A request's gain is needed twice, to validate it and to run it (and the page re-runs one
# request on every edit): remember recent ones rather than solve the Riccati equation again.
@lru_cache(maxsize=256)
def _gain(M: float, m: float, l: float, g: float, q: tuple[float, ...], r: float) -> np.ndarray:
    return riccati_gain(*linearise(M, m, l, g), q, r)


def riccati_gain(A: np.ndarray, B: np.ndarray, q: tuple[float, ...], r: float) -> np.ndarray:
    """K = R⁻¹BᵀP of ṡ = A s + B u with Q = diag(q), R = r, for any system of one input;
    raises LinAlgError, saying why, when no gain stabilises it."""
    try:
        P = solve_continuous_are(A, B, np.diag(q), np.array([[r]]))
    except LinAlgError as error:
        raise LinAlgError(f"{NO_GAIN}: the Riccati equation has no solution ({error})") from None
    gain = (B.T @ P).ravel() / r
    # For a model that is not stabilisable (gravity 0) scipy 1.17 raises or returns a P,
    # depending on the LAPACK build: the closed loop itself tells whether the gain stabilises.
    poles = np.linalg.eigvals(A - B @ gain[np.newaxis, :])
    if not np.all(poles.real < 0):
        raise LinAlgError(
            f"{NO_GAIN}: the closed loop has poles {np.round(poles, 6)} not in the left half-plane"
        )
    return gain
