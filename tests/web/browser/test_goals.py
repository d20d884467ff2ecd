"""Facts about a preset's goals in the browser: a pass/fail line once the run has played."""

from __future__ import annotations

import json

from playwright.sync_api import expect

from cartpole_ftc.presets import TUNED_BETA

from .support import choose, outcome, skip_to_end, time_slider_to_end


def goals(page):
    return page.locator("p").filter(has_text="Goals:")


def test_ip02_s_assignment_is_graded_after_the_run_and_not_before(tab_at):
    tab = tab_at("/?preset=ip02")
    page = tab.page
    expect(goals(page)).to_have_count(0)
    page.get_by_role("button", name="Run").click()
    page.locator("p").filter(has_text="Outcome: running").wait_for()
    expect(goals(page)).to_have_count(0)  # nor while it plays
    time_slider_to_end(page)
    outcome(page)
    line = goals(page)
    expect(line).to_contain_text("Goals: passed (3 of 3 passed)")
    expect(line).to_contain_text("✓ settling_time < 2: passed (1.206)")
    expect(line).to_contain_text("✓ max_cart_excursion <= 0.3: passed")
    choose(page, "Preset", "scenario-1")  # no goals: no line, and the old one has gone
    expect(goals(page)).to_have_count(0)
    assert tab.errors == []


def test_other_gains_on_ip02_fail_its_assignment_named_goal_by_goal(tab_at):
    request = {"preset": "ip02", "controller": {"beta": TUNED_BETA}}
    tab = tab_at("/#" + json.dumps(request))  # a link that holds the request
    page = tab.page
    page.get_by_role("button", name="Run").click()
    skip_to_end(page)
    line = goals(page)
    expect(line).to_contain_text("Goals: failed (1 of 3 passed)")
    expect(line).to_contain_text("✗ saturation < 0.1: failed (0.5763)")
    assert tab.errors == []
