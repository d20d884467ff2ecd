"""Facts about the cart–pole equations (8.71)–(8.72)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.plant import accelerations, energy, pole_input_gain

M, m, l, g = 2.0, 1.0, 0.5, 9.81


def lagrangian_accelerations(theta: float, theta_dot: float, u: float) -> np.ndarray:
    """ẍ, θ̈ from the Lagrangian L = ½(M+m)ẋ² + m l ẋ θ̇ cosθ + ½ m l² θ̇² − m g l cosθ."""
    mass = np.array([[M + m, m * l * math.cos(theta)], [math.cos(theta), l]])
    rhs = np.array([u + m * l * theta_dot**2 * math.sin(theta), g * math.sin(theta)])
    return np.linalg.solve(mass, rhs)


@pytest.mark.parametrize(
    ("theta", "theta_dot", "u"),
    [(0.0, 0.0, 0.0), (0.3, -1.2, 5.0), (2.5, 3.0, -40.0), (-1.4, 0.2, 100.0), (math.pi, 1.0, 1.0)],
)
def test_accelerations_match_an_independent_lagrangian_derivation(theta, theta_dot, u):
    ours = accelerations(theta, theta_dot, u, M, m, l, g)
    np.testing.assert_allclose(ours, lagrangian_accelerations(theta, theta_dot, u), atol=1e-12)


def test_upright_and_hanging_are_equilibria():
    assert accelerations(0.0, 0.0, 0.0, M, m, l, g) == (0.0, 0.0)
    np.testing.assert_allclose(accelerations(math.pi, 0.0, 0.0, M, m, l, g), 0.0, atol=1e-14)


def test_pushing_the_cart_tips_the_upright_pole_backwards():
    x_ddot, theta_ddot = accelerations(0.0, 0.0, 1.0, M, m, l, g)
    assert x_ddot == pytest.approx(1 / M)
    assert theta_ddot == pytest.approx(pole_input_gain(0.0, M, m, l)) == pytest.approx(-1 / (M * l))


def test_input_gain_is_negative_on_the_normal_form_domain():
    thetas = np.linspace(-1.5, 1.5, 61)
    assert all(pole_input_gain(theta, M, m, l) < 0 for theta in thetas)


def test_free_motion_conserves_energy_to_1e_8_over_10_s():
    result = simulate(
        {
            "controller": {"kind": "none"},
            "initial_state": {"x": 0.0, "x_dot": 0.3, "theta": 2.5, "theta_dot": 10.0},
            "duration": 10.0,
        }
    )
    tr = result.trajectory
    states = np.column_stack([tr.x, tr.x_dot, tr.theta, tr.theta_dot])
    e = energy(states, M, m, l, g)
    assert result.status == "completed"
    assert np.max(np.abs(e - e[0])) / abs(e[0]) < 1e-8
    assert max(tr.theta) > 2 * math.pi  # it went over the top, far outside the domain of (8.73)
