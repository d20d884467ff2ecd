"""Facts about a preset's goals in the browser: a pass/fail line once the run has played."""

from __future__ import annotations

import json

from playwright.sync_api import expect

from cartpole_ftc.presets import TUNED_BETA

from .support import choose, outcome, play_fast, wait_ready


def goals(page):
    return page.locator("p").filter(has_text="Goals:")


def test_ip02_s_assignment_is_graded_after_the_run_and_not_before(tab):
    page = tab.page
    choose(page, "Preset", "ip02")
    play_fast(page)
    expect(goals(page)).to_have_count(0)
    page.get_by_role("button", name="Run").click()
    outcome(page)
    line = goals(page)
    expect(line).to_contain_text("Goals: passed (3 of 3 passed)")
    expect(line).to_contain_text("✓ settling_time < 2: passed (1.206)")
    expect(line).to_contain_text("✓ max_cart_excursion <= 0.3: passed")
    choose(page, "Preset", "scenario-1")  # no goals: no line, and the old one has gone
    expect(goals(page)).to_have_count(0)
    assert tab.errors == []


def test_other_gains_on_ip02_fail_its_assignment_named_goal_by_goal(tab):
    page = tab.page
    request = {"preset": "ip02", "controller": {"beta": TUNED_BETA}}
    page.goto(tab.origin + "/#" + json.dumps(request))
    page.reload()  # a new fragment alone does not load the page again
    wait_ready(page)
    play_fast(page)
    page.get_by_role("button", name="Run").click()
    outcome(page)
    line = goals(page)
    expect(line).to_contain_text("Goals: failed (1 of 3 passed)")
    expect(line).to_contain_text("✗ saturation < 0.1: failed (0.5763)")
    assert tab.errors == []
