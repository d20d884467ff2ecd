"""Facts about the frame scheduler: one thread draws the active tabs, idle ones cost
nothing, a wake draws at once, and playing tabs share the frame budget evenly."""

from __future__ import annotations

import threading
import time

import pytest

from cartpole_ftc.viewer.frames import FrameScheduler


class FakeTab:
    """Draws ``frames`` frames (burning ``cost`` s of CPU each), then goes idle."""

    def __init__(self, frames: int = 10**9, cost: float = 0.0) -> None:
        self.left = frames
        self.cost = cost
        self.drawn: list[float] = []
        self.threads: set[str] = set()

    def frame(self, wall_seconds: float) -> bool:
        self.drawn.append(time.perf_counter())
        self.threads.add(threading.current_thread().name)
        end = time.thread_time() + self.cost
        while time.thread_time() < end:
            pass
        self.left -= 1
        return self.left > 0


@pytest.fixture
def frames():
    scheduler = FrameScheduler(rate=60.0, budget=0.5)
    yield scheduler
    scheduler.stop()


def wait_for(condition, timeout: float = 5.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline
        time.sleep(0.01)


def test_a_woken_tab_is_drawn_until_it_has_nothing_more_to_draw(frames):
    tab = FakeTab(frames=5)
    frames.wake(tab)
    wait_for(lambda: len(tab.drawn) == 5)
    time.sleep(0.2)
    assert len(tab.drawn) == 5  # idle: never drawn again
    assert tab not in frames and frames.active == 0


def test_a_wake_draws_at_once_and_frames_come_at_the_rate():
    scheduler = FrameScheduler(rate=20.0, budget=0.5)
    try:
        tab = FakeTab()
        woken = time.perf_counter()
        scheduler.wake(tab)
        wait_for(lambda: len(tab.drawn) >= 11)
        assert tab.drawn[0] - woken < 0.05
        period = (tab.drawn[10] - tab.drawn[0]) / 10
        assert 0.04 < period < 0.08  # 20 Hz
    finally:
        scheduler.stop()


def test_a_discarded_tab_is_never_drawn_again(frames):
    tab = FakeTab()
    frames.wake(tab)
    wait_for(lambda: len(tab.drawn) >= 2)
    frames.discard(tab)
    count = len(tab.drawn)
    time.sleep(0.1)
    assert len(tab.drawn) <= count + 1  # a frame being drawn may still end


def test_many_tabs_are_drawn_by_one_thread(frames):
    tabs = [FakeTab(frames=3) for _ in range(100)]
    before = threading.active_count()
    for tab in tabs:
        frames.wake(tab)
    wait_for(lambda: all(len(tab.drawn) == 3 for tab in tabs))
    assert threading.active_count() == before
    assert set().union(*(tab.threads for tab in tabs)) == {"page-frames"}


def test_past_the_budget_every_playing_tab_slows_down_alike(frames):
    tabs = [FakeTab(cost=0.002) for _ in range(20)]  # 20 × 2 ms at 60 Hz: 2.4 × the budget
    for tab in tabs:
        frames.wake(tab)
    time.sleep(0.5)
    since = time.perf_counter()
    time.sleep(1.5)
    rates = [sum(1 for t in tab.drawn if t >= since) / 1.5 for tab in tabs]
    assert frames.period() > 1.5 / 60  # slowed down: 20 × 2 ms / 0.5 ≈ 80 ms
    assert max(rates) < 60 / 1.5
    assert min(rates) >= 0.7 * max(rates)  # shared evenly
