"""Facts about the method page's text: every number it quotes is re-measured here.

The numbers are computed from fresh runs (and, for the linear limit, from the polynomial's
coefficients as the page writes them), then looked for in the page's text with its tags
removed, so that a change of the method or of a default shows up as a failing sentence.
"""

from __future__ import annotations

import re
from importlib.resources import files

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.analysis.decades import measured_ratio, predicted_ratio
from cartpole_ftc.presets import TUNED_BETA
from cartpole_ftc.schema import MAX_KICK_DURATION, MAX_KICK_FORCE
from cartpole_ftc.viewer import kicks, reference
from cartpole_ftc.viewer.ghost import GHOST_OPACITY
from cartpole_ftc.viewer.plots import REFERENCE_LABEL

DEFAULT_BETA = [0.65, 0.23, 1.26, 97.0]  # the hand-tuned gains, the request's default
CHAPTER = {"controller": {"beta": DEFAULT_BETA}, "duration": 40.0}
SCENARIO_2_WINDOW = {
    "kind": "sine",
    "amplitude": 1.0,
    "frequency": 2.0,
    "t_start": 20.0,
    "t_end": 35.0,
}


@pytest.fixture(scope="module")
def text() -> str:
    """about.html as a reader sees it: tags removed, whitespace collapsed."""
    return plain(files("cartpole_ftc.web").joinpath("about.html").read_text(encoding="utf-8"))


def plain(html: str) -> str:
    """HTML as a reader sees it: tags removed, whitespace collapsed."""
    return " ".join(re.sub(r"<[^>]+>", "", html).split())


@pytest.fixture(scope="module")
def reading() -> list[tuple[str, str]]:
    """Section 9, how to read the page: its (term, description) pairs in order, as text."""
    html = files("cartpole_ftc.web").joinpath("about.html").read_text(encoding="utf-8")
    section = html.split('<section id="reading">')[1].split("</section>")[0]
    pairs = re.findall(r"<dt>(.*?)</dt>\s*<dd>(.*?)</dd>", section, flags=re.DOTALL)
    return [(plain(term), plain(description)) for term, description in pairs]


def column(result, name: str) -> np.ndarray:
    return np.array(getattr(result.trajectory, name), dtype=float)


def error(result) -> np.ndarray:
    return np.maximum(np.abs(column(result, "x")), np.abs(column(result, "theta")))


def listed(values, digits: int = 2) -> str:
    """1.85, 1.93 and 1.96, as the page lists numbers."""
    parts = [f"{v:.{digits}f}" for v in values]
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def decade_times(request: dict) -> np.ndarray:
    times = [d.time for d in simulate(request).metrics.error_decades if d.time is not None]
    return np.diff(times)


def biggest_jump(request: dict) -> float:
    """The largest change of u between consecutive control periods in the first second."""
    result = simulate({**CHAPTER, "duration": 1.0, "output_period": 0.001, **request})
    return float(np.abs(np.diff(column(result, "u"))).max())


def test_the_wrong_explanations_are_gone(text):
    assert "whatever ℓ" not in text
    assert "stay there" not in text
    assert "settles from the end" not in text and "climbs" not in text


def test_time_per_decade_shrinks_for_finite_time_and_is_constant_for_lqr(text):
    finite = decade_times({**CHAPTER, "controller": {"beta": DEFAULT_BETA, "gamma": 0.0}})
    lqr = decade_times({"controller": {"kind": "lqr"}})
    assert f"{listed(finite[:6])} s for the six decades" in text
    assert f"LQR baseline: {listed(lqr[:6])} s" in text


