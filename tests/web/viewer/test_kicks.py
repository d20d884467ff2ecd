"""Facts about kicks from the page: signed pulses added to the request in time order."""

from __future__ import annotations

from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.kicks import kick, kicks_line, with_kick


def test_a_kick_pushes_left_or_right_with_the_size_asked():
    assert kick(1.2345678, -1, 20.0, 0.1) == {"time": 1.234568, "force": -20.0, "duration": 0.1}
    assert kick(3.0, 1, -5.0, 0.2)["force"] == 5.0


def test_kicks_join_the_request_in_time_order_and_the_original_is_untouched():
    request = {"preset": "scenario-1"}
    once = with_kick(request, kick(5.0, 1, 20, 0.1))
    twice = with_kick(once, kick(2.0, -1, 20, 0.1))
    assert request == {"preset": "scenario-1"}
    assert [k["time"] for k in twice["kicks"]] == [2.0, 5.0]
    assert [k.force for k in resolve(twice).kicks] == [-20.0, 20.0]


def test_the_list_of_kicks_names_each_with_its_sign_and_time():
    line = kicks_line([kick(3.2, -1, 20, 0.1), kick(5.0, 1, 20, 0.1)])
    assert "2 kicks" in line and "-20 N at 3.20 s" in line and "+20 N at 5.00 s" in line
    assert kicks_line([]) == ""
