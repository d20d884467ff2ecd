"""Facts about the gain check in the page: the verdict line under the gains follows every edit."""

from __future__ import annotations

from pathlib import Path

from playwright.sync_api import expect

from .conftest import SCREENSHOTS
from .support import choose, set_number

STABLE = "linear limit: stable, slowest mode −0.12 ± 1.63j (τ = 8.3 s)"


def keep_panel_screenshot(page, line, name: str) -> None:
    """Save the control panel around ``line`` to $CARTPOLE_FTC_SCREENSHOTS/<name> if set."""
    if not SCREENSHOTS:
        return
    line.evaluate("element => element.scrollIntoView({block: 'center'})")
    box = line.bounding_box(timeout=120_000)
    top = max(0.0, box["y"] - 250)
    folder = Path(SCREENSHOTS)
    folder.mkdir(parents=True, exist_ok=True)
    clip = {"x": 0, "y": top, "width": 345, "height": 380}
    page.screenshot(path=str(folder / name), clip=clip, timeout=180_000)


def test_the_verdict_line_follows_every_edit_of_the_gains(tab):
    page = tab.page
    line = page.locator("p").filter(has_text="Gain check —")
    expect(line).to_have_text(f"Gain check — {STABLE}")
    keep_panel_screenshot(page, line, "verdict-line.png")
    set_number(page, "β4", "20")  # a small inner gain: the slow pair crosses over
    expect(line).to_contain_text("linear limit: unstable")
    set_number(page, "β4", "97")
    expect(line).to_have_text(f"Gain check — {STABLE}")
    choose(page, "Preset", "paper-gains")
    expect(line).to_have_text("Gain check — linear limit: unstable, 11.87 ± 25.99j")
    assert tab.errors == []


def test_the_verdict_line_is_hidden_for_the_lqr_baseline(tab):
    page = tab.page
    line = page.locator("p").filter(has_text="Gain check —")
    expect(line).to_be_visible()
    choose(page, "Preset", "lqr-baseline")
    expect(line).to_be_hidden()
