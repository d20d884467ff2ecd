"""Facts about the rail's end stops and the pole's watchdog."""

from __future__ import annotations

import math

import numpy as np

from cartpole_ftc.rig.track import ANGLE_LIMIT, CLEAR, NO_LIMITS, TRACK_END, trip_reason, tripped

LIMITS = np.array([0.35, math.radians(20)])


def test_inside_both_limits_is_clear_and_either_side_of_the_track_trips():
    assert tripped(0.0, 0.0, LIMITS) == CLEAR
    assert tripped(0.35, -0.349, LIMITS) == CLEAR  # at the limit is still on the rail
    assert tripped(0.3501, 0.0, LIMITS) == tripped(-0.3501, 0.0, LIMITS) == TRACK_END


def test_the_watchdog_trips_on_either_side_and_the_track_is_named_first():
    assert tripped(0.0, 0.35, LIMITS) == tripped(0.0, -0.35, LIMITS) == ANGLE_LIMIT
    assert tripped(1.0, 1.0, LIMITS) == TRACK_END


def test_no_limits_never_trip():
    assert tripped(1e5, 1e3, NO_LIMITS) == CLEAR


def test_the_reason_names_the_limit_the_position_and_the_time():
    text = trip_reason(TRACK_END, LIMITS, -0.3512, 0.01, 1.75)
    assert text == (
        "the cart reached the end of the track (half_length 0.35 m), |x| = 0.3512 m, at t = 1.75 s"
    )
    text = trip_reason(ANGLE_LIMIT, LIMITS, 0.0, 0.3499, 2.5)
    assert "angle_limit (0.3491 rad)" in text and "|θ| = 0.3499 rad" in text and "t = 2.5 s" in text