def test_the_floors_and_who_reaches_1e_3_first(text):
    finite, lqr = simulate(CHAPTER), simulate({"controller": {"kind": "lqr"}})
    assert (
        f"at {lqr.metrics.settling_time:.1f} s, before the hand-tuned gains "
        f"({finite.metrics.settling_time:.1f} s)"
    ) in text
    sign_term = simulate({**CHAPTER, "output_period": 0.001})
    tail = column(sign_term, "t") >= 30.0
    assert sign_term.metrics.error_decades[5].time is None  # never stays below 1e-6
    peak = f"{error(sign_term)[tail].max():.0e}".split("e")
    assert f"peaking at about {peak[0]} × 10−{int(peak[1][1:])}" in text
    jumps = np.abs(np.diff(column(sign_term, "u")[tail])).max()
    assert f"alternating by about {jumps:.1f} N" in text
    no_sign = simulate(
        {**CHAPTER, "controller": {"beta": DEFAULT_BETA, "gamma": 0.0}, "output_period": 0.001}
    )
    assert 1e-10 < error(no_sign)[tail].max() < 1e-9 and "floor near 10−9" in text


def test_what_ell_trades(text):
    """Later settling and a larger peak force; only the period-to-period jump falls."""
    long_runs = {**CHAPTER, "duration": 80.0}
    times = [
        simulate({**long_runs, "controller": {"beta": DEFAULT_BETA, "ell": ell}}).metrics
        for ell in (1, 2, 5)
    ]
    s1, s2, s5 = (f"{m.settling_time:.1f}" for m in times)
    assert "in runs of 80 s" in text and "not for a softer force" in text
    assert f"from {s1} s, {s2} s and {s5} s for ℓ = 1, 2 and 5" in text
    p1, p2, p5 = (m.peak_force for m in times)
    assert p1 < p2 < p5 and f"rises, {p1:.0f} N, {p2:.0f} N and {p5:.0f} N" in text
    one, two = biggest_jump({}), biggest_jump({"controller": {"beta": DEFAULT_BETA, "ell": 2}})
    assert f"falls from {one:.1f} N (ℓ = 1) to {two:.1f} N (ℓ = 2)" in text


def test_chattering_is_mostly_the_continuous_term_under_sampling(text):
    with_sign = biggest_jump({})
    without = biggest_jump({"controller": {"beta": DEFAULT_BETA, "gamma": 0.0}})
    faster = biggest_jump({"control_period": 0.0001, "output_period": 0.0001})
    assert (
        f"reaches {with_sign:.1f} N with γ = 1 and still {without:.1f} N with γ = 0, "
        f"and falls to {faster:.1f} N at Ts = 0.1 ms"
    ) in text


def test_the_settling_order_of_the_z(text):
    result = simulate({**CHAPTER, "output_period": 0.001})
    t = column(result, "t")
    last = {i: t[np.flatnonzero(np.abs(column(result, f"z{i}")) > 1e-3)[-1]] for i in range(1, 5)}
    order = sorted(last, key=last.get)
    assert order == [1, 3, 2, 4]
    quoted = ", ".join(f"z{i} {last[i]:.2f} s" for i in order[:-1])
    assert f"{quoted} and z{order[-1]} {last[order[-1]]:.2f} s" in text


def times_ten(value: float) -> str:
    """1.8 × 10−5, as the page writes 1.8e-5 (tags removed)."""
    mantissa, exponent = f"{value:.1e}".split("e")
    return f"{mantissa} × 10−{int(exponent[1:])}"


@pytest.mark.parametrize("beta", [TUNED_BETA, DEFAULT_BETA], ids=["scenario-2", "hand-tuned"])
def test_g_hat_barely_moves_under_the_disturbance(text, beta):
    disturbed = {"controller": {"beta": beta}, "disturbance": SCENARIO_2_WINDOW}
    result = simulate({**CHAPTER, **disturbed, "output_period": 0.001})
    t, g_hat = column(result, "t"), column(result, "g_hat")
    assert f"from {g_hat[t <= 20][-1]:.5f} to {g_hat[t <= 35][-1]:.5f} N" in text
    if beta == DEFAULT_BETA:
        assert f"stays within {times_ten(error(result)[t >= 20.0].max())}" in text


