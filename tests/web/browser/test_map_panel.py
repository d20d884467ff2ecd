"""Facts about the Map and Robustness tabs in the browser: a map is run and drawn as a
figure of the right panel, a chosen cell plays its run, and a result says when it is stale."""

from __future__ import annotations

import re

import pytest

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer.map_panel import SWING_UP_AXES

from .conftest import keep_screenshot
from .support import (
    cart_x,
    chart,
    chart_parts,
    node,
    open_tab,
    present,
    set_number,
    skip_to_end,
    until,
)

CELL = re.compile(r"Cell: initial_state\.x = (\S+), initial_state\.theta = (\S+) — (\w+)")


def session_of(app):
    """The server's session of the one open tab."""
    sessions = list(app.state.viewer_sessions.open.values())
    assert len(sessions) == 1
    return sessions[0]


def cell_slider(page, index: int):
    """The map's cell sliders (0: across, 1: up): visible after the time slider."""
    return page.locator("[role=slider]:visible").nth(1 + index)


def test_a_map_is_a_figure_with_words_a_legend_and_a_chosen_cell_that_plays(app, tab):
    page = tab.page
    open_tab(page, "Map")
    set_number(page, "Cells per axis", "7")
    page.keyboard.press("Escape")  # the next input, a dropdown, opens when it takes focus
    page.get_by_role("button", name="Run map").click()
    page.get_by_text("Done in").first.wait_for(timeout=120_000)
    panel = session_of(app).map_panel
    result = panel.result
    assert result is not None and len(result.cells) == 49
    page.get_by_text("Legend").first.wait_for()
    title = "Map: how the run from each cell ended"
    assert until(lambda: (chart(page, title) or {}).get("labels", [""])[-1] == "chosen cell")
    figure = chart(page, title)
    assert figure["labels"][0] == "initial cart position x0 (m)"
    legend = figure["labels"][1:]
    assert legend[-1] == "chosen cell"
    counted = sum(int(re.search(r"\((\d+)\)$", label).group(1)) for label in legend[:-1])
    assert counted == 49  # every cell is in one legend entry
    drawn = sum(present(v) for column in figure["data"][1:-1] for v in column)
    assert drawn == 49
    axes = chart_parts(page, "Map: how", "axes", "label")
    assert axes == [
        "initial cart position x0 (m)",
        "initial pole angle θ0 (rad; 0 upright, π hanging)",
    ]
    assert node(page, "/map/cells")["props"] is None  # nothing of the map in the 3D view
    page.get_by_text("Play this cell").scroll_into_view_if_needed()  # the figure in view
    keep_screenshot(page, "map.png")

    assert panel.chosen == 24  # the middle cell, ringed
    ring = [v for v in figure["data"][-1] if present(v)]
    assert ring == [pytest.approx(result.cells[24].values[1])]
    thumb = cell_slider(page, 0)
    thumb.focus()
    thumb.press("ArrowRight")
    assert until(lambda: panel.chosen == 31)  # one across: 7 cells further on
    cell = result.cells[31]
    shown = page.locator("p").filter(has_text=f"{cell.values[0]:.4g}, initial_state.theta")
    x, theta, status = CELL.search(shown.inner_text()).groups()
    assert abs(float(x) - cell.values[0]) < 1e-3 and abs(float(theta) - cell.values[1]) < 1e-3
    assert status == cell.status
    page.get_by_role("button", name="Play this cell").click()
    assert skip_to_end(page).startswith(f"Outcome: {cell.status}")
    resolved = session_of(app).resolved
    assert resolved.initial_state.x == cell.values[0]
    assert resolved.initial_state.theta == cell.values[1]
    ran = run(resolve(result.cell_request(31)))
    assert cart_x(page) == pytest.approx(ran.samples[-1, 1], abs=1e-3)  # where that run ends
    stale = page.get_by_text("Stale: the settings have changed since this map was run")
    assert not stale.is_visible()  # a cell of the map is the map's
    set_number(page, "β1", "0.9")
    stale.wait_for(timeout=5000)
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
    stale = page.get_by_text("Stale: the settings have changed since this Monte Carlo was run")
    assert not stale.is_visible()  # the worst case is the Monte Carlo's own
    set_number(page, "β1", "0.9")
    stale.wait_for(timeout=5000)
    assert tab.errors == []


def test_a_swing_ups_map_is_over_its_start_about_hanging_and_its_cell_never_caught_plays(
    app, tab_at
):
    tab = tab_at("/?preset=ip02-swing-up")
    page = tab.page
    panel = session_of(app).map_panel
    assert until(lambda: panel.axes() == SWING_UP_AXES)  # the swing-up's first axes
    open_tab(page, "Map")
    set_number(page, "Cells per axis", "5")
    page.keyboard.press("Escape")
    page.get_by_role("button", name="Run map").click()
    page.get_by_text("Done in").first.wait_for(timeout=120_000)
    result = panel.result
    assert result is not None and len(result.cells) == 25
    title = "Map: how the run from each cell ended"
    assert until(lambda: (chart(page, title) or {}).get("labels", [""])[-1] == "chosen cell")
    axes = chart_parts(page, "Map: how", "axes", "label")
    assert axes == [
        "initial pole angle θ0 (rad; 0 upright, π hanging)",
        "initial pole rate θ̇0 (rad/s)",
    ]
    assert "never caught (no catch) (1)" in chart(page, title)["labels"]
    page.get_by_text("1 never caught").first.wait_for()  # in the legend's counts
    cell = result.cells[panel.chosen]  # the middle cell: hanging at rest
    assert cell.values == pytest.approx([3.1416, 0.0]) and cell.status == "never_caught"
    page.get_by_text("initial_state.theta_dot = 0 — never caught, settling never").wait_for()
    page.get_by_text("Play this cell").scroll_into_view_if_needed()  # the figure in view
    keep_screenshot(page, "swing-up-map.png")
    page.get_by_role("button", name="Play this cell").click()
    assert skip_to_end(page).startswith("Outcome: never caught")
    assert session_of(app).resolved.initial_state.theta == cell.values[0]
    assert tab.errors == []
