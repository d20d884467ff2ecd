"""Facts about the 3D scene's geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.recording import Recording
from cartpole_ftc.viewer.scene import (
    BOB_RADIUS,
    BODY,
    DESKTOP_CAMERA,
    LONGEST_ARROW,
    PHONE_CAMERA,
    PIVOT,
    POLE_RADIUS,
    RAIL_HEIGHT,
    STOP,
    camera_pose,
    floor_height,
    follow,
    mark_positions,
    newtons_per_metre,
    pivot_position,
    pole_wxyz,
    push_arrow,
    rail_half_length,
    stop_centre,
    stop_hit,
)


def rotate_up(wxyz):
    """The pole's direction: +z rotated by the quaternion."""
    w, x, y, z = wxyz
    return np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])


@pytest.mark.parametrize("theta", [0.0, math.pi / 3, -1.2, math.pi])
def test_the_pole_points_to_x_plus_l_sin_theta_and_height_l_cos_theta(theta):
    assert rotate_up(pole_wxyz(theta)) == pytest.approx([math.sin(theta), 0, math.cos(theta)])


def test_the_view_stays_put_while_the_cart_is_near_and_follows_it_beyond():
    assert follow(0.0, 0.6, dead_zone=1.0) == 0.0
    assert follow(0.0, 3.5, dead_zone=1.0) == 2.5
    assert follow(2.5, -4.0, dead_zone=1.0) == -3.0


def test_the_rail_reaches_past_the_cart_and_its_marks_are_symmetric():
    assert rail_half_length(0.2) == 3.0
    assert rail_half_length(8.02) == 10.0
    marks = mark_positions(10.0)
    assert 0.0 in marks and np.array_equal(marks, -marks[::-1])
    assert np.all(np.diff(marks) == 1.0)
    for half_length in (3.0, 37.0, 100.0, 1000.0, 1e6):
        assert len(mark_positions(half_length)) <= 41
    assert rail_half_length(1e6) == 1000.0  # a diverging cart may leave the rail


def test_arrow_scales_are_round_and_keep_the_largest_force_within_a_metre():
    assert newtons_per_metre(129.7) == 200.0
    assert newtons_per_metre(51433.6) == 100000.0
    assert newtons_per_metre(1.0) == 1.0
    assert newtons_per_metre(0.0) == 1.0
    for peak in (0.3, 7.0, 129.7, 5e4):
        assert peak / newtons_per_metre(peak) <= LONGEST_ARROW


def test_a_push_arrow_has_length_proportional_to_the_force_and_touches_the_cart():
    forward = push_arrow(100.0, 200.0, 0.0, 0.2)
    assert forward[0, 1, 0] == pytest.approx(-BODY[0] / 2)  # head on the rear face
    assert forward[0, 1, 0] - forward[0, 0, 0] == pytest.approx(0.5)  # points towards +x
    backward = push_arrow(-50.0, 200.0, 0.0, 0.2)
    assert backward[0, 1, 0] == pytest.approx(BODY[0] / 2)
    assert backward[0, 0, 0] - backward[0, 1, 0] == pytest.approx(0.25)
    assert push_arrow(0.5, 200.0, 0.0, 0.2) is None


def test_phones_get_a_camera_that_keeps_the_cart_above_viser_s_control_sheet():
    # Widths are CSS pixels: a 390 px phone at device-pixel ratio 3 is still a phone.
    assert camera_pose(1280) == DESKTOP_CAMERA
    assert camera_pose(390) == PHONE_CAMERA
    assert camera_pose(0) == DESKTOP_CAMERA  # size not yet known


def test_end_stops_meet_the_cart_body_at_the_track_limit():
    for side in (-1, 1):
        x, _, z = stop_centre(side, 0.35)
        assert side * (abs(x) - STOP[0] / 2) == pytest.approx(side * (0.35 + BODY[0] / 2))
        assert z - STOP[2] / 2 == pytest.approx(RAIL_HEIGHT)  # on the rail


def test_the_stop_hit_is_the_side_the_cart_left_the_track_on():
    left = Recording.of(resolve({"preset": "ip02", "initial_state": {"x": -0.3, "theta": -0.15}}))
    right = Recording.of(resolve({"preset": "ip02", "initial_state": {"x": 0.3, "theta": 0.15}}))
    assert left.run.status == right.run.status == "tripped"
    assert (stop_hit(left), stop_hit(right)) == (-1, 1)
    settled = Recording.of(resolve({"preset": "ip02", "duration": 2.0}))
    assert settled.run.status != "tripped" and stop_hit(settled) == 0
    watchdog = Recording.of(
        resolve({"preset": "ip02", "initial_state": {"theta": 0.3, "theta_dot": 3.0}})
    )
    assert watchdog.run.status == "tripped" and "angle_limit" in watchdog.run.reason
    assert stop_hit(watchdog) == 0  # the pole's watchdog, not an end stop


@pytest.mark.parametrize("length", [0.3302, 0.5, 1.0])
def test_a_swing_up_s_pole_hangs_clear_of_the_cart_the_rail_the_stops_and_the_floor(length):
    hinge = np.array(pivot_position(True))
    # The pole swings in the plane y = hinge[1], in front of the cart (the camera is at −y):
    # the back of its rod and bob is before the body's front face, the wheels, rail and stops.
    back = hinge[1] + max(POLE_RADIUS, BOB_RADIUS)
    assert back < -BODY[1] / 2 and back < -STOP[1] / 2 and back < -0.03
    for theta in np.linspace(-math.pi, math.pi, 73):
        bob = hinge + length * rotate_up(pole_wxyz(theta))
        assert bob[2] - BOB_RADIUS > floor_height(length, True)  # above the floor
    assert floor_height(length, True) <= 0.0


def test_other_runs_keep_the_pole_on_top_of_the_cart_and_the_floor_under_the_rail():
    assert pivot_position(False) == (0.0, 0.0, PIVOT)
    assert floor_height(1.0, False) == 0.0
    assert floor_height(0.1, True) == 0.0  # a pole shorter than the hinge is high: no drop
