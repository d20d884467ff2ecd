"""The stream's simulated clock, against a fake wall clock."""

from __future__ import annotations

import pytest

from cartpole_ftc.service.clock import SimClock


class Wall:
    """A wall clock that moves only when told to."""

    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def wall() -> Wall:
    """A fake wall clock."""
    return Wall()


def test_it_advances_at_speed_times_wall_time(wall: Wall) -> None:
    clock = SimClock(speed=2.5, wall=wall)
    wall.t += 4.0
    assert clock.now() == pytest.approx(10.0)


def test_a_speed_change_keeps_the_time_already_run(wall: Wall) -> None:
    clock = SimClock(speed=1.0, wall=wall)
    wall.t += 3.0
    clock.set_speed(10.0)
    wall.t += 0.5
    assert clock.now() == pytest.approx(8.0)


def test_it_stands_still_while_paused(wall: Wall) -> None:
    clock = SimClock(speed=1.0, wall=wall)
    wall.t += 1.0
    clock.pause()
    wall.t += 50.0
    assert clock.now() == pytest.approx(1.0)
    clock.resume()
    wall.t += 2.0
    assert clock.now() == pytest.approx(3.0)


def test_a_speed_change_while_paused_applies_after_resume(wall: Wall) -> None:
    clock = SimClock(speed=1.0, wall=wall)
    clock.pause()
    clock.set_speed(4.0)
    wall.t += 9.0
    assert clock.now() == 0.0
    clock.resume()
    wall.t += 1.0
    assert clock.now() == pytest.approx(4.0)


def test_at_speed_zero_it_moves_only_when_told(wall: Wall) -> None:
    clock = SimClock(speed=0.0, wall=wall)
    wall.t += 10.0
    assert clock.now() == 0.0
    clock.reach(7.5)
    assert clock.now() == 7.5


def test_reach_never_goes_back(wall: Wall) -> None:
    clock = SimClock(speed=1.0, wall=wall)
    wall.t += 5.0
    clock.reach(2.0)
    assert clock.now() == pytest.approx(5.0)


def test_restart_goes_back_to_zero_keeping_speed_and_pause(wall: Wall) -> None:
    clock = SimClock(speed=3.0, wall=wall)
    wall.t += 5.0
    clock.restart()
    wall.t += 1.0
    assert clock.now() == pytest.approx(3.0)
    clock.pause()
    clock.restart()
    assert (clock.now(), clock.paused) == (0.0, True)
