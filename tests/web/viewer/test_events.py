"""Facts about a tab's events: the browser's only, one at a time, in the order sent."""

from __future__ import annotations

import asyncio
import threading
import time

from viser import GuiEvent

from cartpole_ftc.viewer.events import close_lane, from_user, lane


def send(callback, client_id: int, client: object | None = "browser") -> None:
    asyncio.run(callback(GuiEvent(client, client_id, None)))


def test_a_slow_first_event_still_runs_before_a_quick_second_one():
    handled: list[str] = []
    pick = from_user(lambda _: (time.sleep(0.2), handled.append("pick")))
    run = from_user(lambda _: handled.append("run"))
    send(pick, 101)
    send(run, 101)
    lane(101).submit(lambda: None).result(timeout=5)
    assert handled == ["pick", "run"]
    close_lane(101)


def test_the_servers_own_assignments_are_ignored():
    handled: list[int] = []
    callback = from_user(lambda event: handled.append(event.client_id))
    send(callback, 102, client=None)
    send(callback, 102)
    lane(102).submit(lambda: None).result(timeout=5)
    assert handled == [102]
    close_lane(102)


def test_each_tab_has_its_own_lane_and_a_closed_tab_loses_its_queue():
    assert lane(103) is not lane(104)
    started = threading.Event()
    lane(103).submit(lambda: (started.set(), time.sleep(0.3)))
    started.wait(5)
    late = lane(103).submit(lambda: None)
    close_lane(103)
    close_lane(104)
    assert late.cancelled()


def test_a_failing_event_does_not_stop_the_next():
    handled: list[str] = []
    send(from_user(lambda _: 1 / 0), 105)
    send(from_user(lambda _: handled.append("next")), 105)
    lane(105).submit(lambda: None).result(timeout=5)
    assert handled == ["next"]
    close_lane(105)
