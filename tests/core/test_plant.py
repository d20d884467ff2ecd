"""Facts about the cart–pole equations (8.71)–(8.72)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.plant import (
    COULOMB_VELOCITY,
    accelerations,
    damping_time,
    energy,
    pole_input_gain,
)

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


# --- a pole with its own inertia, and friction ----------------------------------------------

J, b, F_c, c = 0.02, 1.5, 0.8, 0.03


def rigid_pole_accelerations(x_dot, theta, theta_dot, u, J=J, b=b, F_c=F_c, c=c) -> np.ndarray:
    """ẍ, θ̈ from the Lagrangian with J and the friction's generalised forces, as a linear
    system in the accelerations (the mass matrix of T = ½(M+m)ẋ² + m l ẋθ̇cosθ + ½(ml²+J)θ̇²)."""
    mass = np.array([[M + m, m * l * math.cos(theta)], [m * l * math.cos(theta), m * l**2 + J]])
    cart = u - b * x_dot - F_c * math.tanh(x_dot / COULOMB_VELOCITY)
    rhs = np.array(
        [
            cart + m * l * theta_dot**2 * math.sin(theta),
            m * g * l * math.sin(theta) - c * theta_dot,
        ]
    )
    return np.linalg.solve(mass, rhs)


@pytest.mark.parametrize(
    ("x_dot", "theta", "theta_dot", "u"),
    [(0.0, 0.0, 0.0, 0.0), (0.4, 0.3, -1.2, 5.0), (-2.0, 2.5, 3.0, -40.0), (0.003, -1.4, 0.2, 9.0)],
)
def test_the_rigid_pole_with_friction_matches_an_independent_lagrangian(x_dot, theta, theta_dot, u):
    ours = accelerations(theta, theta_dot, u, M, m, l, g, x_dot, J, b, F_c, c)
    expected = rigid_pole_accelerations(x_dot, theta, theta_dot, u)
    np.testing.assert_allclose(ours, expected, rtol=1e-12, atol=1e-12)


def test_zero_inertia_and_friction_give_the_chapters_numbers_exactly():
    for theta, theta_dot, u in [(0.3, -1.2, 5.0), (2.5, 3.0, -40.0), (-1.4, 0.2, 100.0)]:
        chapter = accelerations(theta, theta_dot, u, M, m, l, g)
        assert accelerations(theta, theta_dot, u, M, m, l, g, 0.7, 0.0, 0.0, 0.0, 0.0) == chapter


def test_the_coulomb_friction_is_smoothed_over_the_stated_velocity():
    # At rest it exerts nothing; well past v_s it is the full F_c against the motion.
    at_rest = accelerations(0.0, 0.0, 0.0, M, m, l, g, 0.0, 0.0, 0.0, F_c, 0.0)
    assert at_rest == (0.0, 0.0)
    sliding = accelerations(0.0, 0.0, 0.0, M, m, l, g, 100 * COULOMB_VELOCITY, 0.0, 0.0, F_c, 0.0)
    assert sliding[0] == pytest.approx(-F_c / M, rel=1e-12)
    assert damping_time(M, F_c / COULOMB_VELOCITY) == pytest.approx(M * COULOMB_VELOCITY / F_c)
    assert damping_time(M, 0.0) == math.inf


def free_run(plant: dict, state: dict, duration: float = 10.0, **request):
    result = simulate(
        {
            "plant": {"cart_mass": M, "pole_mass": m, "pole_length": l, **plant},
            "controller": {"kind": "none"},
            "initial_state": state,
            "duration": duration,
            "output_period": 0.001,
            **request,
        }
    )
    tr = result.trajectory
    return result, np.column_stack([tr.x, tr.x_dot, tr.theta, tr.theta_dot])


SWINGING = {"x": 0.0, "x_dot": 0.3, "theta": 2.5, "theta_dot": 6.0}


def test_a_pole_with_inertia_conserves_energy_without_friction():
    result, states = free_run({"pole_inertia": J}, SWINGING)
    e = energy(states, M, m, l, g, J)
    assert result.status == "completed"
    assert np.max(np.abs(e - e[0])) / abs(e[0]) < 1e-8
    # and the inertia matters: the point-mass energy of the same motion is not conserved
    point = energy(states, M, m, l, g)
    assert np.max(np.abs(point - point[0])) / abs(point[0]) > 1e-3


def test_pivot_friction_never_raises_the_energy():
    _, states = free_run({"pole_inertia": J, "pivot_friction": c}, SWINGING)
    e = energy(states, M, m, l, g, J)
    assert np.all(np.diff(e) <= 1e-12 * abs(e[0]))
    assert e[-1] < e[0] - 0.5  # and it really takes energy out


def test_cart_friction_leaves_momentum_plus_b_x_constant():
    # Only the friction −bẋ acts horizontally: d/dt[(M+m)ẋ + m l θ̇ cosθ] = −bẋ, so
    # (M+m)ẋ + m l θ̇ cosθ + b·x is a constant of the motion, whatever the pole does.
    _, s = free_run({"pole_inertia": J, "cart_friction": b}, SWINGING)
    invariant = (M + m) * s[:, 1] + m * l * s[:, 3] * np.cos(s[:, 2]) + b * s[:, 0]
    np.testing.assert_allclose(invariant, invariant[0], rtol=0, atol=1e-9)
    assert np.ptp(s[:, 1]) > 0.1  # while the cart itself does move about