def test_the_disturbance_is_attenuated_not_rejected_mostly_by_the_sign_term(text):
    assert "rejects" not in text
    disturbed = {"controller": {"beta": TUNED_BETA}, "disturbance": SCENARIO_2_WINDOW}
    result = simulate({**CHAPTER, **disturbed, "output_period": 0.001})
    t, e = column(result, "t"), error(result)
    during, before = e[(t >= 30) & (t < 35)].max(), e[(t >= 15) & (t < 20)].max()
    assert during > 3 * before
    assert f"reaching {times_ten(during)} in 30–35 s against {times_ten(before)} before" in text
    assert column(result, "g_hat")[t <= 20][-1] > SCENARIO_2_WINDOW["amplitude"]
    bare = {"controller": {"beta": TUNED_BETA, "gamma": 0.0}, "disturbance": SCENARIO_2_WINDOW}
    bare_run = simulate({**CHAPTER, **bare, "output_period": 0.001})
    larger = error(bare_run)[(t >= 30) & (t < 35)].max() / during
    assert f"the error is {larger:.0f} times larger" in text


def test_g_hat_all_but_stops_at_sigmas_floor_instead_of_dominating(text):
    assert "dominates" not in text
    finals = [
        simulate(
            {**CHAPTER, "duration": 80.0, "controller": {"beta": DEFAULT_BETA, "ell": ell}}
        ).metrics.final_g_hat
        for ell in (1, 2, 5)
    ]
    tuned = simulate({"preset": "scenario-1"}).metrics.final_g_hat
    quoted = f"at {finals[0]:.2f} N, {finals[1]:.2f} N and {finals[2]:.2f} N"
    assert f"{quoted} for the hand-tuned gains with ℓ = 1, 2 and 5, and {tuned:.2f} N" in text


def test_the_lqr_is_ahead_at_every_level_and_the_decade_ratio_marks_finite_time(text):
    assert "wins in the tail" not in text and "overtakes" not in text
    lqr = simulate({"controller": {"kind": "lqr"}}).metrics.error_decades
    pure = simulate({**CHAPTER, "controller": {"beta": DEFAULT_BETA, "gamma": 0.0}})
    pure_decades = pure.metrics.error_decades
    assert all(a.time < b.time for a, b in zip(lqr, pure_decades, strict=True))
    assert f"10−8 at {lqr[-1].time:.1f} s against {pure_decades[-1].time:.1f} s" in text
    predicted = ", ".join(f"{predicted_ratio(ell):.2f}" for ell in (1, 2)) + " and "
    assert f"predicts 10−2/(4ℓn − 3), {predicted}{predicted_ratio(5):.2f}" in text
    pure_law = {"beta": DEFAULT_BETA, "gamma": 0.0}
    measured = [
        measured_ratio(
            simulate({**CHAPTER, "duration": 120.0, "controller": {**pure_law, "ell": ell}}).metrics
        )
        for ell in (1, 2, 5)
    ]
    assert f"measure {measured[0]:.2f}, {measured[1]:.2f} and {measured[2]:.2f}" in text


def test_the_tuned_gains_settle_first(text):
    tuned = simulate({"preset": "scenario-1"})
    assert tuned.request.controller.beta == TUNED_BETA
    assert "β = (" + ", ".join(f"{b:g}" for b in TUNED_BETA) + ")" in text
    metrics = tuned.metrics
    assert f"it settles at {metrics.settling_time:.1f} s" in text
    assert f"the cart out {metrics.max_cart_excursion:.1f} m" in text
    assert f"a first force of {abs(tuned.trajectory.u[0]):.0f} N" in text
    assert f"get there first, at {metrics.settling_time:.1f} s, with a peak force of" in text
    lqr = simulate({"preset": "lqr-baseline"}).metrics.peak_force
    assert f"{metrics.peak_force:.0f} N against the LQR's {lqr:.0f} N" in text
    slow = linear_limit_roots(TUNED_BETA)[2]
    assert (
        f"−{-slow.real:.2f} ± {abs(slow.imag):.2f}j (time constant {-1 / slow.real:.2f} s" in text
    )


