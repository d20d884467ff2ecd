"""Facts about a tab's view that need no browser: how often its charts follow its poses."""

from __future__ import annotations

import pytest

from cartpole_ftc.viewer.tab_view import (
    CHART_PERIOD,
    CHARTS_EVERY,
    SLOWEST_CHARTS,
    chart_interval,
)

RATE = 60.0  # Hz, the scheduler's full frame rate


def test_at_the_full_frame_rate_charts_update_every_few_frames():
    assert chart_interval(1.0 / RATE, RATE) == pytest.approx(CHART_PERIOD)
    assert chart_interval(1.0 / RATE, RATE) == pytest.approx(CHARTS_EVERY / RATE)


def test_when_a_full_class_slows_the_frames_the_charts_slow_down_faster():
    loads = (1.0, 1.5, 2.0, 2.5, 3.0)
    frames_per_chart = [chart_interval(load / RATE, RATE) / (load / RATE) for load in loads]
    assert frames_per_chart == sorted(frames_per_chart) and len(set(frames_per_chart)) == 5
    assert chart_interval(2.0 / RATE, RATE) == pytest.approx(4 * CHART_PERIOD)


def test_charts_never_stop_however_full_the_class():
    assert chart_interval(1.0, RATE) == SLOWEST_CHARTS
    assert chart_interval(0.2, RATE) == SLOWEST_CHARTS
