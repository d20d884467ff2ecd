"""Facts about the Studies tab in the browser: a named study is run and drawn as curves."""

from __future__ import annotations

import pytest
from playwright.sync_api import expect

from cartpole_ftc.analysis.decades import predicted_ratio

from .support import chart, choose, open_tab, present, until
from .test_map_panel import session_of


def drawn(page) -> dict:
    """The study chart once it holds a result."""
    page.wait_for_function(
        "() => [...document.querySelectorAll('.u-title')]"
        ".some(title => title.textContent.includes(' against '))"
    )
    return chart(page, "Study:")


def test_the_decade_ratio_study_draws_its_ratio_beside_the_prediction_for_either_law(app, tab):
    page = tab.page
    open_tab(page, "Studies")
    expect(page.get_by_text("Decade ratio against ℓ").first).to_be_visible()
    page.get_by_role("button", name="Run study").click()
    page.get_by_text("Done in").first.wait_for(timeout=120_000)
    shown = drawn(page)
    assert shown["data"][0] == [1, 2, 3, 4, 5]
    result = session_of(app).studies.result
    assert shown["data"][1] == pytest.approx([p.decade_ratio for p in result.points])
    assert shown["data"][2] == pytest.approx([predicted_ratio(ell) for ell in range(1, 6)])
    assert shown["labels"][1:3] == ["base", "theory"]
    assert all(value < 1 for value in shown["data"][1])  # the pure law: shrinking decades
    # the toggle runs the law as shipped, and another study hides it
    page.get_by_label("Pure law (γ = 0)").uncheck()
    page.get_by_role("button", name="Run study").click()
    until(lambda: all(present(v) and v > 1 for v in drawn(page)["data"][1]), timeout=120)
    shown = drawn(page)
    assert all(present(v) and v > 1 for v in shown["data"][1])  # γ = 1: the decades grow
    assert session_of(app).studies.result.base["controller"]["gamma"] == 1.0
    choose(page, "Study", "margin")
    expect(page.get_by_text("Worst-case settling time against the size")).to_be_visible()
    expect(page.get_by_label("Pure law (γ = 0)")).to_be_hidden()
    assert tab.errors == []
