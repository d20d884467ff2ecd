"""Facts about what the page reads of a swing-up's run: θ wrapped with breaks, its modes,
its catch and its loss."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc.controllers.swingup import BALANCING, SWINGING
from cartpole_ftc.controllers.swingup import wrapped as core_wrapped
from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer import swing_up
from tests.support.swing_ups import FIXED_TARGET_SWING

# A catch too weak to hold the pole, after the fixed-target swing: caught at 5.98 s, lost at
# 6.80 s, caught again at 7.69 s.
WEAK_CATCH = {
    "preset": "ip02-swing-up",
    "controller": {"swing": FIXED_TARGET_SWING, "catch": {"kind": "api", "beta": [1] * 4}},
}


@pytest.fixture(scope="module")
def swung():
    """The ip02-swing-up preset's run: caught once at t ≈ 9.71 s, settled at 13.38 s."""
    return run(resolve({"preset": "ip02-swing-up"}))


def test_the_drawn_angle_breaks_only_where_it_wraps_across_hanging():
    theta = np.array([3.0, 3.1, 3.2, 3.3, 3.2, 3.1, 1.0, 6.2, np.nan, 6.3])
    drawn = swing_up.wrapped_with_breaks(theta)
    # 3.1 → 3.2 crosses π (3.2 wraps to −3.08) and 3.2 → 3.1 crosses it back; 6.2 is near
    # upright one turn on (−0.08), no break; a missing value stays missing.
    assert np.flatnonzero(np.isnan(drawn)).tolist() == [2, 5, 8]
    assert drawn[3] == pytest.approx(3.3 - 2 * math.pi)
    assert drawn[7] == pytest.approx(6.2 - 2 * math.pi)
    assert drawn[9] == pytest.approx(6.3 - 2 * math.pi)


def test_a_swing_up_s_drawn_angle_never_jumps_by_more_than_pi_between_samples(swung):
    drawn = swing_up.wrapped_with_breaks(swing_up.column(swung, "theta"))
    steps = np.abs(np.diff(drawn))
    assert np.nanmax(steps) < 1.0  # rad in one 10 ms sample: no +π → −π stroke
    assert np.isnan(drawn).sum() >= 4  # it crossed the bottom on every swing
    assert abs(drawn[-1]) < 5e-3  # and settled upright, wrapped


def test_the_mode_strips_cover_every_sample_once(swung):
    swinging = swing_up.mode_strip(swung, SWINGING)
    balancing = swing_up.mode_strip(swung, BALANCING)
    assert np.all(swinging + balancing == 1.0)  # each sample in one mode: 1 there, 0 in the other
    assert set(np.unique(swinging)) == {0.0, 1.0}
    t = swung.samples[:, 0]
    assert t[balancing == 1].min() == pytest.approx(9.72)  # the first row after 9.712
    assert (swing_up.mode_at(swung, 9.71), swing_up.mode_at(swung, 9.72)) == (0, 1)
    assert swing_up.mode_name(swing_up.mode_at(swung, 20.0)) == "balancing"
    assert swing_up.mode_name(swing_up.mode_at(swung, 0.0)) == "swinging"
    assert (swing_up.playing_mode(swung, 3.0), swing_up.playing_mode(swung, 11.0)) == (
        "swinging",
        "balancing",
    )
    assert swing_up.playing_mode(run(resolve({"preset": "ip02"})), 1.0) == ""


def test_the_caught_angle_is_the_true_theta_at_the_catch_time(swung):
    first = swung.swing[2]
    theta = np.interp(first, swung.samples[:, 0], swing_up.column(swung, "theta"))
    angle = swing_up.caught_angle(swung)
    assert angle == pytest.approx(abs(core_wrapped(theta)))
    assert 0.3 < angle <= 0.351  # the switch read the encoder: just inside the 0.35 rad catch
    assert swing_up.lost_at(swung) is None  # it balanced to the end


def test_a_run_never_caught_has_no_catch_angle_and_no_loss():
    never = run(resolve({"preset": "ip02-swing-up", "duration": 4.0}))
    assert never.swing[2] is None
    assert swing_up.caught_angle(never) is None and swing_up.lost_at(never) is None


def test_a_run_lost_after_its_catch_and_not_caught_again_says_when():
    lost = run(resolve({**WEAK_CATCH, "duration": 7.1}))
    assert lost.swing[:2] == (1, 1)
    assert swing_up.lost_at(lost) == pytest.approx(6.80)
    caught_again = run(resolve(WEAK_CATCH))
    assert caught_again.swing[0] > 1
    assert swing_up.mode_at(caught_again, caught_again.samples[-1, 0]) == BALANCING
    assert swing_up.lost_at(caught_again) is None  # balancing at the end


def test_only_a_swingup_controller_is_a_swing_up():
    assert swing_up.is_swing_up(resolve({"preset": "chapter-swing-up"}))
    assert not swing_up.is_swing_up(resolve({"preset": "ip02"}))
