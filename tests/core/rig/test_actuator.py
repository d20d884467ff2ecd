"""Facts about the actuator: a force limit, or a DC motor driven through its amplifier."""

from __future__ import annotations

import numpy as np
import pytest

from cartpole_ftc.rig.actuator import DC_MOTOR, FORCE, IDEAL, NO_PARAMS, command, drive

MOTOR = np.array([10.0, 1.72, 7.7])  # V, N/V, N·s/m: the IP02's


def test_the_ideal_actuator_passes_any_force():
    assert command(1e5, 3.0, IDEAL, NO_PARAMS) == (1e5, False)
    assert drive(1e5, IDEAL, NO_PARAMS) == (1e5, 0.0)


def test_a_force_actuator_clips_at_its_limit_and_says_so():
    limit = np.array([17.0, 0.0, 0.0])
    assert command(5.0, 0.0, FORCE, limit) == (5.0, False)
    assert command(-40.0, 0.0, FORCE, limit) == (-17.0, True)
    assert command(17.0, 0.0, FORCE, limit) == (17.0, True)  # at the limit
    assert drive(-17.0, FORCE, limit) == (-17.0, 0.0)


def test_the_amplifier_cancels_the_back_emf_it_measures():
    # With the measured velocity equal to the true one, the cart gets the force asked for.
    volts, clipped = command(3.0, 0.2, DC_MOTOR, MOTOR)
    assert not clipped and volts == pytest.approx((3.0 + 7.7 * 0.2) / 1.72)
    force, damping = drive(volts, DC_MOTOR, MOTOR)
    assert force - damping * 0.2 == pytest.approx(3.0)


def test_the_motor_clips_the_voltage_and_its_force_falls_with_speed():
    volts, clipped = command(100.0, 0.0, DC_MOTOR, MOTOR)
    assert clipped and volts == 10.0
    force, damping = drive(volts, DC_MOTOR, MOTOR)
    assert force == pytest.approx(17.2)  # at stall
    assert force - damping * 1.0 == pytest.approx(17.2 - 7.7)  # moving at 1 m/s
