"""Facts from a student's walk-through of the page: the convergence chart's zoom, a kick's
recovery, a phone, the live plots after a change of tab, folders, Copy link."""

from __future__ import annotations

import json

import pytest
from playwright.sync_api import expect

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer.convergence import WHOLE_RUN, decade_marks, settling_end
from cartpole_ftc.viewer.exports import COPIED, COPIED_FOR
from cartpole_ftc.viewer.kicks import DEFAULT_FORCE
from cartpole_ftc.viewer.phone import PLOTS

from .conftest import PHONE, open_page
from .support import (
    PLAYED_PAST,
    chart,
    open_folder,
    open_tab,
    outcome,
    play_fast,
    run_on_tab,
    time_slider_to_end,
    wait_ready,
)

# The time axis of a chart as uPlot last laid it out: the space between its ticks (0 when
# laid out on no width: nothing is drawn), the ticks, their labels, and whether its grid shows.
TIME_AXIS = """(title) => {
    const entry = Object.values(window.__viserTestpoints?.uplots ?? {})
        .find((e) => e.chart.root.textContent.startsWith(title));
    if (!entry) return null;
    const axis = entry.chart.axes.find((a) => a.scale === "x");
    return {space: axis._found?.[1] ?? 0, splits: axis._splits ?? [],
            labels: (axis._values ?? []).filter(Boolean), grid: Boolean(axis.grid?.show)};
}"""


def time_axis(page, title: str) -> dict:
    return page.evaluate(TIME_AXIS, title)


def drawn(axis: dict) -> bool:
    return axis["space"] > 0 and len(axis["labels"]) >= 3 and axis["grid"]


def test_charts_filled_while_their_tab_was_hidden_keep_time_ticks_and_grid_when_shown(tab):
    page = tab.page
    play_fast(page)
    open_tab(page, "Convergence")  # the live plots get the run's start while hidden
    page.get_by_role("button", name="Run").click()
    page.wait_for_function(PLAYED_PAST, arg=2.0)
    open_tab(page, "Live plots")  # and the rest while shown
    time_slider_to_end(page)
    outcome(page)
    page.wait_for_timeout(300)
    for title in ("Cart position x", "Normal form", "Control force", "Adaptive gain"):
        assert drawn(time_axis(page, title)), title
    open_tab(page, "Convergence")  # filled while the live plots were shown
    page.wait_for_timeout(300)
    assert drawn(time_axis(page, "Convergence"))
    assert tab.errors == []


def test_copy_link_says_copied_puts_the_link_on_the_clipboard_and_takes_its_label_back(tab):
    page = tab.page
    page.context.grant_permissions(["clipboard-read", "clipboard-write"], origin=tab.origin)
    open_folder(page, "Export, link and REST API")
    button = page.get_by_role("button", name="Copy link")
    button.click()
    expect(page.get_by_role("button", name=COPIED)).to_be_visible()
    link = page.get_by_test_id("link").input_value()
    assert page.evaluate("navigator.clipboard.readText()") == link
    expect(button).to_be_visible(timeout=COPIED_FOR + 2000)  # "Copy link" again
    assert tab.errors == []


# The bounding box of the element (or its nearest ancestor) with a fixed position: the sheet.
SHEET = """(element) => {
    for (let e = element; e; e = e.parentElement) {
        if (getComputedStyle(e).position === "fixed") {
            const box = e.getBoundingClientRect();
            return {x: box.x, width: box.width};
        }
    }
    return null;
}"""


def test_on_a_phone_the_sheet_spans_the_width_and_a_button_brings_the_plots(browser, server_url):
    context, watched = open_page(browser, server_url, viewport=PHONE)
    try:
        page = watched.page
        wait_ready(page)
        sheet = page.get_by_label("Preset", exact=True).evaluate(SHEET)
        assert sheet == {"x": 0, "width": PHONE["width"]}
        page.get_by_role("button", name=PLOTS).click()
        live = page.get_by_role("tab", name="Live plots")
        expect(live).to_be_in_viewport()
        expect(live).to_have_attribute("aria-selected", "true")
        box = page.locator(".uplot").filter(has_text="Cart position x").bounding_box()
        assert box["width"] > 0.9 * PHONE["width"] and 0 <= box["y"] < PHONE["height"]
        assert box["x"] >= 0 and box["x"] + box["width"] <= PHONE["width"]  # no sideways scroll
        assert chart(page, "Cart position x")["points"] >= 1
        assert watched.errors == []
    finally:
        context.close()


