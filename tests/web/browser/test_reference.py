"""Facts about the reference run: overlays, the ghost, the table, and how long it lives."""

from __future__ import annotations

from playwright.sync_api import expect

from cartpole_ftc import simulate

from .support import chart, choose, node, outcome, play_fast, wait_ready

REFERENCE_X = "reference x (m)"


def overlaid(page) -> bool:
    shown = chart(page, "Cart position x")
    return shown is not None and REFERENCE_X in shown["labels"]


def test_a_kept_run_is_overlaid_ghosted_and_compared_until_cleared(tab):
    page = tab.page
    play_fast(page)
    page.get_by_role("button", name="Run").click()
    outcome(page)
    page.get_by_role("button", name="Keep as reference").click()
    page.wait_for_function(
        "() => window.__viserSceneTree?.getState()?.['/track/ghost'] !== undefined"
    )
    expect(page.locator("table").filter(has_text="peak")).to_contain_text("reference")
    page.wait_for_timeout(500)
    assert overlaid(page)
    for title in ("Normal form", "Control force u", "Disturbance", "Adaptive gain"):
        labels = chart(page, title)["labels"]
        assert any(label.startswith("reference") for label in labels), title
    # it survives a preset change and a Run of something else
    choose(page, "Preset", "lqr-baseline")
    page.get_by_role("button", name="Run").click()
    outcome(page)
    assert overlaid(page)
    table = page.locator("table").filter(has_text="peak")
    expect(table).to_contain_text("this run")
    kept, lqr = (simulate({"preset": name}).metrics for name in ("scenario-1", "lqr-baseline"))
    expect(table).to_contain_text(f"{kept.settling_time:.2f} s")  # the kept scenario-1
    expect(table).to_contain_text(f"{lqr.settling_time:.2f} s")  # this LQR run
    ghost = node(page, "/track/ghost")
    assert ghost["position"] is not None
    page.get_by_role("button", name="Clear reference").click()
    page.wait_for_timeout(800)
    assert not overlaid(page)
    expect(page.locator("table").filter(has_text="peak")).to_have_count(0)
    assert tab.errors == []


def test_a_reload_forgets_the_reference(tab):
    page = tab.page
    page.get_by_role("button", name="Compare with LQR").click()
    page.wait_for_timeout(800)
    assert overlaid(page)
    page.reload()
    wait_ready(page)
    page.wait_for_timeout(800)
    assert not overlaid(page)
