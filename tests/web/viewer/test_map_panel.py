"""Facts about the Map panel's inputs: its first axes are the starts of the tab's controller,
the pole's angle about hanging against its rate for a swing-up, and they follow a change of
controller until they are edited."""

from __future__ import annotations

import math

import pytest
from pydantic import ValidationError

from cartpole_ftc.viewer.map_figure import field_words
from cartpole_ftc.viewer.map_panel import BALANCING_AXES, SWING_UP_AXES, MapPanel
from cartpole_ftc.viewer.tab_state import TabState

from .support import picked

TAB = 9  # a viser client id


def panel_of(app, state: TabState) -> MapPanel:
    return MapPanel(app.state.viser.gui, app.state.background, TAB, state.current, print)


def test_a_swing_ups_map_starts_over_the_angle_about_hanging_and_its_rate(jobs_app):
    app, _ = jobs_app
    panel = panel_of(app, TabState("ip02-swing-up"))
    assert panel.axes() == SWING_UP_AXES
    (theta, low, high), (rate, slow, fast) = SWING_UP_AXES
    assert (theta, rate) == ("initial_state.theta", "initial_state.theta_dot")
    assert low < math.pi < high and slow < 0 < fast
    spec = panel.spec()
    assert [axis.path for axis in spec.axes] == [theta, rate]
    assert spec.prepare(app.state.settings).batch.base["preset"] == "ip02-swing-up"


def test_the_first_axes_follow_the_controller_until_they_are_edited(jobs_app):
    app, _ = jobs_app
    panel = panel_of(app, TabState("scenario-1"))
    assert panel.axes() == BALANCING_AXES
    panel.settings_changed(picked("ip02-swing-up-lqr"))
    assert panel.axes() == SWING_UP_AXES
    panel.settings_changed(picked("ip02"))
    assert panel.axes() == BALANCING_AXES
    panel.second_to.value = 0.3  # the user's own range is kept
    panel.settings_changed(picked("ip02-swing-up"))
    assert panel.axes()[1] == ("initial_state.theta", -1.4, 0.3)


def test_a_balancing_laws_map_about_hanging_is_refused_naming_the_axis(jobs_app):
    app, _ = jobs_app
    panel = panel_of(app, TabState("scenario-1"))
    (theta, low, high), (rate, slow, fast) = SWING_UP_AXES
    panel.first.value, panel.first_from.value, panel.first_to.value = (
        field_words(theta),
        low,
        high,
    )
    panel.second.value, panel.second_from.value, panel.second_to.value = (
        field_words(rate),
        slow,
        fast,
    )
    with pytest.raises(ValidationError) as caught:
        panel.spec().prepare(app.state.settings)
    error = caught.value.errors()[0]
    assert error["loc"] == ("axes", 0, "from") and "normal form" in error["msg"]
