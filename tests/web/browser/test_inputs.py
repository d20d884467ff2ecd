"""Facts about the inputs in the page: live preview, refusals, export, narrow screens."""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path

import httpx
from playwright.sync_api import expect

from cartpole_ftc.presets import TUNED_BETA
from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run

from .conftest import PHONE, keep_screenshot, open_page
from .support import choose, number_input, open_folder, set_number, skip_to_end, wait_ready

PREVIEW_X = """() => Object.values(window.__viserTestpoints?.uplots ?? {})
    .map((entry) => entry.chart)
    .filter((chart) => chart.root.textContent.startsWith('Preview'))
    .map((chart) => Array.from(chart.data[1]))[0] ?? null"""


def test_changing_a_gain_re_simulates_the_whole_run_and_redraws_the_preview(tab):
    page = tab.page
    preview = page.locator("p").filter(has_text="Preview:")
    start = run(resolve({"preset": "scenario-1"}))
    expect(preview).to_contain_text(f"converges, settling at {start.settling_time:.2f} s")
    before = page.evaluate(PREVIEW_X)
    set_number(page, "β1", "2.0")
    expected = run(
        resolve({"preset": "scenario-1", "controller": {"beta": [2.0, *TUNED_BETA[1:]]}})
    )
    assert expected.status == "converged" and expected.settling_time != start.settling_time
    expect(preview).to_contain_text(f"settling at {expected.settling_time:.2f} s")
    after = page.evaluate(PREVIEW_X)
    assert after != before and after[0] == 1.0  # a new curve from the same start
    set_number(page, "β1", "13")
    failed = run(resolve({"preset": "scenario-1", "controller": {"beta": [13.0, *TUNED_BETA[1:]]}}))
    assert failed.status == "diverged"
    expect(preview).to_contain_text(f"diverges at t = {failed.stop_time:.4g} s")
    assert tab.errors == []


def test_an_invalid_value_or_a_broken_cross_field_rule_is_marked_named_and_never_sent(tab):
    page = tab.page
    open_folder(page, "Export, link and REST API")
    request = page.get_by_test_id("request")
    sent_before = request.input_value()
    set_number(page, "β2", "0")
    notice = page.locator("p").filter(has_text="Not run")
    expect(notice).to_contain_text("β2 (controller.beta[1]): Input should be greater than 0")
    expect(number_input(page, "β2")).to_have_value("0")  # what the user typed stays
    expect(page.get_by_text(re.compile(r"^⚠ β2"))).to_be_visible()
    expect(page.get_by_role("button", name="Run")).to_be_disabled()
    expect(page.get_by_role("button", name="Download CSV")).to_be_disabled()
    assert request.input_value() == sent_before
    set_number(page, "β2", "0.23")
    expect(notice).to_be_hidden()
    expect(page.get_by_role("button", name="Run")).to_be_enabled()
    expect(request).to_have_value(re.compile(r"\[1\.0807,0\.23,"))  # the valid edit is sent
    sent_before = request.input_value()
    open_folder(page, "Timing")  # a rule between fields is named too
    set_number(page, "Ts", "0.003")
    expect(notice).to_contain_text("(output_period): output_period must be a whole multiple")
    expect(page.get_by_role("button", name="Run")).to_be_disabled()
    assert request.input_value() == sent_before


def test_the_downloaded_csv_is_what_post_api_simulate_returns(tab_at, server_url, tmp_path):
    tab = tab_at("/?preset=scenario-2")
    page = tab.page
    # As a user would, edit once the preset's values are shown (they come from the server).
    expect(page.get_by_text("Scenario 2: the same, with a sinusoidal disturbance")).to_be_visible()
    set_number(page, "β4", "90")
    open_folder(page, "Export, link and REST API")
    shown = page.get_by_test_id("request")
    expect(shown).to_have_value(re.compile(r"90\.0"))
    request = json.loads(shown.input_value())
    assert request == {"preset": "scenario-2", "controller": {"beta": [*TUNED_BETA[:3], 90.0]}}
    assert f"{server_url}/api/simulate" in page.get_by_test_id("curl").input_value()
    with page.expect_download() as download:
        page.get_by_role("button", name="Download CSV").click()
    assert download.value.suggested_filename == "cartpole-scenario-2-custom.csv"
    text = Path(download.value.path()).read_text()
    answer = httpx.post(f"{server_url}/api/simulate?format=csv", json=request, timeout=30)
    assert answer.status_code == 200
    assert text == answer.text
    rows = list(csv.reader(line for line in io.StringIO(text) if not line.startswith("#")))
    assert rows[0][:2] == ["t", "x"] and len(rows) == 4002
    with page.expect_download() as download:
        page.get_by_role("button", name="Download JSON").click()
    result = json.loads(Path(download.value.path()).read_text())
    assert result == httpx.post(f"{server_url}/api/simulate", json=request, timeout=30).json()


CONTROL_BOXES = """() => [...document.querySelectorAll('input, textarea, button, [role=slider]')]
    .filter((el) => el.type !== 'hidden' && el.checkVisibility())
    .map((el) => el.getBoundingClientRect())
    .filter((r) => r.width > 0 && r.height > 0)
    .map((r) => ({x: r.x, y: r.y, width: r.width, height: r.height}))"""


def crossing(a: dict, b: dict) -> bool:
    """True when two boxes intersect without one holding the other (a number input holds
    its step buttons, a slider its thumb: those are parts of one control)."""
    dx = min(a["x"] + a["width"], b["x"] + b["width"]) - max(a["x"], b["x"])
    dy = min(a["y"] + a["height"], b["y"] + b["height"]) - max(a["y"], b["y"])
    if dx <= 1 or dy <= 1:
        return False
    overlap = dx * dy
    return overlap < 0.95 * min(a["width"] * a["height"], b["width"] * b["height"])


def overlapping(boxes: list[dict]) -> list[tuple[dict, dict]]:
    """Pairs of controls that overlap each other."""
    return [(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1 :] if crossing(a, b)]


def visible_controls(page) -> list[dict]:
    """The boxes of every visible input, text area, button and slider (CSS px), once the
    layout has stopped moving (panels slide and fold in when the page opens)."""
    boxes = page.evaluate(CONTROL_BOXES)
    for _ in range(20):
        page.wait_for_timeout(300)
        again = page.evaluate(CONTROL_BOXES)
        if again == boxes:
            return boxes
        boxes = again
    raise AssertionError("the layout kept moving")


def test_controls_do_not_overlap_at_1280_by_720(tab):
    boxes = visible_controls(tab.page)
    assert len(boxes) > 10
    assert overlapping(boxes) == []


def test_a_phone_gets_every_control_without_overlap_and_can_run(browser, server_url):
    context, phone = open_page(browser, server_url, PHONE)
    try:
        page = phone.page
        wait_ready(page)
        boxes = visible_controls(page)
        assert len(boxes) > 10
        assert overlapping(boxes) == []
        assert all(box["x"] >= 0 and box["x"] + box["width"] <= PHONE["width"] for box in boxes)
        choose(page, "Preset", "paper-gains")
        page.get_by_role("button", name="Run").click()
        skip_to_end(page)
        expect(page.locator("p").filter(has_text="Outcome: diverged")).to_be_visible()
        keep_screenshot(page, "phone.png")
        assert phone.errors == []
    finally:
        context.close()
