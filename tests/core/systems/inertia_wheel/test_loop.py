"""Facts about the inertia-wheel pendulum's closed loop: its columns, its rig, its inputs."""

from __future__ import annotations

import math

import pytest

from cartpole_ftc import simulate

# The contract of the issue, as it reads.
COLUMNS = "t, theta, theta_dot, phi, phi_dot, z1, z2, z3, z4, u, g_hat, u_min, u_max".split(", ")  # noqa: SIM905


def test_a_wheel_run_has_the_wheels_columns_and_z_of_its_own_normal_form():
    result = simulate({"preset": "wheel-catch", "duration": 1.0})
    trajectory = result.model_dump()["trajectory"]
    assert list(trajectory) == COLUMNS
    assert trajectory["z3"][0] == pytest.approx(
        result.request.plant.pendulum_inertia * 0.29552020666, rel=1e-9
    )  # J_p sin 0.3


def test_the_wheel_speed_limit_trips_the_run_and_says_why():
    result = simulate({"preset": "wheel-catch", "rig": {"wheel_speed_limit": 100.0}})
    assert result.status == "tripped"
    assert "wheel_speed_limit (100 rad/s)" in result.reason


def test_the_torque_limit_bounds_the_torque():
    result = simulate({"preset": "wheel-catch", "rig": {"torque_limit": 0.2}, "duration": 2})
    assert max(map(abs, result.trajectory.u)) == pytest.approx(0.2)
    assert result.metrics.saturation > 0


def test_the_disturbance_is_a_torque_on_the_motors_channel():
    body = {
        "system": "inertia_wheel",
        "controller": {"kind": "none"},
        "initial_state": {"theta": 0.0},
        "disturbance": {"kind": "step", "amplitude": 0.01},
        "duration": 0.1,
        "output_period": 0.1,
    }
    result = simulate(body)
    p, t, torque = result.request.plant, result.trajectory.t[-1], 0.01
    # linearised upright: J_p θ̈ = m̄ g θ − τ, so θ = −(τ/(m̄ g))(cosh ωt − 1), ω² = m̄ g/J_p
    pull = p.mass_moment * p.gravity
    omega = math.sqrt(pull / p.pendulum_inertia)
    theta_dot = -(torque / pull) * omega * math.sinh(omega * t)
    assert result.trajectory.theta[-1] == pytest.approx(
        -(torque / pull) * (math.cosh(omega * t) - 1.0), rel=1e-4
    )
    # and I_w(θ̈ + φ̈) = τ: the wheel's absolute speed grows as τ t/I_w
    absolute = result.trajectory.theta_dot[-1] + result.trajectory.phi_dot[-1]
    assert absolute == pytest.approx(torque * t / p.wheel_inertia, rel=1e-9)
    assert result.trajectory.theta_dot[-1] == pytest.approx(theta_dot, rel=1e-4)
