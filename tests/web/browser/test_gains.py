"""Facts about the gain check in the page: the verdict line under the gains follows every edit."""

from __future__ import annotations

import re
from pathlib import Path

from playwright.sync_api import expect

from .conftest import SCREENSHOTS
from .support import choose, number_input, open_folder, set_number, skip_to_end

SLOW = 120_000  # ms: a loaded machine draws viser's page slowly
STABLE = "linear limit: stable, slowest mode −1.08 ± 2.69j (τ = 0.92 s)"  # scenario-1's gains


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


def test_the_verdict_line_follows_every_edit_of_the_gains_and_is_hidden_for_lqr(tab):
    page = tab.page
    page.set_default_timeout(SLOW)
    line = page.locator("p").filter(has_text="Gain check —")
    expect(line).to_have_text(f"Gain check — {STABLE}", timeout=SLOW)
    keep_panel_screenshot(page, line, "verdict-line.png")
    set_number(page, "β4", "5")  # a small inner gain: the slow pair crosses over
    expect(line).to_contain_text("linear limit: unstable, 1.54 ± 2.66j", timeout=SLOW)
    set_number(page, "β4", "73.751")
    expect(line).to_have_text(f"Gain check — {STABLE}", timeout=SLOW)
    choose(page, "Preset", "paper-gains")
    expect(line).to_have_text("Gain check — linear limit: unstable, 11.87 ± 25.99j", timeout=SLOW)
    choose(page, "Preset", "lqr-baseline")  # no power-integrator gains to check
    expect(line).to_be_hidden(timeout=SLOW)
    assert tab.errors == []


def test_tune_shows_progress_then_its_gains_load_into_the_inputs_and_converge(tab):
    page = tab.page
    page.set_default_timeout(SLOW)
    open_folder(page, "Tune the gains")
    set_number(page, "Budget", "72")  # the start and one generation of 8 candidates
    set_number(page, "Seed", "1")
    page.get_by_role("button", name="Tune").click()
    found = page.locator("p").filter(has_text="Worst case over 8 cases")
    expect(found).to_be_visible(timeout=SLOW)
    bar = page.get_by_role("progressbar")
    expect(bar).to_have_attribute("aria-valuenow", "100", timeout=SLOW)
    expect(page.get_by_role("button", name="Cancel")).to_be_disabled(timeout=SLOW)
    beta1 = found.inner_text().split("β = (")[1].split(",")[0]
    page.get_by_role("button", name="Use these gains").click()
    tuned = re.compile("^" + re.escape(beta1[:4]))
    expect(number_input(page, "β1")).to_have_value(tuned, timeout=SLOW)
    page.get_by_role("button", name="Run").click()
    assert skip_to_end(page, timeout=SLOW).startswith("Outcome: converged")
    assert tab.errors == []


def test_a_running_tune_can_be_cancelled_and_the_panel_s_limits_reach_the_next_search(tab):
    page = tab.page
    page.set_default_timeout(SLOW)
    open_folder(page, "Tune the gains")
    set_number(page, "Budget", "9000")  # 360 M control steps, within the limit
    page.get_by_role("button", name="Tune").click()
    progress = page.locator("p").filter(has_text="of 9,000 runs")
    running = re.compile(r" of 9,000 runs, \d+ s, about \d+ s to go")
    expect(progress).to_have_text(running, timeout=SLOW)  # runs done of the budget, time, to go
    best = page.locator("p").filter(has_text="Best so far")
    found = re.compile(r"Best so far \d+(\.\d+)? s with β = \(\d")
    expect(best).to_have_text(found, timeout=SLOW)  # the start's worst case, then better
    cancel = page.get_by_role("button", name="Cancel")
    expect(cancel).to_be_enabled(timeout=SLOW)
    cancel.click()
    expect(page.locator("p").filter(has_text="Search cancelled")).to_be_visible(timeout=SLOW)
    expect(page.get_by_role("button", name="Tune")).to_be_enabled(timeout=SLOW)
    set_number(page, "Budget", "72")
    set_number(page, "Feasible peak |u|", "1")  # no gains keep scenario-1 to 1 N
    page.get_by_role("button", name="Tune").click()
    found = page.locator("p").filter(has_text="No gains found hold on all 8 cases")
    expect(found).to_contain_text("exceed the force limit on 8 of 8 cases", timeout=SLOW)
    assert tab.errors == []
