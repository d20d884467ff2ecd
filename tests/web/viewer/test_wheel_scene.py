"""Facts about the inertia wheel's 3D scene: where the wheel is, how it turns, what the
camera frames."""

from __future__ import annotations

import math

import numpy as np
import pytest
import viser

from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.recording import Pose, Recording
from cartpole_ftc.viewer.scene import camera_pose, pole_wxyz
from cartpole_ftc.viewer.wheel_scene import (
    ARM,
    PIVOT_HEIGHT,
    SPOKES,
    WHEEL_DEPTH,
    WHEEL_DESKTOP_CAMERA,
    WHEEL_PHONE_CAMERA,
    WHEEL_RADIUS,
    WheelScene,
    spoke_turn,
    tip,
)


def rotate_up(wxyz):
    """+z rotated by the quaternion."""
    w, x, y, z = wxyz
    return np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])


def pose(theta: float, phi: float = 0.0) -> Pose:
    return Pose(t=0.0, x=0.0, theta=theta, u=0.0, d=0.0, phi=phi)


def test_the_wheel_sits_at_the_pendulums_tip_leaning_as_theta_says():
    assert tip(pose(0.0)) == pytest.approx((0.0, WHEEL_DEPTH, PIVOT_HEIGHT + ARM))
    assert tip(pose(math.pi / 2)) == pytest.approx((ARM, WHEEL_DEPTH, PIVOT_HEIGHT))
    lean = 0.3
    direction = rotate_up(pole_wxyz(lean))
    x, _, z = tip(pose(lean))
    assert np.array([x, z - PIVOT_HEIGHT]) == pytest.approx(ARM * direction[[0, 2]])


def test_the_spokes_are_spread_evenly_over_half_a_turn():
    angles = [2 * math.atan2(spoke_turn(i)[2], spoke_turn(i)[0]) for i in range(SPOKES)]
    assert np.diff(angles) == pytest.approx([math.pi / SPOKES] * (SPOKES - 1))


def test_the_camera_frames_the_whole_pendulum_on_a_desktop_and_a_phone():
    assert camera_pose(1280, WHEEL_DESKTOP_CAMERA, WHEEL_PHONE_CAMERA) == WHEEL_DESKTOP_CAMERA
    assert camera_pose(390, WHEEL_DESKTOP_CAMERA, WHEEL_PHONE_CAMERA) == WHEEL_PHONE_CAMERA
    (px, py, _), (lx, ly, lz) = WHEEL_DESKTOP_CAMERA
    assert PIVOT_HEIGHT <= lz <= PIVOT_HEIGHT + ARM and px == lx == 0.0
    # the pendulum leant to ±π/2 with its wheel fits a 50° field of view
    half_width = ARM + WHEEL_RADIUS
    assert math.degrees(2 * math.atan(half_width / abs(py - ly))) < 50


def test_a_frame_turns_the_pendulum_by_theta_and_the_wheel_on_it_by_phi():
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        scene = WheelScene(server.scene)
        assert not scene.root.visible  # until the tab shows the wheel
        scene.load(Recording.of(resolve({"preset": "wheel-catch"})))
        assert scene.pendulum.wxyz == pytest.approx(pole_wxyz(0.3))
        scene.show(pose(0.1, phi=7.0))
        assert scene.pendulum.wxyz == pytest.approx(pole_wxyz(0.1))
        assert scene.wheel.wxyz == pytest.approx(pole_wxyz(7.0))
        scene.show_failure(pose(0.1), "tripped at t = 2 s")
        assert scene.failure_label.visible and scene.failure_label.text == "tripped at t = 2 s"
        scene.show_failure(None)
        assert not scene.failure_label.visible
    finally:
        server.stop()
