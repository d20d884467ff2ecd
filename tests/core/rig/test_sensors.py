"""Facts about the sensors: encoders that count, seeded noise, filtered-difference velocities."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from cartpole_ftc.rig.sensors import (
    EXACT,
    FILTERED_DIFFERENCE,
    NO_FILTER,
    counted,
    difference_filter,
    noise_table,
    sense,
)

TS = 0.002
RESOLUTION = np.array([22.75e-6, 2 * math.pi / 4096])


def test_an_encoder_reads_the_nearest_whole_count():
    r = RESOLUTION[0]
    assert counted(0.0, r) == 0.0
    assert counted(0.4 * r, r) == 0.0 and counted(0.6 * r, r) == r
    assert counted(-123.4 * r, r) == -123 * r
    assert counted(0.123456789, 0.0) == 0.123456789  # no encoder: the value itself


def test_noise_is_seeded_and_each_instant_is_the_same_however_long_the_run():
    short, long = noise_table(3, 1e-3, 2e-3, 10), noise_table(3, 1e-3, 2e-3, 1000)
    assert short.shape == (11, 2) and np.array_equal(short, long[:11])
    assert not np.array_equal(short, noise_table(4, 1e-3, 2e-3, 10))
    assert np.std(long[:, 1]) == pytest.approx(2e-3, rel=0.1)
    assert np.array_equal(noise_table(3, 0.0, 0.0, 1000), np.zeros((1, 2)))


def test_the_filter_is_the_bilinear_transform_of_the_filtered_derivative():
    b0, a1, a2 = difference_filter(10.0, 0.9, TS)
    w = 2 * math.pi * 10.0
    numerator, denominator = signal.bilinear([w * w, 0.0], [1.0, 2 * 0.9 * w, w * w], fs=1 / TS)
    np.testing.assert_allclose(numerator, [b0, 0.0, -b0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(denominator, [1.0, a1, a2], rtol=1e-12)
    # near its cutoff it is the continuous filter, to the transform's warping
    _, h = signal.freqz([b0, 0.0, -b0], [1.0, a1, a2], worN=[w * TS])
    continuous = w * w * 1j * w / ((1j * w) ** 2 + 2 * 0.9 * w * 1j * w + w * w)
    assert abs(h[0] / continuous - 1) < 0.01


def run_sensors(positions: np.ndarray, kind: int, coeffs: np.ndarray) -> np.ndarray:
    """(x_m, ẋ_m, θ_m, θ̇_m) at each step for states whose x and θ are ``positions``."""
    memory = np.zeros((2, 4))
    noise = np.zeros((1, 2))
    rows = [
        sense((p, 0.5, -p, -0.5), k, np.zeros(2), noise, kind, coeffs, memory)
        for k, p in enumerate(positions)
    ]
    return np.array(rows)


def test_a_filtered_difference_reads_a_ramps_slope_once_settled_and_starts_at_rest():
    coeffs = difference_filter(10.0, 0.9, TS)
    t = np.arange(500) * TS
    read = run_sensors(0.1 + 0.5 * t, FILTERED_DIFFERENCE, coeffs)
    assert read[0, 1] == 0.0  # it cannot know the initial velocity
    np.testing.assert_allclose(read[-100:, 1], 0.5, rtol=1e-9)
    np.testing.assert_allclose(read[-100:, 3], -0.5, rtol=1e-9)
    np.testing.assert_array_equal(read[:, 0], 0.1 + 0.5 * t)


def test_exact_velocities_are_the_true_ones():
    read = run_sensors(np.linspace(0, 1, 5), EXACT, NO_FILTER)
    np.testing.assert_array_equal(read[:, 1], 0.5)
    np.testing.assert_array_equal(read[:, 3], -0.5)