def test_a_desktop_tab_has_no_plots_button_and_a_collapsed_folder_is_a_shaded_title_bar(tab):
    page = tab.page
    expect(page.get_by_role("button", name=PLOTS)).to_have_count(0)  # the phone's alone
    title = page.get_by_text("About this preset", exact=True)
    box = title.locator("xpath=..")
    style = box.evaluate(
        "e => { const s = getComputedStyle(e); return [s.borderTopColor, s.backgroundColor]; }"
    )
    assert style[0] == "rgba(0, 0, 0, 0)" and style[1] != "rgba(0, 0, 0, 0)"
    assert title.evaluate("e => getComputedStyle(e).position") == "static"  # not on a border
    inside = title.bounding_box()
    outside = box.bounding_box()
    assert (
        outside["y"] <= inside["y"]
        and inside["y"] + inside["height"] <= outside["y"] + outside["height"]
    )
    open_folder(page, "About this preset")  # opened, it is a bordered box again
    expect(page.get_by_text("The chapter's cart–pole").first).to_be_visible()
    assert box.evaluate("e => getComputedStyle(e).borderTopColor") != "rgba(0, 0, 0, 0)"


def test_a_kick_after_settling_is_reported_as_its_recovery_and_g_hat_shows_it(tab):
    page = tab.page
    play_fast(page)
    page.get_by_role("button", name="Run").click()
    page.wait_for_function(PLAYED_PAST, arg=5.0)  # settled at 3.57 s
    page.get_by_role("button", name="Kick →").click()
    expect(page.locator("p").filter(has_text="1 kick in this run")).to_be_visible()
    time_slider_to_end(page)  # the kicked run's last 35 s, at once
    line = outcome(page)
    open_folder(page, "Export, link and REST API")
    request = resolve(json.loads(page.get_by_test_id("request").input_value()))
    (kick,) = request.kicks
    played = run(request)
    assert f"recovered in {played.settling_time - kick.time:.2f} s from the kick at" in line
    assert f"{kick.time:.2f} s" in line and kick.force == DEFAULT_FORCE
    g_hat = chart(page, "Adaptive gain")
    times, values = g_hat["data"][0], g_hat["data"][1]
    at_kick = max(v for t, v in zip(times, values, strict=True) if t <= kick.time)
    assert values[-1] - at_kick > 0.1  # N: a tenth of its axis
    assert tab.errors == []


# The convergence chart's x scale and its top axis (the decade marks) as uPlot drew them.
ZOOM = """() => {
    const entry = Object.values(window.__viserTestpoints?.uplots ?? {})
        .find((e) => e.chart.root.textContent.startsWith("Convergence"));
    const top = entry.chart.axes.find((a) => a.scale === "x" && a.side === 0);
    return {min: entry.chart.scales.x.min, max: entry.chart.scales.x.max,
            marks: top ? (top._values ?? []).filter(Boolean) : [],
            at: top ? top._splits ?? [] : []};
}"""


def test_the_convergence_chart_zooms_to_the_settling_region_with_labelled_decade_marks(tab):
    page = tab.page
    run_on_tab(page, "Convergence")
    expected = run(resolve({"preset": "scenario-1"}))
    page.wait_for_timeout(300)
    zoom = page.evaluate(ZOOM)
    end = settling_end(expected)
    assert zoom["min"] == 0 and zoom["max"] == pytest.approx(end) and end < 6.0  # of 40 s
    assert expected.settling_time < end
    assert zoom["marks"] == list(decade_marks(expected, end)[1])
    assert zoom["marks"][0] == "1e-1" and "1e-3" in zoom["marks"]
    left = zoom["at"][zoom["marks"].index("1e-3")]
    assert left == pytest.approx(expected.error_decades[2][1])  # where 1e-3 was left
    page.get_by_text(WHOLE_RUN, exact=True).click()  # the whole run is one click away
    page.wait_for_function(f"() => ({ZOOM})().max === 40")
    page.get_by_text(WHOLE_RUN, exact=True).click()
    page.wait_for_function(f"() => Math.abs(({ZOOM})().max - {end}) < 1e-9")
    assert tab.errors == []
