"""Facts about the disturbance forces on the cart."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc.disturbances import KINDS, disturbance_force, noise_samples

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
