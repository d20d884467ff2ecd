"""Facts about a swing-up on the page: the IP02 presets load, swing the pole up in front of
the cart, switch from swinging to balancing while they play, and end with the outcome line
the run's own metrics give; every other run's page stays as it was."""

from __future__ import annotations

import math
import re

import pytest
from playwright.sync_api import expect

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer import outcome as words
from cartpole_ftc.viewer.scene import FRONT_PIVOT, PIVOT

from .conftest import keep_screenshot
from .support import (
    chart,
    choose,
    node,
    number_input,
    open_folder,
    outcome,
    present,
    set_number,
    time_slider_to_end,
    until,
)

MODES, ENERGY = "Swing-up mode", "Pole energy E"
PLAYING = "p:has-text('Outcome: running')"


def expected_line(preset: str) -> str:
    """The outcome line the core's run of ``preset`` gives, as the page's text shows it."""
    request = resolve({"preset": preset})
    return words.final_outcome(run(request), request).replace("**", "")


def playing_mode(page) -> str | None:
    """The mode the status line names while the run plays (None if it does not)."""
    line = page.locator(PLAYING)
    if not line.count():
        return None
    found = re.search(r", (swinging|balancing)\.$", line.first.inner_text())
    return found.group(1) if found else None


def shown(page, title: str) -> bool:
    """Whether the chart whose title starts with ``title`` is on the page."""
    return page.get_by_text(title).first.is_visible()


def test_ip02_swing_up_plays_from_swinging_to_balancing_and_says_how_it_ended(tab):
    page = tab.page
    assert not shown(page, MODES) and not shown(page, ENERGY)  # scenario-1: no swing-up
    choose(page, "Preset", "ip02-swing-up")
    assert until(lambda: node(page, "/track/cart/pole")["position"] is not None)
    assert until(lambda: node(page, "/track/cart/pole")["position"][1] < 0)
    assert node(page, "/track/cart/pole")["position"] == pytest.approx([0, -FRONT_PIVOT, PIVOT])
    for stop in ("/track/stop-", "/track/stop+"):
        assert node(page, stop)["visible"] is True
    choose(page, "Speed", "4×")  # 2.4 s of swinging, then balancing, to watch the status
    page.get_by_role("button", name="Run").click()
    seen: list[str] = []

    def watch() -> bool:
        mode = playing_mode(page)
        if mode and (not seen or seen[-1] != mode):
            seen.append(mode)
        return "balancing" in seen

    assert until(watch, timeout=60), f"the status line named {seen}"
    assert seen == ["swinging", "balancing"]
    assert shown(page, MODES) and shown(page, ENERGY)
    strip = chart(page, MODES)
    assert strip["labels"][1:] == ["swinging (mode 0)", "balancing (mode 1)"]
    assert 1 in strip["data"][1] and 1 in strip["data"][2]  # swinging, then balancing
    time_slider_to_end(page)
    line = outcome(page)
    assert line == expected_line("ip02-swing-up")
    caught = run(resolve({"preset": "ip02-swing-up"})).swing[2]
    assert line.startswith(f"Outcome: converged — swung up in {caught:.2f} s, caught at |θ| = 0.35")
    xt = chart(page, "Cart position x")
    assert xt["labels"][2] == "θ wrapped to (−π, π] (rad)"
    theta = [v for v in xt["data"][2] if present(v)]
    assert theta and max(abs(v) for v in theta) <= math.pi
    assert any(not present(v) for v in xt["data"][2])  # broken where it wrapped
    z = chart(page, "Normal form z1")
    t = z["data"][0]
    assert all(not present(v) for v, at in zip(z["data"][1], t, strict=True) if at < caught)
    assert any(present(v) for v, at in zip(z["data"][1], t, strict=True) if at > caught + 0.1)
    energy = chart(page, ENERGY)
    target = "swing target E₀ from -0.25 J, +0.06 J a turn"
    assert energy["labels"][1:] == ["E (J)", "upright at rest (0 J)", target]
    assert energy["data"][1][0] < -0.5 and abs(energy["data"][1][-1]) < 1e-2
    keep_screenshot(page, "swing-up.png")
    assert tab.errors == []


def test_ip02_swing_up_lqr_runs_from_the_page_and_another_preset_is_as_before(tab_at):
    tab = tab_at("/?preset=ip02-swing-up-lqr")
    page = tab.page
    assert until(lambda: shown(page, MODES))
    page.get_by_role("button", name="Run").click()
    page.locator(PLAYING).first.wait_for(timeout=60_000)
    time_slider_to_end(page)
    line = outcome(page)
    assert line == expected_line("ip02-swing-up-lqr")
    assert "settled 1.33 s later" in line
    choose(page, "Preset", "scenario-1")
    assert until(lambda: not shown(page, MODES) and not shown(page, ENERGY))
    assert until(lambda: node(page, "/track/cart/pole")["position"][1] == 0)
    assert node(page, "/track/cart/pole")["position"] == pytest.approx([0, 0, PIVOT])
    assert node(page, "/track/floor")["position"] == pytest.approx([0, 0, 0])
    assert tab.errors == []


SWING_FOLDER = "Swing-up: swing law and catch"
SLOW = 120_000  # ms: a loaded machine draws viser's page slowly


def test_a_swing_ups_tune_loads_its_gains_into_the_catch_inputs_and_the_folder_is_its_alone(tab):
    page = tab.page
    page.set_default_timeout(SLOW)
    folder = page.get_by_text(SWING_FOLDER, exact=True)
    assert not folder.is_visible()  # scenario-1: no swing-up
    choose(page, "Preset", "ip02")
    choose(page, "Controller", "swingup — swing up, then catch")
    expect(folder).to_be_visible()
    open_folder(page, SWING_FOLDER)
    expect(number_input(page, "catch β1")).to_have_value("1.4097")  # ip02's own gains
    choose(page, "Preset", "ip02-swing-up")
    expect(number_input(page, "catch β1")).to_have_value("1.9754")  # to the step shown
    expect(number_input(page, "E₀ step")).to_have_value("0.06")
    open_folder(page, "Tune the gains")
    set_number(page, "Budget", "72")  # the start and one generation of 8 candidates
    page.get_by_role("button", name="Tune").click()
    found = page.locator("p").filter(has_text="Worst case over 8 cases")
    expect(found).to_be_visible(timeout=SLOW)
    expect(found).to_contain_text("Tuned the catch controller's gains (controller.catch)")
    beta1 = found.inner_text().split("the catch's β = (")[1].split(",")[0]
    page.get_by_role("button", name="Use these gains").click()
    tuned = re.compile("^" + re.escape(beta1[:4]))
    expect(number_input(page, "catch β1")).to_have_value(tuned, timeout=SLOW)
    expect(number_input(page, "catch angle")).to_have_value("0.35")
    page.get_by_role("button", name="Run").click()
    time_slider_to_end(page)
    assert outcome(page).startswith("Outcome: converged — swung up in")
    assert tab.errors == []
