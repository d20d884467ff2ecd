"""The inertia-wheel pendulum's linear limit: the law (8.27), (8.64) with ℓ → ∞ and Ĝ = 0
on the plant linearised upright, for the gain check (:mod:`cartpole_ftc.analysis.gains`).

Near upright the model's coordinates are linear in the state, with ĉ = Ĵ_p/(m̂ g) and
d̂11 = Ĵ_p + Î_w (the model's parameters; the plant's g):

    z1 = ĉ(d̂11 θ + Î_w φ)    z2 = ĉ(d̂11 θ̇ + Î_w φ̇)    z3 = Ĵ_p θ    z4 = Ĵ_p θ̇,

and the law's torque is τ = −v = k1 z1 + k2 z2 + k3 z3 + k4 z4 with k4 = β4, k3 = β3β4,
k2 = β2β3β4, k1 = β1β2β3β4. With the wheel's absolute angle ψ = θ + φ, τ = A(s)·θ + B(s)·ψ
where, writing r = ĉ Î_w,

    A(s) = ĉ Ĵ_p (k1 + k2 s) + Ĵ_p (k3 + k4 s),     B(s) = r (k1 + k2 s),

and the true plant (J_p, I_w, m̄) linearised, J_p θ̈ = m̄ g θ − τ and I_w ψ̈ = τ, closes the
loop with the determinant I_w s²·(J_p s² − m̄ g + A) − B·(J_p s² − m̄ g) = 0. Divided by
I_w J_p it is

    P(s) = s⁴ + [Ĵ_p k4 + ĉ k2 (Ĵ_p − J_p Î_w/I_w)]/J_p · s³
              + [Ĵ_p k3 + ĉ k1 (Ĵ_p − J_p Î_w/I_w) − m̄ g]/J_p · s²
              + m̄ g r k2/(I_w J_p) · s  +  m̄ g r k1/(I_w J_p),

which with the model equal to the plant is s⁴ + k4 s³ + (k3 − m̄ g/J_p) s² + k2 s + k1: the
cart–pole's polynomial with M l = 1 and (M + m) g = m̄ g/J_p. Checked against a numerical
Jacobian of :func:`closed_loop_rates`, built from the one copy of the physics.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cartpole_ftc.controllers.api import (
    LINEAR_Q,
    LINEAR_S,
    chain_gains,
    force,
    gain_roots,
    virtual_law,
)
from cartpole_ftc.systems.inertia_wheel.normal_form import input_gain, to_normal_form
from cartpole_ftc.systems.inertia_wheel.plant import rates


def characteristic_polynomial(
    beta: Sequence[float], plant: Sequence[float], model: Sequence[float]
) -> np.ndarray:
    """Coefficients of s⁴ … s⁰ of the closed loop, 1/s^k; ``plant`` and ``model`` are
    (J_p kg·m², I_w kg·m², m̄ kg·m, g m/s²), the model's g being the plant's."""
    k1, k2, k3, k4 = chain_gains(beta)
    J, I, mbar, g = plant
    J_hat, I_hat, m_hat, _ = model
    c = J_hat / (m_hat * g)
    r = c * I_hat
    share = J_hat - J * I_hat / I  # how much of z2's gain survives in the wrong model
    return np.array(
        [
            1.0,
            (J_hat * k4 + c * k2 * share) / J,
            (J_hat * k3 + c * k1 * share - mbar * g) / J,
            mbar * g * r * k2 / (I * J),
            mbar * g * r * k1 / (I * J),
        ]
    )


def closed_loop_rates(
    state: np.ndarray, beta: Sequence[float], plant: Sequence[float], model: Sequence[float]
) -> np.ndarray:
    """ṡ = (θ̇, θ̈, φ̇, φ̈) of the plant under the law's linear limit, with the core's own
    functions (normal form, recursion, sign of b4, right-hand side)."""
    z = np.array(to_normal_form(state[0], state[1], state[2], state[3], tuple(model)))
    roots = gain_roots(np.asarray(beta, dtype=float), LINEAR_Q)
    v, _ = virtual_law(z, 0.0, beta[3], roots, LINEAR_Q, LINEAR_S, 0.0)
    torque = force(v, input_gain(state[0]))
    s = (state[0], state[1], state[2], state[3])
    return np.array(rates(s, torque, np.asarray(plant, dtype=float)))
