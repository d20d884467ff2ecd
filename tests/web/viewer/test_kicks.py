"""Facts about the kicks' panel: the list of the request's kicks, each with its sign and time."""

from __future__ import annotations

from cartpole_ftc.viewer.kicks import kicks_line
from cartpole_ftc.viewer.tab_state import kick


def test_the_list_of_kicks_names_each_with_its_sign_and_time():
    line = kicks_line([kick(3.2, -1, 20, 0.1), kick(5.0, 1, 20, 0.1)])
    assert "2 kicks" in line and "-20 N at 3.20 s" in line and "+20 N at 5.00 s" in line
    assert kicks_line([]) == ""
