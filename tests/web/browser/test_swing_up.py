"""Facts about a swing-up on the page: the IP02 presets load, swing the pole up in front of
the cart, switch from swinging to balancing while they play, and end with the outcome line
the run's own metrics give; every other run's page stays as it was."""

from __future__ import annotations

import math
import re

import pytest

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer import outcome as words
from cartpole_ftc.viewer.scene import FRONT_PIVOT, PIVOT

from .conftest import keep_screenshot
from .support import (
    chart,
    choose,
    node,
    outcome,
    present,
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
    choose(page, "Speed", "2×")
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
    assert line.startswith("Outcome: converged — swung up in 5.98 s, caught at |θ| = 0.35 rad")
    xt = chart(page, "Cart position x")
    assert xt["labels"][2] == "θ wrapped to (−π, π] (rad)"
    theta = [v for v in xt["data"][2] if present(v)]
    assert theta and max(abs(v) for v in theta) <= math.pi
    assert any(not present(v) for v in xt["data"][2])  # broken where it wrapped
    z = chart(page, "Normal form z1")
    t = z["data"][0]
    assert all(not present(v) for v, at in zip(z["data"][1], t, strict=True) if at < 5.98)
    assert any(present(v) for v, at in zip(z["data"][1], t, strict=True) if at > 6.0)
    energy = chart(page, ENERGY)
    assert energy["labels"][1:] == ["E (J)", "upright at rest (0 J)", "swing target E₀ (0.1 J)"]
    assert energy["data"][1][0] < -0.5 and abs(energy["data"][1][-1]) < 1e-2
    keep_screenshot(page, "swing-up.png")
    assert tab.errors == []


def test_ip02_swing_up_lqr_runs_from_the_page_and_another_preset_is_as_before(tab):
    page = tab.page
    choose(page, "Preset", "ip02-swing-up-lqr")
    assert until(lambda: shown(page, MODES))
    page.get_by_role("button", name="Run").click()
    page.locator(PLAYING).first.wait_for(timeout=60_000)
    time_slider_to_end(page)
    line = outcome(page)
    assert line == expected_line("ip02-swing-up-lqr")
    assert "settled 0.99 s later" in line
    choose(page, "Preset", "scenario-1")
    assert until(lambda: not shown(page, MODES) and not shown(page, ENERGY))
    assert until(lambda: node(page, "/track/cart/pole")["position"][1] == 0)
    assert node(page, "/track/cart/pole")["position"] == pytest.approx([0, 0, PIVOT])
    assert node(page, "/track/floor")["position"] == pytest.approx([0, 0, 0])
    assert tab.errors == []
