"""Facts about running presets from the page: motion, outcomes, and two private tabs."""

from __future__ import annotations

import time

from cartpole_ftc.results import resolve, simulate
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer.address import fragment
from tests.support.browser import first_motion_ms

from .conftest import keep_screenshot, open_page
from .support import outcome, play_fast, skip_to_end, wait_ready


def test_the_cart_moves_as_soon_as_run_is_pressed_and_scenario_1_ends_converged(tab):
    page = tab.page  # the page opens on scenario-1
    # The time it takes (goal ≤ 100 ms) is measured by python -m tests.benchmarks.page.
    latencies = first_motion_ms(page)
    assert None not in latencies, f"the cart did not move within 5 s: {latencies}"
    page.get_by_role("button", name="Run").click()  # from the start again: the core's run
    expected = run(resolve({"preset": "scenario-1"}))
    line = skip_to_end(page)  # the two tabs below play their runs to the end
    assert line.startswith("Outcome: converged")
    assert f"t = {expected.settling_time:.3f} s" in line
    keep_screenshot(page, "finished-run.png")
    assert tab.errors == []


def test_two_tabs_run_different_presets_at_once_and_each_sees_its_own(app, browser, server_url):
    # Each tab opens its preset by link, for 12 s: both settle well within that (3.6 s and
    # 7.1 s), and at 8× the two runs play at once for 1.5 s.
    one_request = {"preset": "scenario-1", "duration": 12.0}
    lqr_request = {"preset": "lqr-baseline", "duration": 12.0}
    first, a = open_page(browser, server_url, path="/" + fragment(one_request))
    second, b = open_page(browser, server_url, path="/" + fragment(lqr_request))
    try:
        for tab in (a, b):
            tab.page.bring_to_front()
            wait_ready(tab.page)
            play_fast(tab.page)
        sessions = list(app.state.viewer_sessions.open.values())
        started = time.monotonic()
        for tab in (a, b):
            tab.page.bring_to_front()
            tab.page.get_by_role("button", name="Run").click()
        a.page.bring_to_front()
        first_line = outcome(a.page)
        b.page.bring_to_front()
        second_line = outcome(b.page)
        assert time.monotonic() - started < 30
        one, lqr = (simulate(request).metrics for request in (one_request, lqr_request))
        settled = "Outcome: converged — settled at t = {:.3f} s"
        assert first_line.startswith(settled.format(one.settling_time))
        assert second_line.startswith(settled.format(lqr.settling_time))
        assert "Scenario 1" in a.page.inner_text("body")
        assert "LQR baseline" not in a.page.inner_text("body")
        assert "LQR baseline" in b.page.inner_text("body")
        assert a.errors == [] and b.errors == []
        assert a.foreign_requests() == [] and b.foreign_requests() == []
    finally:
        first.close()
        second.close()
    deadline = time.monotonic() + 10
    while any(s in app.state.frames or not s.stopped.is_set() for s in sessions):
        assert time.monotonic() < deadline, "a closed tab was still drawn"
        time.sleep(0.1)
    assert not set(app.state.viewer_sessions.open.values()) & set(sessions)
