"""Facts about the disturbance forces on the cart."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc.disturbances import (
    KINDS,
    disturbance_force,
    forces_at,
    loop_inputs,
    noise_samples,
)
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import Disturbance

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
    kind, params, noise = loop_inputs(request.disturbance, request.control_steps)
    times = np.array([19.99, 20.0, 25.0, 34.99, 35.0])
    expected = [0.0, math.sin(40.0), math.sin(50.0), math.sin(69.98), 0.0]
    np.testing.assert_allclose(forces_at(times, 0.001, kind, params, noise), expected)


def test_an_open_window_lasts_for_ever():
    _, params, _ = loop_inputs(Disturbance(kind="step"), 10)
    assert params[4] == math.inf
