"""Facts about the presets."""

from __future__ import annotations

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve


def test_the_four_presets_exist():
    assert set(PRESETS) == {"scenario-1", "scenario-2", "paper-gains", "lqr-baseline"}


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_each_preset_reads_well_and_resolves(name):
    preset = PRESETS[name]
    assert preset.name == name and len(preset.title) > 10 and len(preset.description) > 100
    assert resolve({"preset": name}).preset == name


def test_paper_gains_are_the_printed_ones_and_the_description_says_why_they_fail():
    request = resolve({"preset": "paper-gains"})
    assert request.controller.beta == [13.0, 12.0, 11.0, 20.0]
    assert "diverge" in PRESETS["paper-gains"].description
    assert "Routh" in PRESETS["paper-gains"].description
    assert "whatever ℓ" not in PRESETS["paper-gains"].description


def test_scenarios_differ_only_by_the_disturbance():
    one, two = resolve({"preset": "scenario-1"}), resolve({"preset": "scenario-2"})
    assert one.model_dump(exclude={"preset", "disturbance"}) == two.model_dump(
        exclude={"preset", "disturbance"}
    )


def test_lqr_baseline_converges_from_the_chapters_initial_state():
    assert simulate({"preset": "lqr-baseline"}).status == "converged"


# --- the numbers the descriptions quote are their own runs' ---------------------------------


def short(value: float, digits: int) -> str:
    """A number as the texts write it: 9.4e-4, not 9.4e-04."""
    return f"{value:.{digits}e}".replace("e-0", "e-")


def described(name: str) -> str:
    return PRESETS[name].description


def column(result, name: str) -> np.ndarray:
    return np.array(getattr(result.trajectory, name), dtype=float)


def test_scenario_1_quotes_its_settling_time_peak_force_and_excursion():
    m = simulate({"preset": "scenario-1"}).metrics
    text = described("scenario-1")
    assert f"t ≈ {m.settling_time:.1f} s" in text
    assert f"near {round(m.peak_force, -1):.0f} N" in text
    assert f"x ≈ {m.max_cart_excursion:.0f} m" in text
    reached = [d.time is not None for d in m.error_decades]
    assert reached == [True] * 5 + [False] * 3 and "stops it near 1e-5" in text
    seconds = np.diff([d.time for d in m.error_decades[:5]])
    assert seconds[3] > seconds[2] < seconds[1]  # shrinking, then slowed by the sign term
    assert f"from 1e-2 to 1e-4 ({seconds[1]:.1f} s, then {seconds[2]:.1f} s" in text
    no_sign = simulate({"preset": "scenario-1", "controller": {"gamma": 0.0}}).metrics
    last = no_sign.error_decades[-1].time - no_sign.error_decades[-2].time
    assert f"keep shrinking, to {last:.1f} s below 1e-7" in text


def test_scenario_2_quotes_how_little_g_hat_moves_and_how_close_the_state_stays():
    result = simulate({"preset": "scenario-2", "output_period": 0.001})
    t, g_hat = column(result, "t"), column(result, "g_hat")
    error = np.maximum(np.abs(column(result, "x")), np.abs(column(result, "theta")))
    text = described("scenario-2")
    start, end = g_hat[t <= 20.0][-1], g_hat[t <= 35.0][-1]
    assert f"from {start:.5f} to {end:.5f} N (about {short(end - start, 0)} N)" in text
    assert f"within {short(error[t >= 20.0].max(), 1)}" in text


def test_paper_gains_quote_the_first_force_the_failure_time_and_the_unstable_roots():
    result = simulate({"preset": "paper-gains"})
    text = described("paper-gains")
    assert f"about {round(abs(result.trajectory.u[0]), -2):,.0f} N" in text
    assert f"t ≈ {result.t_end:.2f} s" in text
    # The cart–pole's linear-limit polynomial, from its coefficients as the text gives them.
    b1, b2, b3, b4 = result.request.controller.beta
    M, m, l, g = 2.0, 1.0, 0.5, 9.81
    ml = M * l
    coefficients = [1, b4 / ml, (b3 * b4 - (M + m) * g) / ml, g * b2 * b3 * b4 / ml]
    roots = np.roots([*coefficients, g * b1 * b2 * b3 * b4 / ml])
    unstable = roots[roots.real > 0]
    assert len(unstable) == 2
    assert f"{unstable[0].real:.2f} ± {abs(unstable[0].imag):.2f}j" in text
    assert f"{b3 * (b4 - b2):.0f} < {b4 * b1:.0f}" in text


def test_lqr_baseline_quotes_its_decade_time_and_who_reaches_1e_3_first():
    lqr = simulate({"preset": "lqr-baseline"})
    finite = simulate({"preset": "scenario-1"})
    times = [d.time for d in lqr.metrics.error_decades]
    text = described("lqr-baseline")
    assert f"≈ {np.mean(np.diff(times)):.1f} s to fall each decade" in text
    lqr_time, finite_time = lqr.metrics.settling_time, finite.metrics.settling_time
    assert f"t ≈ {lqr_time:.1f} s against scenario 1's {finite_time:.1f} s" in text
    tilted = {"initial_state": {"theta": 1.2}}
    assert "θ0 = 1.2 rad this LQR diverges while scenario 1's law still converges" in text
    assert simulate({"preset": "lqr-baseline", **tilted}).status == "diverged"
    assert simulate({"preset": "scenario-1", **tilted}).status == "converged"
