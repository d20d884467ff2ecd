"""Facts about kicks: the arrow keys and buttons push the cart and the run goes on."""

from __future__ import annotations

import json

import pytest
from playwright.sync_api import expect

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run

from .conftest import keep_screenshot
from .support import cart_x, chart, node, number_input, open_folder, present, skip_to_end, until

FRAME = 0.05  # s: the scene's time label may lag the playback clock by a frame or so


def shown_time(page) -> float:
    """The playback time (s) the scene's label shows, from "t = 1.23 s"."""
    return float(node(page, "/time")["props"]["text"].split("=")[1].split()[0])


def test_the_right_arrow_kicks_during_playback_and_the_request_keeps_the_kick(tab):
    page = tab.page
    page.get_by_role("button", name="Run").click()
    until(lambda: shown_time(page) > 1.1)  # at 1×: the scene's label follows the clock closely
    before = shown_time(page)
    page.locator("body").press("ArrowRight")
    listing = page.locator("p").filter(has_text="1 kick in this run")
    expect(listing).to_contain_text("+100 N at")
    after = shown_time(page)
    open_folder(page, "Export, link and REST API")
    request = json.loads(page.get_by_test_id("request").input_value())
    (kicked,) = request["kicks"]
    assert kicked["force"] == 100 and kicked["duration"] == 0.1 and kicked["time"] > 1.0
    assert before - FRAME <= kicked["time"] <= after + FRAME  # the playback time of the key
    page.get_by_role("button", name="Kick ←").click()
    expect(page.locator("p").filter(has_text="2 kicks in this run")).to_be_visible()
    expect(page.get_by_role("button", name="Clear kicks")).to_be_visible()
    d = chart(page, "Disturbance and kicks")
    assert max(v for v in d["data"][1] if present(v)) == pytest.approx(100.0)
    line = skip_to_end(page)
    request = json.loads(page.get_by_test_id("request").input_value())
    expected = run(resolve(request))  # the page's run is the request's run, exactly
    assert f"t = {expected.settling_time:.3f} s" in line
    keep_screenshot(page, "kicked-run.png")
    assert tab.errors == []


def test_a_kick_while_paused_resimulates_at_that_instant_and_plays_on(tab):
    page = tab.page
    page.get_by_role("button", name="Run").click()
    until(lambda: shown_time(page) > 0.5)
    page.get_by_role("button", name="Pause").click()
    expect(page.get_by_role("button", name="Resume")).to_be_visible()  # the cart stands still
    paused_at = cart_x(page)
    page.get_by_role("button", name="Kick →").click()
    expect(page.locator("p").filter(has_text="1 kick in this run")).to_be_visible()
    until(lambda: cart_x(page) != paused_at)
    assert cart_x(page) != paused_at  # it plays on from the kick
    assert tab.errors == []


def test_arrows_typed_into_an_input_do_not_kick(tab):
    page = tab.page
    page.get_by_role("button", name="Run").click()
    field = number_input(page, "β1")
    field.click()
    field.press("ArrowRight")
    field.press("ArrowLeft")
    page.wait_for_timeout(500)
    expect(page.locator("p").filter(has_text="in this run")).to_have_count(0)
