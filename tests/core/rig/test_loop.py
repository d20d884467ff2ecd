"""Facts about turning a request's rig into the compiled loop's arrays."""

from __future__ import annotations

import math

import numpy as np

from cartpole_ftc.results import resolve
from cartpole_ftc.rig import actuator, sensors
from cartpole_ftc.rig.loop import loop_rig


def test_no_rig_is_the_ideal_bench():
    rig = loop_rig(None, 0.001, 1000)
    assert np.all(np.isinf(rig.limits)) and rig.actuator == actuator.IDEAL
    assert not rig.sensing and rig.velocity == sensors.EXACT
    assert rig.delay_line.shape == (1,)


def test_every_part_of_a_rig_reaches_the_loop():
    request = resolve(
        {
            "control_period": 0.002,
            "duration": 1.0,
            "rig": {
                "track": {"half_length": 0.35},
                "angle_limit": 0.3,
                "actuator": {
                    "kind": "dc_motor",
                    "voltage_limit": 10,
                    "force_per_volt": 1.72,
                    "back_emf": 7.7,
                },
                "sensors": {
                    "cart_resolution": 2e-5,
                    "noise": {"theta": 1e-3},
                    "seed": 9,
                    "velocity": {"kind": "filtered_difference", "cutoff": 10, "damping": 0.9},
                },
                "delay": 2,
            },
        }
    )
    rig = loop_rig(request.rig, request.control_period, request.control_steps)
    assert rig.limits.tolist() == [0.35, 0.3]
    assert rig.actuator == actuator.DC_MOTOR and rig.actuator_params.tolist() == [10, 1.72, 7.7]
    assert rig.sensing and rig.resolution.tolist() == [2e-5, 0.0]
    assert rig.noise.shape == (501, 2) and np.all(rig.noise[:, 0] == 0.0)
    assert np.array_equal(rig.noise, sensors.noise_table(9, 0.0, 1e-3, 500))
    assert rig.velocity == sensors.FILTERED_DIFFERENCE
    assert np.array_equal(rig.filter, sensors.difference_filter(10, 0.9, 0.002))
    assert rig.delay_line.shape == (3,)


def test_a_force_limit_without_a_track_or_watchdog():
    request = resolve({"rig": {"actuator": {"kind": "force", "limit": 30}}})
    rig = loop_rig(request.rig, request.control_period, request.control_steps)
    assert rig.actuator == actuator.FORCE and rig.actuator_params[0] == 30
    assert rig.limits.tolist() == [math.inf, math.inf] and not rig.sensing
