"""The inertia-wheel pendulum's change of coordinates into the chain form (8.24).

With d11 = J_p + I_w (:mod:`~cartpole_ftc.systems.inertia_wheel.plant`) and c = J_p/(m̄ g):

    z1 = c·(d11 θ + I_w φ)            kg·m²·s²
    z2 = c·(d11 θ̇ + I_w φ̇)            kg·m²·s
    z3 = J_p · sin θ                  kg·m²
    z4 = J_p · cos θ · θ̇              kg·m²/s

Derivation, step by step, from d11 θ̈ + I_w φ̈ = m̄ g sin θ and I_w(θ̈ + φ̈) = τ:

1. φ is cyclic and the inertia matrix constant, so the first equation integrates once:
   the total angular momentum about the pivot, d11 θ̇ + I_w φ̇, has the derivative
   m̄ g sin θ, free of τ. So z1 = c(d11 θ + I_w φ) has ż1 = z2 and
   ż2 = c(d11 θ̈ + I_w φ̈) = c·m̄ g sin θ = J_p sin θ = z3, both exactly: d1 = d2 = 0.
2. ż3 = J_p cos θ · θ̇ = z4, exactly: d3 = 0.
3. With θ̈ = (m̄ g sin θ − τ)/J_p,
       ż4 = J_p(cos θ · θ̈ − sin θ · θ̇²)
          = m̄ g sin θ cos θ − J_p θ̇² sin θ  −  cos θ · τ
          = f4(θ, θ̇) + b4(θ)·τ,          b4 = −cos θ.

So the chain is the chapter's (8.24) of order n = 4, the torque entering the last equation
only, through b4 = −cos θ: negative on |θ| < π/2, as the cart–pole's is, and the law applies
τ = sign(b4)·v (:func:`~cartpole_ftc.controllers.api.force`). The scale c makes b4 a pure
number, so that ż4 is a torque (N·m) and the law's gains need no factor of the plant's
size: the coordinates scaled by c = 1 instead (z3 = (m̄ g/d11) sin θ) put b4 near −1.7e4 for
the kit's parameters, and the law with the same linear limit then diverges from 0.3 rad.
The map is smooth everywhere and one-to-one on |θ| < π/2 (θ = asin(z3/J_p),
θ̇ = z4/(J_p cos θ), then φ and φ̇ from z1 and z2): its one singular set is cos θ = 0,
|θ| = π/2, where b4 vanishes, the region Spong et al. exclude too.

Near upright ż4 ≈ (m̄ g/J_p)·z3 − τ, so the linear law τ = −v = k1 z1 + … + k4 z4 gives the
closed loop s⁴ + k4 s³ + (k3 − m̄ g/J_p) s² + k2 s + k1 (k4 = β4, k3 = β3β4, …), the
cart–pole's polynomial with M l = 1 and (M + m) g = m̄ g/J_p.

The controller evaluates the map with its *nominal* J_p, I_w and m̄ (and the plant's g).
Then ż1 = z2 and ż3 = z4 still hold exactly, but ż2 = z3 only when the model is the plant:
with a wrong model the torque enters ż2 as well, an uncertainty the law must absorb, as a
wrong l does in the cart–pole's (8.73).
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, nogil=True)
def to_normal_form(
    theta: float, theta_dot: float, phi: float, phi_dot: float, model: tuple
) -> tuple[float, float, float, float]:
    """(z1, z2, z3, z4) of a state; ``model`` = (J_p kg·m², I_w kg·m², m̄ kg·m, g m/s²).
    NaN outside |θ| < π/2, where the map is not one-to-one."""
    if not math.cos(theta) > 0.0:
        return math.nan, math.nan, math.nan, math.nan
    J_p, I_w, mbar, g = model[0], model[1], model[2], model[3]
    d11, c = J_p + I_w, J_p / (mbar * g)
    return (
        c * (d11 * theta + I_w * phi),
        c * (d11 * theta_dot + I_w * phi_dot),
        J_p * math.sin(theta),
        J_p * math.cos(theta) * theta_dot,
    )


@njit(cache=True, nogil=True)
def input_gain(theta: float) -> float:
    """b4 = −cos θ: how the torque (N·m) moves ż4 (N·m), whatever the parameters."""
    return -math.cos(theta)
