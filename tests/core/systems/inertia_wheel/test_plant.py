"""Facts about the inertia-wheel pendulum's physics."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cartpole_ftc import simulate
from cartpole_ftc.systems.inertia_wheel.plant import accelerations, energy, wheel_momentum
from cartpole_ftc.systems.inertia_wheel.schema import (
    KIT_MASS_MOMENT,
    KIT_PENDULUM_INERTIA,
    KIT_WHEEL_INERTIA,
)

KIT = (KIT_PENDULUM_INERTIA, KIT_WHEEL_INERTIA, KIT_MASS_MOMENT, 9.81)


def free_run(theta0: float = 2.0, phi_dot0: float = 50.0, duration: float = 5.0):
    request = {
        "system": "inertia_wheel",
        "controller": {"kind": "none"},
        "initial_state": {"theta": theta0, "theta_dot": -1.0, "phi": 0.5, "phi_dot": phi_dot0},
        "duration": duration,
        "output_period": 0.001,
    }
    result = simulate(request)
    names = ("theta", "theta_dot", "phi", "phi_dot")
    columns = [np.array(getattr(result.trajectory, name)) for name in names]
    return result, np.array(result.trajectory.t), np.stack(columns, axis=-1)


def test_the_accelerations_satisfy_spongs_two_equations():
    J_p, I_w, mbar, g = KIT
    d11 = J_p + I_w
    for theta, torque in [(0.3, 0.0), (-1.1, 0.05), (2.5, -0.2)]:
        theta_ddot, phi_ddot = accelerations(theta, torque, J_p, I_w, mbar, g)
        assert d11 * theta_ddot + I_w * phi_ddot - mbar * g * np.sin(theta) == pytest.approx(
            0.0, abs=1e-12
        )
        assert I_w * theta_ddot + I_w * phi_ddot == pytest.approx(torque, abs=1e-12)


def test_without_torque_the_wheels_absolute_momentum_is_constant():
    _, _, states = free_run()
    momentum = wheel_momentum(states, KIT_WHEEL_INERTIA)
    assert np.ptp(momentum) < 1e-12 * np.abs(momentum).max() * 1e3


def test_without_torque_the_energy_is_conserved_to_the_integrators_accuracy():
    _, _, states = free_run()
    e = energy(states, *KIT)
    swing = np.ptp(KIT[2] * KIT[3] * np.cos(states[:, 0]))  # the potential energy it trades
    assert swing > 0.5 * KIT[2] * KIT[3]  # the pendulum really swings, through large angles
    assert np.ptp(e) < 1e-9 * swing


def test_an_independent_integrator_agrees_with_the_loop_on_an_uncontrolled_run():
    _, t, states = free_run()
    J_p, _, mbar, g = KIT

    def rates(_, s):
        theta_ddot = mbar * g * np.sin(s[0]) / J_p
        return [s[1], theta_ddot, s[3], -theta_ddot]

    reference = solve_ivp(rates, (0, t[-1]), states[0], "DOP853", t, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(states, reference.y.T, rtol=0, atol=1e-6)


def test_a_torque_spins_the_wheel_one_way_and_the_pendulum_the_other():
    theta_ddot, phi_ddot = accelerations(0.0, 0.01, *KIT)
    assert theta_ddot < 0 < phi_ddot
