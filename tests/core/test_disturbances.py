"""Facts about the disturbance forces on the cart."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc.disturbances import (
    KINDS,
    disturbance_force,
    forces_at,
    held_kick_force,
    kick_table,
    loop_inputs,
    noise_samples,
)
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import Kick

WINDOW = np.array([2.0, 3.0, 0.5, 1.0, 4.0])  # amplitude, frequency, phase, t_start, t_end
NO_NOISE = np.zeros(1)


def test_sine_inside_its_window_only():
    sine = KINDS["sine"]
    assert disturbance_force(0.99, 0, sine, WINDOW, NO_NOISE) == 0.0
    assert disturbance_force(2.0, 0, sine, WINDOW, NO_NOISE) == pytest.approx(
        2.0 * math.sin(3.0 * 2.0 + 0.5)
    )
    assert disturbance_force(4.0, 0, sine, WINDOW, NO_NOISE) == 0.0  # the window is half-open


def test_step_is_constant_in_its_window():
    step = KINDS["step"]
    assert [disturbance_force(t, 0, step, WINDOW, NO_NOISE) for t in (0.5, 1.0, 3.9, 4.1)] == [
        0.0,
        2.0,
        2.0,
        0.0,
    ]


def test_noise_is_held_per_period_and_reproducible():
    samples = noise_samples(seed=3, amplitude=2.0, steps=10_000)
    assert np.array_equal(samples, noise_samples(seed=3, amplitude=2.0, steps=10_000))
    assert samples.std() == pytest.approx(2.0, rel=0.05)
    noise = KINDS["noise"]
    assert disturbance_force(1.5, 7, noise, WINDOW, samples) == samples[7]


def test_none_is_zero():
    assert disturbance_force(2.0, 0, KINDS["none"], WINDOW, NO_NOISE) == 0.0


def test_loop_inputs_and_forces_at_give_the_scenario_2_force():
    request = resolve({"preset": "scenario-2"})
    times = np.array([19.99, 20.0, 25.0, 34.99, 35.0])
    expected = [0.0, math.sin(40.0), math.sin(50.0), math.sin(69.98), 0.0]
    np.testing.assert_allclose(forces_at(times, 0.001, *loop_inputs(request)), expected)


def test_an_open_window_lasts_for_ever():
    params = loop_inputs(resolve({"disturbance": {"kind": "step"}})).params
    assert params[4] == math.inf


# --- kicks ----------------------------------------------------------------------------------

KICKS = kick_table(
    [Kick(time=1.0, force=20.0, duration=0.5), Kick(time=1.25, force=-5.0, duration=1.0)]
)


def test_a_kick_is_held_at_its_mean_over_each_period_and_overlapping_kicks_add():
    period = 0.1
    held = [held_kick_force(t, period, KICKS) for t in (0.9, 1.0, 1.2, 1.3, 1.5, 2.2, 2.25)]
    # [1.2, 1.3) holds 20 N throughout and −5 N for its second half; [2.2, 2.3) −5 N for half.
    np.testing.assert_allclose(held, [0.0, 20.0, 17.5, 15.0, -5.0, -2.5, 0.0], atol=1e-12)


def test_a_held_kick_delivers_its_impulse_wherever_it_starts():
    table = kick_table([Kick(time=0.10037, force=20.0, duration=0.1)])
    period = 0.001
    starts = np.arange(0, 1000) * period
    impulse = sum(held_kick_force(t, period, table) * period for t in starts)
    assert impulse == pytest.approx(2.0, rel=1e-12)


def test_loop_inputs_carry_the_requests_kicks():
    request = resolve(
        {
            "kicks": [{"time": 2.0, "force": -20.0, "duration": 0.1}],
            "disturbance": {"kind": "step", "amplitude": 1.0, "t_start": 2.05},
        }
    )
    inputs = loop_inputs(request)
    np.testing.assert_array_equal(inputs.kicks, [[2.0, 2.1, -20.0]])
    times = np.array([1.99, 2.0, 2.05, 2.1])
    np.testing.assert_allclose(forces_at(times, 0.001, *inputs), [0.0, -20.0, -19.0, 1.0])
