"""Facts about the inertia-wheel pendulum's normal form, checked symbolically."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from cartpole_ftc.systems.inertia_wheel.normal_form import input_gain, to_normal_form
from cartpole_ftc.systems.inertia_wheel.schema import (
    KIT_MASS_MOMENT,
    KIT_PENDULUM_INERTIA,
    KIT_WHEEL_INERTIA,
)

theta, theta_dot, phi, phi_dot, tau = sp.symbols("theta theta_dot phi phi_dot tau", real=True)
J_p, I_w, mbar, g = sp.symbols("J_p I_w mbar g", positive=True)
STATE = (theta, theta_dot, phi, phi_dot)


def spong_accelerations(J, I, m):
    """θ̈, φ̈ solved from Spong's d11 θ̈ + I φ̈ − m̄ g sin θ = 0, I θ̈ + I φ̈ = τ, d11 = J + I."""
    a, b = sp.symbols("a b")
    solved = sp.solve([(J + I) * a + I * b - m * g * sp.sin(theta), I * a + I * b - tau], [a, b])
    return solved[a], solved[b]


def chain(J, I, m):
    """The docstring's z1 … z4 with the model's J_p, I_w and m̄."""
    c = J / (m * g)
    return (
        c * ((J + I) * theta + I * phi),
        c * ((J + I) * theta_dot + I * phi_dot),
        J * sp.sin(theta),
        J * sp.cos(theta) * theta_dot,
    )


def derivative(expression, accelerations):
    """d/dt of a function of the state along the plant's motion."""
    theta_ddot, phi_ddot = accelerations
    rates = (theta_dot, theta_ddot, phi_dot, phi_ddot)
    return sum(sp.diff(expression, x) * rate for x, rate in zip(STATE, rates, strict=True))


def test_the_chain_is_exact_and_the_torque_enters_the_last_equation_through_minus_cos_theta():
    plant = spong_accelerations(J_p, I_w, mbar)
    z = chain(J_p, I_w, mbar)
    for i in range(3):
        assert sp.simplify(derivative(z[i], plant) - z[i + 1]) == 0  # d1 = d2 = d3 = 0
    z4_dot = sp.expand(derivative(z[3], plant))
    assert sp.simplify(sp.diff(z4_dot, tau) + sp.cos(theta)) == 0  # b4 = −cos θ
    f4 = z4_dot.subs(tau, 0)
    expected = mbar * g * sp.sin(theta) * sp.cos(theta) - J_p * theta_dot**2 * sp.sin(theta)
    assert sp.simplify(f4 - expected) == 0


def test_with_a_wrong_model_the_torque_enters_z2_dot_and_only_there_besides_z4_dot():
    J_hat, I_hat, m_hat = sp.symbols("J_hat I_hat m_hat", positive=True)
    plant = spong_accelerations(J_p, I_w, mbar)
    z = chain(J_hat, I_hat, m_hat)
    rates = [sp.simplify(derivative(z[i], plant)) for i in range(3)]
    assert sp.simplify(rates[0] - z[1]) == 0 and sp.simplify(rates[2] - z[3]) == 0
    into_z2 = sp.simplify(sp.diff(rates[1], tau))
    expected = J_hat / (m_hat * g) * (I_hat / I_w - J_hat / J_p)
    assert sp.simplify(into_z2 - expected) == 0
    assert into_z2.subs({J_hat: J_p, I_hat: I_w}) == 0


@pytest.mark.parametrize("state", [(0.3, 0.0, 0.0, 0.0), (-1.2, 2.5, 40.0, -300.0)])
def test_the_compiled_map_is_the_symbolic_one(state):
    model = (KIT_PENDULUM_INERTIA, KIT_WHEEL_INERTIA, KIT_MASS_MOMENT, 9.81)
    values = dict(zip(STATE, state, strict=True)) | dict(
        zip((J_p, I_w, mbar, g), model, strict=True)
    )
    expected = [float(z.subs(values)) for z in chain(J_p, I_w, mbar)]
    np.testing.assert_allclose(to_normal_form(*state, model), expected, rtol=1e-13)
    assert input_gain(state[0]) == pytest.approx(-math.cos(state[0]))


def test_outside_the_upright_half_plane_the_map_is_not_used():
    model = (KIT_PENDULUM_INERTIA, KIT_WHEEL_INERTIA, KIT_MASS_MOMENT, 9.81)
    assert all(math.isnan(z) for z in to_normal_form(math.pi / 2 + 1e-9, 0.0, 0.0, 0.0, model))
    assert all(math.isnan(z) for z in to_normal_form(3.0, 0.0, 0.0, 0.0, model))
