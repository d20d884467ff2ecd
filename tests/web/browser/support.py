"""Helpers that drive viser's page the way a user does: by labels, buttons and text."""

from __future__ import annotations

import re
import time
from collections.abc import Callable

from tests.support.browser import CART_X

READY_TIMEOUT = 30_000  # ms
OUTCOME = re.compile(r"Outcome: (converged|completed|diverged|tripped|never caught|lost)")
PREVIEWED = re.compile(r"^Preview: (converges|diverges|completes|trips)")
SLIDER = "[role=slider]"  # the first is the time slider
# For page.wait_for_function(PLAYED_PAST, arg=t): the time slider has passed t s.
PLAYED_PAST = (
    f"(t) => parseFloat(document.querySelector('{SLIDER}')"
    "?.getAttribute('aria-valuenow') ?? '0') > t"
)


def wait_ready(page) -> None:
    """Wait until the tab has started: its GUI has arrived (the status line is shown) and
    so has the preview of its settings, so the server has opened the tab's settings and the
    page has drawn them (an edit made earlier can wait seconds for a busy page)."""
    page.get_by_text("Outcome:").first.wait_for(timeout=READY_TIMEOUT)
    page.locator("p").filter(has_text=PREVIEWED).wait_for(timeout=READY_TIMEOUT)


def until(condition: Callable[[], bool], timeout: float = 15.0) -> bool:
    """Poll ``condition`` every 50 ms until it holds or ``timeout`` s have passed; whether
    it held. For what the server or the page does in its own time (assert it afterwards)."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def choose(page, label: str, option: str) -> None:
    """Pick ``option`` in the dropdown labelled ``label``."""
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def open_folder(page, title: str) -> None:
    """Expand a collapsed folder of the control panel."""
    page.get_by_text(title, exact=True).click()


def number_input(page, label_start: str):
    """The number input whose label starts with ``label_start`` (labels end in a range)."""
    return page.get_by_label(re.compile("^(⚠ )?" + re.escape(label_start)))


def set_number(page, label_start: str, value: str) -> None:
    """Type ``value`` into a number input and leave it, as a user does."""
    field = number_input(page, label_start)
    field.fill(value)
    field.press("Tab")


def outcome(page, timeout: float = 60_000) -> str:
    """The final status line, once the played run has reached its end."""
    line = page.locator("p").filter(has_text=OUTCOME)
    line.wait_for(timeout=timeout)
    return line.inner_text()


def time_slider_to_end(page) -> None:
    """Press End on the time slider, as a user drags it to the end of the run."""
    thumb = page.locator(SLIDER).first
    thumb.focus()
    thumb.press("End")


def skip_to_end(page, timeout: float = 60_000) -> str:
    """Once the run just started plays, drag the time slider to its end: its final status
    line, with the charts, tables and scene of its end. For tests of how a run ends rather
    than of its playback, which ``test_runs`` and ``test_rates`` watch whole."""
    page.locator("p").filter(has_text="Outcome: running").wait_for(timeout=timeout)
    time_slider_to_end(page)
    return outcome(page, timeout)


def cart_x(page) -> float | None:
    """Where the page's 3D scene has the cart (m): viser's pose of ``/track/cart``."""
    return page.evaluate(CART_X)


# A chart by the start of its title: its legend labels, its point count and its data.
CHART = """(title) => {
    const entry = Object.values(window.__viserTestpoints?.uplots ?? {})
        .find((e) => e.chart.root.textContent.startsWith(title));
    if (!entry) return null;
    const chart = entry.chart;
    return {
        labels: chart.series.map((s) => s.label),
        dashed: chart.series.map((s) => Boolean(s.dash && s.dash.length)),
        points: chart.data[0].length,
        data: chart.data.map((column) => Array.from(column)),
        scales: Object.fromEntries(Object.entries(chart.scales)
            .map(([key, s]) => [key, {min: s.min, max: s.max, distr: s.distr}])),
    };
}"""

# One property of each series or axis of a chart by the start of its title.
CHART_PARTS = """([title, part, key]) => {
    const entry = Object.values(window.__viserTestpoints?.uplots ?? {})
        .find((e) => e.chart.root.textContent.startsWith(title));
    return entry ? entry.chart[part].map((item) => item[key]) : null;
}"""

# The scene node at a path: its pose and its latest props (visible, color, opacity…).
NODE = """(name) => {
    const pose = window.__viserMutable?.nodePoseData?.[name];
    const node = window.__viserSceneTree?.getState()?.[name];
    return {
        position: pose?.position ?? null,
        visible: node?.effectiveVisibility ?? null,
        props: node?.message?.props ?? null,
    };
}"""


def present(value: float | None) -> bool:
    """Whether a chart value is drawn (not a gap: None or NaN)."""
    return value is not None and value == value


def chart(page, title: str) -> dict | None:
    """What the browser's uPlot chart whose title starts with ``title`` holds."""
    return page.evaluate(CHART, title)


def chart_parts(page, title: str, part: str, key: str) -> list | None:
    """``key`` of every entry of ``part`` ("series", "axes") of the chart whose title
    starts with ``title``, as uPlot holds them in the browser."""
    return page.evaluate(CHART_PARTS, [title, part, key])


def node(page, name: str) -> dict:
    """What the browser's scene holds at ``name``."""
    return page.evaluate(NODE, name)


def open_tab(page, name: str) -> None:
    """Show one tab of the charts panel."""
    page.get_by_role("tab", name=name).click()


def play_fast(page) -> None:
    """Playback at 8×, so a 40 s run takes 5 s."""
    choose(page, "Speed", "8×")


def run_on_tab(page, name: str) -> str:
    """Run the settings with tab ``name`` of the charts panel shown; the outcome, once
    the time slider has been dragged to the run's end (:func:`skip_to_end`)."""
    open_tab(page, name)
    page.get_by_role("button", name="Run").click()
    return skip_to_end(page)
