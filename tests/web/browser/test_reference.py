"""Facts about the reference run: overlays, the ghost, the table, and how long it lives."""

from __future__ import annotations

from playwright.sync_api import expect

from cartpole_ftc import simulate

from .support import chart, choose, node, skip_to_end, until, wait_ready

REFERENCE_X = "reference x (m)"


def overlaid(page) -> bool:
    shown = chart(page, "Cart position x")
    return shown is not None and REFERENCE_X in shown["labels"]


def charted(page) -> bool:
    """Whether the x chart holds a run (so its labels say whether one is overlaid)."""
    shown = chart(page, "Cart position x")
    return shown is not None and shown["points"] > 0


def test_a_kept_run_is_overlaid_ghosted_and_compared_until_cleared_or_the_page_reloaded(tab):
    page = tab.page
    page.get_by_role("button", name="Run").click()
    skip_to_end(page)
    page.get_by_role("button", name="Keep as reference").click()
    page.wait_for_function(
        "() => window.__viserSceneTree?.getState()?.['/track/ghost'] !== undefined"
    )
    expect(page.locator("table").filter(has_text="peak")).to_contain_text("reference")
    until(lambda: overlaid(page))
    assert overlaid(page)
    for title in ("Normal form", "Control force u", "Disturbance", "Adaptive gain"):
        labels = chart(page, title)["labels"]
        assert any(label.startswith("reference") for label in labels), title
    # it survives a preset change and a Run of something else
    choose(page, "Preset", "lqr-baseline")
    page.get_by_role("button", name="Run").click()
    skip_to_end(page)
    assert overlaid(page)
    table = page.locator("table").filter(has_text="peak")
    expect(table).to_contain_text("this run")
    kept, lqr = (simulate({"preset": name}).metrics for name in ("scenario-1", "lqr-baseline"))
    expect(table).to_contain_text(f"{kept.settling_time:.2f} s")  # the kept scenario-1
    expect(table).to_contain_text(f"{lqr.settling_time:.2f} s")  # this LQR run
    ghost = node(page, "/track/ghost")
    assert ghost["position"] is not None
    page.get_by_role("button", name="Clear reference").click()
    until(lambda: charted(page) and not overlaid(page))
    assert not overlaid(page)
    expect(page.locator("table").filter(has_text="peak")).to_have_count(0)
    # a reload forgets the reference
    choose(page, "Preset", "scenario-1")
    page.get_by_role("button", name="Compare with LQR").click()
    until(lambda: overlaid(page))
    assert overlaid(page)
    page.reload()
    wait_ready(page)
    until(lambda: charted(page))  # the new page's charts hold its run, overlaid or not
    assert not overlaid(page)
    assert tab.errors == []
