"""Facts about the Map and Robustness tabs in the browser: a map is run, drawn, and a click
on one of its cells plays that cell's run in the 3D view."""

from __future__ import annotations

import re
import time

import pytest

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run

from .conftest import keep_screenshot
from .support import cart_x, open_tab, set_number, skip_to_end

CELL = re.compile(r"Cell: initial_state\.x = (\S+), initial_state\.theta = (\S+) — (\w+)")


def session_of(app):
    """The server's session of the one open tab."""
    sessions = list(app.state.viewer_sessions.open.values())
    assert len(sessions) == 1
    return sessions[0]


def click_a_cell(page, panel, timeout: float = 20.0) -> int:
    """Click up the middle of the 3D view until a cell of the map reports the click."""
    canvas = page.locator("canvas").first.bounding_box()
    deadline = time.monotonic() + timeout
    heights = [0.45, 0.4, 0.35, 0.3, 0.5, 0.25]
    while panel.clicked is None:
        assert time.monotonic() < deadline, "no click reached a cell of the map"
        for height in heights:
            page.mouse.click(
                canvas["x"] + canvas["width"] / 2, canvas["y"] + canvas["height"] * height
            )
            time.sleep(0.3)
            if panel.clicked is not None:
                break
    return panel.clicked


def test_run_map_then_click_a_cell_plays_that_state(app, tab):
    page = tab.page
    open_tab(page, "Map")
    set_number(page, "Cells per axis", "7")
    page.keyboard.press("Escape")  # the next input, a dropdown, opens when it takes focus
    page.get_by_role("button", name="Run map").click()
    page.get_by_text("Done in").first.wait_for(timeout=120_000)
    panel = session_of(app).map_panel
    assert panel.result is not None and len(panel.result.cells) == 49
    page.get_by_text("Legend").first.wait_for()
    keep_screenshot(page, "map.png")

    index = click_a_cell(page, panel)
    cell = panel.result.cells[index]
    shown = page.locator("p").filter(has_text=CELL)
    shown.wait_for()
    x, theta, status = CELL.search(shown.inner_text()).groups()
    assert abs(float(x) - cell.values[0]) < 1e-3 and abs(float(theta) - cell.values[1]) < 1e-3
    assert status == cell.status
    resolved = session_of(app).resolved
    assert resolved.initial_state.x == cell.values[0]
    assert resolved.initial_state.theta == cell.values[1]
    assert skip_to_end(page).startswith(f"Outcome: {cell.status}")
    ran = run(resolve(panel.result.cell_request(index)))
    assert cart_x(page) == pytest.approx(ran.samples[-1, 1], abs=1e-3)  # where that run ends
    assert tab.errors == []


def test_robustness_shows_a_rate_a_histogram_and_replays_the_worst_case(app, tab):
    page = tab.page
    open_tab(page, "Robustness")
    set_number(page, "Samples", "30")
    page.keyboard.press("Escape")
    page.get_by_role("button", name="Run Monte Carlo").click()
    page.get_by_text("Done in").first.wait_for(timeout=120_000)
    panel = session_of(app).robustness
    result = panel.result
    assert result is not None and result.samples == 30
    page.get_by_text(f"Success rate {100 * result.success_rate:.1f} %").wait_for()
    assert result.model_pinned  # the preset's model is null: each run's controller is the base's
    page.get_by_text("The controller's model is pinned to the base's nominal plant").wait_for()
    assert result.worst_case.request["model"] == {
        "cart_mass": 2.0,
        "pole_mass": 1.0,
        "pole_length": 0.5,
    }
    keep_screenshot(page, "robustness.png")
    page.get_by_role("button", name="Replay worst case").click()
    worst = result.worst_case
    assert skip_to_end(page).startswith(f"Outcome: {worst.status}")
    assert session_of(app).resolved.plant.cart_mass == worst.request["plant"]["cart_mass"]
    assert tab.errors == []
