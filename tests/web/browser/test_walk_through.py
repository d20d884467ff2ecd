"""Facts from a student's walk-through of the page: the convergence chart's zoom, a kick's
recovery, a phone, the live plots after a change of tab, folders, Copy link."""

from __future__ import annotations

from playwright.sync_api import expect

from cartpole_ftc.viewer.exports import COPIED, COPIED_FOR

from .support import open_folder, open_tab, outcome, play_fast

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
    page.wait_for_timeout(1500)
    open_tab(page, "Live plots")  # and the rest while shown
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
