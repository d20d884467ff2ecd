"""Adding a power integrator with an adaptive compensator: (8.26)–(8.27), (8.64)–(8.65).

For a chain of order n with precision parameter ℓ ≥ 1,

    q_m = (4ℓn + 3 − 2m) / (4ℓn + 1),  m = 1 … n+1       S = (4ℓn − 1) / (4ℓn + 1)

and, with reference z1d* (the cart set-point),

    e_1 = z_1 − z1d*
    e_m = z_m^{1/q_m} + β_{m−1}^{1/q_m} · e_{m−1}         m = 2 … n   (8.27)
    σ   = e_n^{1+S−q_n}                                              (8.65)
    v   = −β_n · e_n^{q_{n+1}} − Ĝ · sign(σ)                         (8.64)
    dĜ/dt = γ |σ|                                                    (8.65)

Every exponent is a ratio of odd integers, so ``x^r`` means sign(x)·|x|^r. The chapter's
(8.76) prints 1/q2 for the exponents of e3 and e4, (8.64) prints q_n + 1 for q_{n+1} and
(8.65) drops the index of e_n; the general (8.27) is implemented here.

The law assumes sign(b_n) = +1 (Assumption 8.2). The cart–pole has b4 < 0 on |θ| < π/2, so
the force applied is u = sign(b4)·v; :func:`force` does that.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit


def exponents(n: int, ell: int) -> tuple[np.ndarray, float]:
    """(q_1 … q_{n+1}, S) for a chain of order ``n`` and precision parameter ``ell``."""
    denominator = 4 * ell * n + 1
    q = np.array([(4 * ell * n + 3 - 2 * m) / denominator for m in range(1, n + 2)])
    return q, (4 * ell * n - 1) / denominator


# ℓ → ∞ in (8.26): every q_m → 1 and S → 1, so (8.27) and (8.64) become linear.
LINEAR_Q = np.ones(5)
LINEAR_S = 1.0


def chain_gains(beta: Sequence[float]) -> tuple[float, float, float, float]:
    """(k1, k2, k3, k4) of the law's linear limit v = k1 z1 + … + k4 z4: β1β2β3β4, β2β3β4,
    β3β4 and β4."""
    b1, b2, b3, b4 = beta
    k4 = b4
    k3 = b3 * k4
    k2 = b2 * k3
    return b1 * k2, k2, k3, k4


def gain_roots(beta: np.ndarray, q: np.ndarray) -> np.ndarray:
    """β_{m−1}^{1/q_m} for m = 2 … n, the factors of e_{m−1} in (8.27); computed once."""
    n = len(beta)
    return np.array([beta[m - 2] ** (1.0 / q[m - 1]) for m in range(2, n + 1)])


@njit(cache=True, nogil=True)
def signed_power(x: float, r: float) -> float:
    """sign(x)·|x|^r, the real odd-ratio power of the chapter."""
    return math.copysign(abs(x) ** r, x)


@njit(cache=True, nogil=True)
def virtual_law(
    z: np.ndarray,
    z1_ref: float,
    beta_n: float,
    roots: np.ndarray,
    q: np.ndarray,
    S: float,
    g_hat: float,
) -> tuple[float, float]:
    """(v, σ): the control of the ideal chain (sign(b_n) = +1) and the sliding variable.

    ``z`` holds z_1 … z_n, ``roots`` comes from :func:`gain_roots`, ``q`` and ``S`` from
    :func:`exponents`; ``g_hat`` is Ĝ in N. Units of v are those of the force.
    """
    n = z.shape[0]
    e = z[0] - z1_ref
    for m in range(2, n + 1):
        e = signed_power(z[m - 1], 1.0 / q[m - 1]) + roots[m - 2] * e
    sigma = signed_power(e, 1.0 + S - q[n - 1])
    v = -beta_n * signed_power(e, q[n]) - g_hat * np.sign(sigma)
    return v, sigma


@njit(cache=True, nogil=True)
def force(v: float, input_gain: float) -> float:
    """The force u = sign(b_n)·v that makes the ideal-chain law act with the right sign."""
    return v if input_gain >= 0.0 else -v
