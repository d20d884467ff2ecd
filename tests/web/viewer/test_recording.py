"""Facts about a recording: the core's run plus the disturbance it added."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.recording import Recording, disturbance_column


def test_the_disturbance_acts_only_inside_its_window():
    request = resolve({"preset": "scenario-2"})
    recording = Recording.of(request)
    t, d = recording.t, recording.disturbance
    inside = (t >= 20.0) & (t < 35.0)
    assert np.allclose(d[inside], np.sin(2 * t[inside]))
    assert np.all(d[~inside] == 0.0)


def test_noise_is_the_simulators_draw_held_per_control_period():
    request = resolve(
        {"disturbance": {"kind": "noise", "amplitude": 2.0, "seed": 7}, "duration": 1.0}
    )
    d = disturbance_column(request, np.array([0.0, 0.5]))
    expected = 2.0 * np.random.default_rng(7).standard_normal(request.control_steps)
    assert d[0] == expected[0] and d[1] == expected[500]


def test_a_pose_is_interpolated_between_samples_and_forces_are_held():
    recording = Recording.of(resolve({"preset": "scenario-1"}))
    x = recording.column("x")
    pose = recording.pose(0.015)
    assert pose.x == pytest.approx((x[1] + x[2]) / 2)
    assert pose.u == recording.column("u")[1]
    assert recording.pose(0.0).theta == pytest.approx(math.pi / 3)


def test_a_diverged_run_ends_early():
    recording = Recording.of(resolve({"preset": "paper-gains"}))
    assert recording.end < 0.1 and recording.run.status == "diverged"
    assert recording.rows_until(1e9) == len(recording.t)
    assert recording.rows_until(-1.0) == 1
