"""Facts about the convergence view in the browser: log axis, decade table, LQR beside it."""

from __future__ import annotations

from playwright.sync_api import expect

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer.convergence import decade_times
from cartpole_ftc.viewer.ticks import LOG_FLOOR

from .conftest import keep_screenshot
from .support import chart, present, run_on_tab, skip_to_end


def test_the_error_falls_on_a_log_axis_with_tolerance_settling_decades_and_lqr_beside_it(tab):
    page = tab.page
    run_on_tab(page, "Convergence")
    shown = chart(page, "Convergence")
    assert shown["labels"][1:] == ["max(|x − x_ref|, |θ|)", "‖z − z_ref‖", "tolerance", "settled"]
    assert shown["scales"]["e"]["distr"] == 3  # logarithmic
    assert shown["scales"]["e"]["min"] <= 1e-12 and shown["scales"]["e"]["max"] >= 10
    errors = [v for v in shown["data"][1] if present(v)]
    assert min(errors) >= LOG_FLOOR and max(errors) > 0.5
    assert shown["data"][3][0] == 1e-3  # the tolerance line
    expected = run(resolve({"preset": "scenario-1"}))
    settled = [t for t, v in zip(shown["data"][0], shown["data"][4], strict=True) if present(v)]
    assert abs(settled[0] - expected.settling_time) < 0.02
    table = page.locator("table").filter(has_text="error falls")
    for span, seconds in decade_times(expected)[1:4]:
        expect(table).to_contain_text(f"{span}")
        expect(table).to_contain_text(f"{seconds:.2f} s")
    expect(page.get_by_text("times per decade mean finite-time")).to_be_visible()
    ratio = page.get_by_text("Ratio of consecutive decades")
    expect(ratio).to_contain_text("the law's homogeneity predicts 0.70 for ℓ = 1 with γ = 0")
    # compared with LQR, its exponential decades stand beside the finite-time ones
    page.get_by_role("button", name="Compare with LQR").click()
    page.get_by_role("button", name="Run").click()
    skip_to_end(page)
    shown = chart(page, "Convergence")
    assert "reference max(|x − x_ref|, |θ|)" in shown["labels"]
    index = shown["labels"].index("reference max(|x − x_ref|, |θ|)")
    assert shown["dashed"][index]
    lqr = run(resolve({"preset": "lqr-baseline"}))
    table = page.locator("table").filter(has_text="error falls")
    expect(table).to_contain_text("reference")
    expect(table).to_contain_text(f"{decade_times(lqr)[2][1]:.2f} s")
    keep_screenshot(page, "convergence.png")
    assert tab.errors == []