def linear_limit_roots(beta, M=2.0, m=1.0, l=0.5, g=9.81) -> np.ndarray:
    """The polynomial as the page writes it, sorted by real part."""
    b1, b2, b3, b4 = beta
    ml = M * l
    coefficients = [1, b4 / ml, (b3 * b4 - (M + m) * g) / ml, g * b2 * b3 * b4 / ml]
    return np.sort_complex(np.roots([*coefficients, g * b1 * b2 * b3 * b4 / ml]))


def test_the_cart_poles_linear_limit_roots(text):
    printed = linear_limit_roots([13, 12, 11, 20])
    assert f"−{-printed[0].real:.2f}, −{-printed[1].real:.2f} and" in text
    assert f"{printed[2].real:.2f} ± {abs(printed[2].imag):.2f}j" in text
    default = linear_limit_roots(DEFAULT_BETA)
    assert (
        f"gives −{-default[0].real:.2f}, −{-default[1].real:.3f} and "
        f"−{-default[2].real:.2f} ± {abs(default[2].imag):.3f}j, all stable"
    ) in text
    passing = linear_limit_roots([1, 1, 3, 20])
    assert f"unstable pair {passing[2].real:.3f} ± {abs(passing[2].imag):.2f}j" in text


def test_a_linear_limit_is_a_guide_for_large_ell_only(text):
    near = {"x": 0.01, "theta": 0.0}
    outcomes = {
        ell: simulate(
            {"controller": {"beta": [1, 1, 3, 20], "ell": ell}, "initial_state": near}
        ).status
        for ell in (1, 5, 50)
    }
    assert outcomes == {1: "converged", 5: "diverged", 50: "diverged"}
    assert "converges with ℓ = 1 and diverges with ℓ = 5 and ℓ = 50" in text


def test_the_errata_include_the_lyapunov_sign_and_the_missing_factor(text):
    assert "(8.70)" in text and "V̇ ≤ −μVα" in text
    assert "(8.17) and (8.21)" in text


def test_the_reference_run_and_the_kicks_follow_the_preview_in_the_reading_guide(reading):
    terms = [term for term, _ in reading]
    after = terms.index("Preview") + 1
    assert terms[after : after + 2] == ["Reference run", "Kicks"]
    assert len(set(terms)) == len(terms)


def test_the_reference_run_is_described_with_the_pages_own_labels(reading):
    text = dict(reading)["Reference run"]
    for label in (reference.FOLDER, reference.KEEP, reference.COMPARE_LQR, reference.CLEAR):
        assert label in text
    assert f"under the {reference.LQR_PRESET} controller" in text
    assert f"named “{REFERENCE_LABEL} …” in the legend" in text
    assert f"translucent grey ghost cart–pole labelled “{REFERENCE_LABEL}”" in text
    assert 0 < GHOST_OPACITY < 1
    *first, last = reference.METRICS
    assert ", ".join(first) + " and " + last in text
    assert "survives preset changes, edits and Run, and goes on Clear reference, reload" in text


def test_the_kicks_are_described_with_the_pages_own_labels_keys_and_defaults(reading):
    text = dict(reading)["Kicks"]
    for label in (kicks.LEFT, kicks.RIGHT, kicks.GROUP, kicks.FORCE, kicks.LENGTH, kicks.CLEAR):
        assert label in text
    assert (
        f"{kicks.DEFAULT_FORCE:g} N for {kicks.DEFAULT_DURATION:g} s at first, "
        f"up to {MAX_KICK_FORCE:g} N and {MAX_KICK_DURATION:g} s"
    ) in text
    script = files("cartpole_ftc.web").joinpath("page.js").read_text(encoding="utf-8")
    for key, label in (("ArrowLeft", kicks.LEFT), ("ArrowRight", kicks.RIGHT)):
        assert f'{key}: () => button("{label}")' in script  # the keys press those buttons
    assert "the ← and → keys" in text
    assert "its kicks field" in text and "an exported run replays exactly" in text


