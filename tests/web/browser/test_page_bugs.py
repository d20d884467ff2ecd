"""Facts about the page's own behaviour: camera on phones, stale text, the slider, the
heading, invalid typing, the address, and the keys."""

from __future__ import annotations

import json
import re
import time
from urllib.parse import unquote

import pytest
from playwright.sync_api import expect

from cartpole_ftc.presets import TUNED_BETA
from cartpole_ftc.viewer.scene import PHONE_CAMERA
from tests.support.browser import newest_stats

from .conftest import PHONE
from .support import (
    SLIDER,
    choose,
    node,
    number_input,
    open_folder,
    outcome,
    play_fast,
    set_number,
    skip_to_end,
    time_slider_to_end,
    until,
    wait_ready,
)


def status(page) -> str:
    return page.locator("p").filter(has_text="Outcome:").first.inner_text()


def slider_to_end(page) -> float:
    """Press End on the time slider; where it stands once the server has drawn that
    instant (the scene's time label shows it), which is when it would have snapped back."""
    time_slider_to_end(page)
    thumb = page.locator(SLIDER).first
    end = float(thumb.get_attribute("aria-valuemax"))
    until(lambda: node(page, "/time")["props"]["text"] == f"t = {end:.2f} s")
    return float(thumb.get_attribute("aria-valuenow"))


def test_a_phone_at_device_pixel_ratio_3_gets_the_phone_camera(app, browser, server_url):
    context = browser.new_context(viewport=PHONE, device_scale_factor=3)
    try:
        page = context.new_page()
        page.goto(server_url + "/")
        wait_ready(page)
        newest = max(app.state.viewer_sessions.open.values(), key=lambda s: s.client.client_id)
        until(lambda: tuple(newest.client.camera.position) == pytest.approx(PHONE_CAMERA[0]))
        assert newest.css_width == PHONE["width"]
        assert tuple(newest.client.camera.position) == pytest.approx(PHONE_CAMERA[0])
    finally:
        context.close()


def test_a_preset_change_or_reset_leaves_no_old_metrics_outcome_or_end_time(tab_at):
    tab = tab_at("/?preset=paper-gains")
    page = tab.page
    page.get_by_role("button", name="Run").click()
    skip_to_end(page)
    metrics = page.locator("p").filter(has_text="peak |u|").filter(has_text="∫u²")
    expect(metrics).to_be_visible()
    choose(page, "Preset", "scenario-1")
    expect(metrics).to_have_count(0)
    assert "press Run" in status(page)
    assert slider_to_end(page) == 40.0  # not the old run's 0.031 s
    assert "diverged" not in status(page)
    page.get_by_role("button", name="Run").click()
    page.locator("p").filter(has_text="Outcome: running").wait_for()
    page.get_by_role("button", name="Reset").click()
    page.locator("p").filter(has_text="press Run").wait_for()
    expect(metrics).to_have_count(0)


def test_before_the_first_run_the_slider_scrubs_the_preview_instead_of_snapping_back(tab):
    page = tab.page
    assert slider_to_end(page) == 40.0


# Keeps the page's main thread busy for ``ms`` ms while playback's updates pile up behind
# it, then presses End on the time slider: the page moves the slider and sends the move
# before it reads the updates the server sent earlier, as when they cross on the network.
END_BEHIND_UPDATES = """(ms) => {
    const until = performance.now() + ms;
    while (performance.now() < until) {}
    document.querySelector('[role=slider]')
        .dispatchEvent(new KeyboardEvent('keydown', {key: 'End', bubbles: true}));
}"""


def test_the_slider_dragged_to_the_end_stays_there_though_an_older_time_arrives_after(app, tab):
    page = tab.page
    play_fast(page)
    page.get_by_role("button", name="Run").click()
    thumb = page.locator(SLIDER).first
    expect(thumb).not_to_have_attribute("aria-valuenow", "0")
    blocked = time.perf_counter()
    page.evaluate(END_BEHIND_UPDATES, 1000)
    pressed = time.perf_counter()
    # Sent after the move arrived, so after the older times and after the move's echo.
    assert outcome(page).startswith("Outcome: converged")
    # The server sent the slider older times while the page could not read them (its
    # chart updates carry the slider), which the page read after its move.
    assert any(blocked < sent < pressed for sent in newest_stats(app).charts)
    end = float(thumb.get_attribute("aria-valuemax"))
    box = page.locator(".mantine-Slider-root").first.locator("xpath=following-sibling::*//input")
    assert node(page, "/time")["props"]["text"] == f"t = {end:.2f} s"
    assert float(box.input_value()) == end
    assert float(thumb.get_attribute("aria-valuenow")) == end


def test_the_heading_says_when_the_settings_are_modified_from_the_preset(tab):
    page = tab.page
    heading = page.locator("p").filter(has_text="Scenario 1").first
    expect(heading).not_to_contain_text("modified")
    set_number(page, "β1", "0.7")
    expect(heading).to_contain_text("modified from scenario-1")
    choose(page, "Preset", "scenario-2")
    expect(page.locator("p").filter(has_text="modified from")).to_have_count(0)


def test_letters_in_a_number_input_are_marked_invalid_not_taken_as_zero(tab):
    page = tab.page
    field = number_input(page, "β1")
    field.click()
    field.press("Control+a")
    field.press_sequentially("abc")  # the letters are dropped as typed: the field is empty
    field.press("Tab")
    expect(field).to_have_attribute("aria-invalid", "true")
    field.fill("0.65")
    field.press("Tab")
    expect(field).not_to_have_attribute("aria-invalid", "true")


def test_the_address_holds_the_request_and_a_reload_or_link_restores_it(tab, server_url):
    page = tab.page
    set_number(page, "β1", "0.7")
    # The address names the opened settings from the start; wait for it to name the edit.
    page.wait_for_function("() => decodeURIComponent(location.hash).includes('controller')")
    request = json.loads(unquote(page.evaluate("location.hash"))[1:])
    assert request == {"preset": "scenario-1", "controller": {"beta": [0.7, *TUNED_BETA[1:]]}}
    open_folder(page, "Export, link and REST API")
    link = page.get_by_test_id("link").input_value()
    assert link.startswith(server_url + "/#") and json.loads(link.split("#", 1)[1]) == request
    expect(page.get_by_role("button", name="Copy link")).to_be_visible()
    page.reload()
    wait_ready(page)
    expect(number_input(page, "β1")).to_have_value("0.7")
    page.goto(server_url + "/?preset=paper-gains")
    wait_ready(page)
    expect(page.get_by_label("Preset", exact=True)).to_have_value("paper-gains")
    assert tab.errors == []


def test_space_runs_and_pauses_r_resets_and_typing_is_left_alone(tab):
    page = tab.page
    play_fast(page)
    page.mouse.click(600, 650)  # into the 3D view: the Speed menu keeps the focus otherwise
    body = page.locator("body")
    body.press(" ")
    expect(page.locator("p").filter(has_text=re.compile("Outcome: running"))).to_be_visible()
    body.press(" ")
    expect(page.get_by_role("button", name="Resume")).to_be_visible()
    body.press(" ")
    expect(page.get_by_role("button", name="Pause")).to_be_visible()
    body.press("r")
    expect(page.locator("p").filter(has_text="press Run")).to_be_visible()
    field = number_input(page, "β1")
    field.click()
    field.press(" ")
    page.wait_for_timeout(400)
    assert "press Run" in status(page)
