"""Facts about the playback clock."""

from __future__ import annotations

import pytest

from cartpole_ftc.viewer.clock import SHORT_RUN_WALL, SPEEDS, Clock, playback_speed


def test_speeds_span_a_quarter_to_eight_times():
    assert SPEEDS[0] == 0.25 and SPEEDS[-1] == 8.0 and 1.0 in SPEEDS


def test_advance_moves_by_speed_times_wall_time():
    clock = Clock(speed=4.0)
    clock.start(40.0)
    assert clock.advance(0.5) is False
    assert clock.t == pytest.approx(2.0)


def test_reaching_the_end_stops_once_and_reports_it():
    clock = Clock(speed=8.0)
    clock.start(1.0)
    assert clock.advance(1.0) is True
    assert clock.t == 1.0 and clock.finished and not clock.playing
    assert clock.advance(1.0) is False


def test_pause_holds_time_and_resume_continues():
    clock = Clock()
    clock.start(10.0)
    clock.advance(1.0)
    clock.toggle_pause()
    clock.advance(5.0)
    assert clock.t == pytest.approx(1.0) and not clock.playing
    clock.toggle_pause()
    clock.advance(1.0)
    assert clock.t == pytest.approx(2.0)


def test_a_finished_run_does_not_resume():
    clock = Clock()
    clock.start(1.0)
    clock.advance(2.0)
    clock.toggle_pause()
    assert not clock.playing


def test_seek_clamps_to_the_run_and_stop_returns_to_zero():
    clock = Clock()
    clock.start(5.0)
    clock.seek(-1.0)
    assert clock.t == 0.0
    clock.seek(9.0)
    assert clock.t == 5.0 and clock.finished
    clock.stop()
    assert clock.t == 0.0 and not clock.playing


def test_runs_shorter_than_a_second_play_in_slow_motion():
    assert playback_speed(1.0, 0.031) == 0.031 / SHORT_RUN_WALL
    assert playback_speed(0.25, 40.0) == 0.25
    assert playback_speed(8.0, 0.5) == 0.5 / SHORT_RUN_WALL
    assert playback_speed(0.001, 0.5) == 0.001  # a slower choice stays


def test_loading_a_run_lets_the_slider_span_it_before_it_plays():
    clock = Clock()
    clock.load(15.0)
    assert not clock.playing and clock.t == 0.0
    clock.seek(7.5)  # before the first Run, t moves instead of snapping back to 0
    assert clock.t == 7.5