def table_rows(html: str, section: str) -> list[list[str]]:
    """The cells of every row of the tables in ``<section id=section>``, as text."""
    body = html.split(f'<section id="{section}">')[1].split("</section>")[0]
    rows = re.findall(r"<tr>(.*?)</tr>", body, flags=re.DOTALL)
    return [[plain(c) for c in re.findall(r"<t[hd]>(.*?)</t[hd]>", row)] for row in rows]


def markdown_rows(lines: list[str]) -> list[list[str]]:
    """The cells of a markdown table's rows, its rule left out and code marks removed."""
    return [
        [cell.strip().replace("`", "") for cell in line.strip("|").split("|")]
        for line in lines
        if not line.startswith("|---")
    ]


def test_the_rig_section_shows_the_benchmark_s_tables_and_says_where_the_law_loses(text):
    from tests.benchmarks.rig_table import bench_rows, floor_rows

    html = files("cartpole_ftc.web").joinpath("about.html").read_text(encoding="utf-8")
    assert table_rows(html, "rig") == markdown_rows(bench_rows()) + markdown_rows(floor_rows())
    assert "The finite-time law loses on every count but the track" in text
    assert "a limit cycle of about 5 Hz even on the true state" in text  # measured in test_readme


# --- section 12: the inertia-wheel pendulum ---------------------------------------------


def wheel_corners(preset: str) -> list:
    from cartpole_ftc.systems.inertia_wheel.schema import KIT_PENDULUM_INERTIA, KIT_WHEEL_INERTIA

    model = {"pendulum_inertia": KIT_PENDULUM_INERTIA, "wheel_inertia": KIT_WHEEL_INERTIA}
    return [
        simulate(
            {
                "preset": preset,
                "plant": {
                    "pendulum_inertia": a * KIT_PENDULUM_INERTIA,
                    "wheel_inertia": b * KIT_WHEEL_INERTIA,
                },
                "model": model,
            }
        ).metrics
        for a in (0.8, 1.2)
        for b in (0.8, 1.2)
    ]


@pytest.mark.parametrize(("preset", "law"), [("wheel-catch", "finite-time"), ("wheel-lqr", "LQR")])
def test_the_wheels_table_quotes_its_runs(text, preset, law):
    m = simulate({"preset": preset}).metrics
    worst = max(wheel_corners(preset), key=lambda c: c.settling_time)
    fastest = max(c.max_cart_excursion for c in wheel_corners(preset))
    row = (  # the table's cells, as the text runs them together
        f"{law} ({preset}){m.settling_time:.2f} s{m.peak_force:.2f} N·m"
        f"{m.max_cart_excursion:.0f} rad/s{worst.settling_time:.2f} s, {fastest:.0f} rad/s"
    )
    assert row in text


def test_the_wheels_decades_shrink_under_the_finite_time_law_and_not_under_lqr(text):
    lqr = [d.time for d in simulate({"preset": "wheel-lqr"}).metrics.error_decades]
    finite = simulate({"preset": "wheel-catch", "controller": {"gamma": 0.0}}).metrics
    times = [d.time for d in finite.error_decades]
    assert f"same {np.diff(lqr).mean():.2f} s to fall each decade" in text
    assert f"not steadily: {listed(np.diff(times))} s" in text
    assert f"reaches at {times[-1]:.2f} s against the LQR's {lqr[-1]:.2f} s" in text
    assert all(f < q for f, q in zip(times, lqr, strict=True))  # ahead at every level
