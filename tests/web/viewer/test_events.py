"""Facts about a tab's events: the browser's only, one at a time, in the order sent, on a
few shared threads, with an input's waiting changes collapsed."""

from __future__ import annotations

import asyncio
import threading
import time

from viser import GuiEvent

from cartpole_ftc.viewer.events import LANE_THREADS, LANES, Lanes, close_lane, from_user


def send(callback, client_id: int, client: object | None = "browser", target=None) -> None:
    asyncio.run(callback(GuiEvent(client, client_id, target)))


def settled(client_id: int) -> None:
    """Wait until everything queued in the lane so far has run."""
    LANES.submit(client_id, lambda: None).result(timeout=5)


def test_a_slow_first_event_still_runs_before_a_quick_second_one():
    handled: list[str] = []
    pick = from_user(lambda _: (time.sleep(0.2), handled.append("pick")))
    run = from_user(lambda _: handled.append("run"))
    send(pick, 101)
    send(run, 101)
    settled(101)
    assert handled == ["pick", "run"]
    close_lane(101)


def test_the_servers_own_assignments_are_ignored():
    handled: list[int] = []
    callback = from_user(lambda event: handled.append(event.client_id))
    send(callback, 102, client=None)
    send(callback, 102)
    settled(102)
    assert handled == [102]
    close_lane(102)


def test_a_slow_tab_does_not_hold_up_another_and_a_closed_tab_loses_its_queue():
    started, release = threading.Event(), threading.Event()
    LANES.submit(103, lambda: (started.set(), release.wait(5)))
    started.wait(5)
    late = LANES.submit(103, lambda: None)
    LANES.submit(104, lambda: None).result(timeout=2)  # another tab is served meanwhile
    close_lane(103)
    release.set()
    assert late.cancelled()


def test_a_failing_event_does_not_stop_the_next():
    handled: list[str] = []
    send(from_user(lambda _: 1 / 0), 105)
    send(from_user(lambda _: handled.append("next")), 105)
    settled(105)
    assert handled == ["next"]
    close_lane(105)


def test_changes_of_one_input_waiting_in_the_lane_collapse_into_one():
    handled: list[str] = []
    gate = threading.Event()
    LANES.submit(106, gate.wait, 5)  # the tab is busy while the edits arrive
    target = object()
    edited = from_user(lambda _: handled.append("edited"))
    for _ in range(50):
        send(edited, 106, target=target)
    send(from_user(lambda _: handled.append("other input")), 106, target=object())
    gate.set()
    settled(106)
    assert handled == ["edited", "other input"]
    close_lane(106)


def test_presses_of_a_button_are_never_collapsed():
    lanes = Lanes()
    gate = threading.Event()
    lanes.submit(1, gate.wait, 5)
    pressed = [lanes.submit(1, lambda: "press") for _ in range(3)]
    gate.set()
    assert [f.result(timeout=5) for f in pressed] == ["press"] * 3


def test_many_tabs_share_a_bounded_number_of_threads():
    lanes = Lanes()
    names: set[str] = set()
    futures = [
        lanes.submit(tab, lambda: (names.add(threading.current_thread().name), time.sleep(0.01)))
        for tab in range(40)
    ]
    for future in futures:
        future.result(timeout=10)
    assert 1 <= len(names) <= LANE_THREADS
