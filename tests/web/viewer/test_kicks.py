"""Facts about the kicks' panel: the list of the request's kicks, each with its sign and time."""

from __future__ import annotations

import viser

from cartpole_ftc.viewer.kicks import (
    DEFAULT_DURATION,
    DEFAULT_FORCE,
    FORCE,
    WHEEL_FORCE,
    WHEEL_KICK,
    KickPanel,
    kicks_line,
)
from cartpole_ftc.viewer.tab_state import TabState, kick


def test_the_list_of_kicks_names_each_with_its_sign_and_time():
    line = kicks_line([kick(3.2, -1, 20, 0.1), kick(5.0, 1, 20, 0.1)])
    assert "2 kicks" in line and "-20 N at 3.20 s" in line and "+20 N at 5.00 s" in line
    assert kicks_line([]) == ""


def test_a_wheels_kicks_are_torques_sized_as_wheel_kickeds_and_the_carts_come_back():
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        panel = KickPanel(server.gui, lambda _: None, lambda: None)
        state = TabState()
        state.choose("wheel-catch")
        state.kicks = [kick(1.0, 1, 0.3, 0.05)]
        panel.settings_changed(state)
        assert panel.force.label == WHEEL_FORCE and panel.size() == WHEEL_KICK
        assert "+0.3 N·m at 1.00 s" in panel.listing.content
        state.choose("scenario-1")
        panel.settings_changed(state)
        assert panel.force.label == FORCE and panel.size() == (DEFAULT_FORCE, DEFAULT_DURATION)
    finally:
        server.stop()
