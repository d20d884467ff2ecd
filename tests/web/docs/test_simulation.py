"""The guide to how the simulation works (web/docs/simulation.md): the settling times it
compares are the simulations'; it has no blocks, and any it gains are held to the rule."""

from __future__ import annotations

import numpy as np

from cartpole_ftc import simulate
from tests.doc_examples import ROOT, Examples
from tests.support.swing_ups import WEAK_CATCH, hanging

GUIDE = ROOT / "web" / "docs" / "simulation.md"
EXAMPLES = Examples(GUIDE)


def test_every_block_is_run_or_listed_as_not_runnable():
    EXAMPLES.assert_claimed()


def test_the_settling_times_it_compares_are_the_simulations():
    """'The LQR reaches 1e-3 first (7.1 s against 15.1 s) … The tuned `scenario-1` gets
    there at 3.6 s, with a 279 N first force against the LQR's 147 N'."""
    text = " ".join(GUIDE.read_text().split())
    lqr, gentle, tuned = (
        simulate({"preset": name}) for name in ("lqr-baseline", "hand-tuned", "scenario-1")
    )
    assert (
        f"reaches 1e-3 first ({lqr.metrics.settling_time:.1f} s against "
        f"{gentle.metrics.settling_time:.1f} s)"
    ) in text
    assert (
        f"`scenario-1` gets there at {tuned.metrics.settling_time:.1f} s, with a "
        f"{abs(tuned.trajectory.u[0]):.0f} N first force against the LQR's "
        f"{lqr.metrics.peak_force:.0f} N"
    ) in text


def test_the_swing_up_reasons_it_quotes_are_the_runs():
    """'For `ip02-swing-up` run for 15 s from exactly hanging … "the swing never brought …"'."""
    text = text_of_guide()
    never, lost = simulate(hanging(0.0)), simulate(hanging(1.0, beta=WEAK_CATCH))
    assert (never.status, lost.status) == ("never_caught", "lost")
    assert f'at rest: "{never.reason}"' in text
    weak = ", ".join(f"{b:g}" for b in WEAK_CATCH)
    assert f'β = ({weak}): "{lost.reason}"' in text


def text_of_guide() -> str:
    return " ".join(GUIDE.read_text().split())


def test_the_lqr_is_ahead_at_every_level_even_of_the_pure_law():
    """'The LQR reaches 1e-3 first … and stays ahead at every level: even against the pure
    law (γ = 0) it reaches 1e-8 at 16.9 s against 21.2 s'."""
    lqr = simulate({"preset": "lqr-baseline"}).metrics.error_decades
    pure = simulate({"preset": "hand-tuned", "controller": {"gamma": 0.0}}).metrics.error_decades
    assert all(a.time < b.time for a, b in zip(lqr, pure, strict=True))
    assert f"1e-8 at {lqr[-1].time:.1f} s against {pure[-1].time:.1f} s" in text_of_guide()
    assert "wins in the tail" not in text_of_guide() and "⚠" not in text_of_guide()


def test_ell_settles_later_with_a_larger_peak_force_and_only_a_smaller_jump():
    """'`hand-tuned` settles at 15.1, 26.8 and 41.2 s for ℓ = 1, 2 and 5 (runs of 80 s …),
    and its peak force rises, 130, 142 and 151 N'."""
    runs = {
        ell: simulate({"preset": "hand-tuned", "duration": 80.0, "controller": {"ell": ell}})
        for ell in (1, 2, 5)
    }
    settled = ", ".join(f"{runs[ell].metrics.settling_time:.1f}" for ell in (1, 2)) + " and "
    settled += f"{runs[5].metrics.settling_time:.1f} s for ℓ = 1, 2 and 5"
    assert f"settles at {settled}" in " ".join(GUIDE.read_text().split())
    longer = simulate({"preset": "hand-tuned", "duration": 120.0, "controller": {"ell": 5}})
    shorter = simulate({"preset": "hand-tuned", "controller": {"ell": 5}})  # 40 s
    assert longer.metrics.settling_time == runs[5].metrics.settling_time
    assert shorter.metrics.settling_time < runs[5].metrics.settling_time - 1.0  # the run's edge
    peaks = [runs[ell].metrics.peak_force for ell in (1, 2, 5)]
    assert peaks[0] < peaks[1] < peaks[2]
    quoted = ", ".join(f"{p:.0f}" for p in peaks[:2]) + f" and {peaks[2]:.0f} N"
    assert f"its peak force rises, {quoted}" in text_of_guide()


def test_g_hat_all_but_stops_once_sigma_reaches_its_floor():
    """'at 0.22, 0.75 and 1.58 N for `hand-tuned` with ℓ = 1, 2 and 5, and 1.25 N for the
    tuned gains'."""
    finals = []
    for ell in (1, 2, 5):
        run = simulate({"preset": "hand-tuned", "duration": 80.0, "controller": {"ell": ell}})
        g_hat = run.trajectory.g_hat
        assert g_hat[-1] - g_hat[len(g_hat) // 2] < 0.01 * g_hat[-1]  # the last 40 s: < 1 %
        finals.append(g_hat[-1])
    tuned = simulate({"preset": "scenario-1"}).metrics.final_g_hat
    quoted = f"{finals[0]:.2f}, {finals[1]:.2f} and {finals[2]:.2f} N"
    assert f"at {quoted} for `hand-tuned` with ℓ = 1, 2 and 5, and {tuned:.2f} N" in (
        text_of_guide()
    )


def test_scenario_2_is_attenuated_mostly_by_the_sign_term():
    """'the error reaches 1.8e-5 in 30–35 s against 4.7e-6 before … with γ = 0 and Ĝ = 0 the
    error is 11 times larger, with Ĝ frozen at 1.24707 N it is the same within 2 %'."""

    def peak(overrides: dict, start: float, stop: float) -> float:
        run = simulate({"preset": "scenario-2", "output_period": 0.001, **overrides})
        t = np.array(run.trajectory.t)
        error = np.maximum(np.abs(run.trajectory.x), np.abs(run.trajectory.theta))
        return float(error[(t >= start) & (t < stop)].max())

    during, before = peak({}, 30.0, 35.0), peak({}, 15.0, 20.0)
    text = text_of_guide()
    assert f"reaches {during:.1e} in 30–35 s against {before:.1e}".replace("e-0", "e-") in text
    bare = peak({"controller": {"gamma": 0.0}}, 30.0, 35.0)
    assert f"Ĝ = 0 the error is {bare / during:.0f} times larger" in text
    frozen = peak({"controller": {"gamma": 0.0, "g_hat0": 1.24707}}, 30.0, 35.0)
    assert abs(frozen / during - 1) < 0.02
    assert "frozen at 1.24707 N it is the same within 2 %" in text
