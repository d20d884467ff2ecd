"""Facts about the presets."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.analysis.robust import Limits, case_overrides, score
from cartpole_ftc.batch import BatchRequest, apply_overrides, evaluate
from cartpole_ftc.presets import (
    BENCH_TOLERANCE,
    CARTPOLE_PRESETS,
    HAND_TUNED_BETA,
    IP02_BETA,
    PRESETS,
    TUNED_BETA,
)
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import DEFAULT_BETA
from cartpole_ftc.simulator import run
from tests.doc_examples import ROOT
from tests.support.swing_ups import FIXED_TARGET_SWING

NAMES = {"scenario-1", "scenario-2", "hand-tuned", "paper-gains", "lqr-baseline"}
BENCHES = {"ip02", "ip02-lqr", "chapter-bench"}
SWING_UPS = {"ip02-swing-up", "ip02-swing-up-lqr", "chapter-swing-up"}
WHEELS = {"wheel-catch", "wheel-kicked", "wheel-mismatch", "wheel-lqr"}


def test_the_fifteen_presets_exist_eleven_of_them_the_pages():
    assert set(PRESETS) == NAMES | BENCHES | SWING_UPS | WHEELS
    assert set(CARTPOLE_PRESETS) == NAMES | BENCHES | SWING_UPS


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


def test_scenarios_differ_only_by_the_disturbance_and_hand_tuned_only_by_the_gains():
    one, two = resolve({"preset": "scenario-1"}), resolve({"preset": "scenario-2"})
    assert one.model_dump(exclude={"preset", "disturbance"}) == two.model_dump(
        exclude={"preset", "disturbance"}
    )
    hand = resolve({"preset": "hand-tuned"})
    assert one.controller.beta == TUNED_BETA and hand.controller.beta == HAND_TUNED_BETA
    assert list(DEFAULT_BETA) == HAND_TUNED_BETA  # a request without gains gets these
    same = {"preset", "controller"}
    assert one.model_dump(exclude=same) == hand.model_dump(exclude=same)
    assert one.controller.model_dump(exclude={"beta"}) == hand.controller.model_dump(
        exclude={"beta"}
    )


def worst_cases(preset: str, beta: list[float]) -> list[tuple[float | None, float]]:
    """(settling time or None, violation) on each of the tuner's default cases (the 8 ±20 %
    corners of M, m and l, the model nominal, the preset's disturbance)."""
    base = resolve({"preset": preset, "controller": {"beta": beta}})
    scored = []
    for overrides in case_overrides(base, 0.2):
        request = resolve(apply_overrides(base.model_dump(), overrides))
        scored.append(score(run(request), request, "settling_time", Limits()))
    return scored


@pytest.mark.parametrize("preset", ["scenario-1", "scenario-2"])
def test_the_tuned_gains_beat_the_hand_tuned_ones_on_every_default_case(preset):
    tuned, hand = worst_cases(preset, TUNED_BETA), worst_cases(preset, HAND_TUNED_BETA)
    assert all(violation == 0 for _, violation in tuned + hand)  # feasible, both
    assert all(t < h for (t, _), (h, _) in zip(tuned, hand, strict=True))
    assert max(t for t, _ in tuned) < 4.0 < 14.0 < min(h for h, _ in hand)
    worst = f"{max(t for t, _ in tuned):.2f} s in the worst ±20 % corner"
    assert worst in described("scenario-1")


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


def test_scenario_1_quotes_its_gains_settling_time_first_force_and_excursion():
    result = simulate({"preset": "scenario-1", "output_period": 0.001})
    m, text = result.metrics, described("scenario-1")
    assert "β = (" + ", ".join(f"{b:g}" for b in TUNED_BETA) + ")" in text
    assert "`cartpole-ftc tune --preset hand-tuned --budget 3000 --seed 0`" in text
    u, t, x = column(result, "u"), column(result, "t"), column(result, "x")
    assert abs(u[0]) == pytest.approx(m.peak_force)
    assert f"its largest, {m.peak_force:.0f} N" in text
    out = f"x ≈ {m.max_cart_excursion:.1f} m within {np.ceil(t[np.argmax(np.abs(x))] * 10) / 10} s"
    assert out in text
    assert f"to {column(result, 'theta').min():.2f} rad" in text.replace("−", "-")
    assert f"from t ≈ {m.settling_time:.1f} s" in text
    lqr = simulate({"preset": "lqr-baseline"}).metrics.settling_time
    assert f"before the LQR baseline ({lqr:.1f} s)" in text
    hand = simulate({"preset": "hand-tuned"}).metrics
    assert f"settle in {hand.settling_time:.1f} s with half the peak" in text
    assert f"({round(hand.peak_force, -1):.0f} N)" in text
    times = [d.time for d in m.error_decades]
    assert times[5:] == [None] * 3 and "stops the fall, below 1e-5" in text
    seconds = np.diff(times[:5])
    assert f"from {seconds[0]:.2f} s (1e-1 to 1e-2) to {seconds[3]:.2f} s (1e-4 to 1e-5)" in text
    assert f"({seconds[1]:.2f} s, then {seconds[2]:.2f} s, in between)" in text


def test_hand_tuned_quotes_its_settling_time_peak_force_and_excursion():
    m = simulate({"preset": "hand-tuned"}).metrics
    text = described("hand-tuned")
    assert f"t ≈ {m.settling_time:.1f} s" in text
    assert f"near {round(m.peak_force, -1):.0f} N" in text
    assert f"x ≈ {m.max_cart_excursion:.0f} m" in text
    reached = [d.time is not None for d in m.error_decades]
    assert reached == [True] * 5 + [False] * 3 and "stops it near 1e-5" in text
    seconds = np.diff([d.time for d in m.error_decades[:5]])
    assert seconds[3] > seconds[2] < seconds[1]  # shrinking, then slowed by the sign term
    assert f"from 1e-2 to 1e-4 ({seconds[1]:.1f} s, then {seconds[2]:.1f} s" in text
    no_sign = simulate({"preset": "hand-tuned", "controller": {"gamma": 0.0}}).metrics
    last = no_sign.error_decades[-1].time - no_sign.error_decades[-2].time
    assert f"keep shrinking, to {last:.1f} s below 1e-7" in text
    worst = max(t for t, _ in worst_cases("scenario-1", HAND_TUNED_BETA))
    assert f"({worst:.1f} s in the worst ±20 % corner)" in text


def band_max(result, start: float, stop: float) -> float:
    """The largest max(|x|, |θ|) of the samples in start ≤ t < stop (s)."""
    t = column(result, "t")
    error = np.maximum(np.abs(column(result, "x")), np.abs(column(result, "theta")))
    return float(error[(t >= start) & (t < stop)].max())


def amplitude_at(result, frequency: float, start: float, stop: float) -> float:
    """The amplitude (m) of the cart's motion at ``frequency`` (rad/s) in start ≤ t < stop."""
    t, x = column(result, "t"), column(result, "x")
    window = (t >= start) & (t < stop)
    t, x = t[window], x[window] - x[window].mean()
    return float(2 * abs(np.trapezoid(x * np.exp(-1j * frequency * t), t)) / (t[-1] - t[0]))


def test_scenario_2_attenuates_the_disturbance_and_does_not_reject_it():
    """A 2 rad/s response persists while the disturbance acts, most of it held down by Ĝ."""
    fine = {"preset": "scenario-2", "output_period": 0.001}
    result = simulate(fine)
    text = described("scenario-2")
    assert "rejects" not in text and "attenuates it; it does not reject it" in text
    before, during = band_max(result, 15.0, 20.0), band_max(result, 30.0, 35.0)
    assert during > 3 * before
    assert f"reaching {short(during, 1)} in 30–35 s against {short(before, 1)} in 15–20 s" in text
    moving, still = amplitude_at(result, 2.0, 30.0, 35.0), amplitude_at(result, 2.0, 15.0, 20.0)
    assert moving > 30 * still
    assert f"at 2 rad/s: {short(moving, 1)} m against {short(still, 1)} m" in text
    t, g_hat = column(result, "t"), column(result, "g_hat")
    start, end = g_hat[t <= 20.0][-1], g_hat[t <= 35.0][-1]
    assert start > 1.0  # above the disturbance's amplitude before it starts
    assert f"Ĝ is already {start:.2f} N when the disturbance starts, above its 1 N" in text
    assert f"from {start:.5f} to {end:.5f} N (about {short(end - start, 1)} N)" in text
    bare = simulate({**fine, "controller": {"gamma": 0.0}})
    assert f"is {band_max(bare, 30.0, 35.0) / during:.0f} times larger" in text
    frozen = simulate({**fine, "controller": {"gamma": 0.0, "g_hat0": round(start, 5)}})
    assert band_max(frozen, 30.0, 35.0) == pytest.approx(during, rel=0.02)
    assert f"g_hat0 = {start:.5f} N) it is the preset's, within 2 %" in text


def test_scenario_2_with_the_hand_tuned_gains_stays_within_what_it_says():
    hand = {"preset": "scenario-2", "controller": {"beta": HAND_TUNED_BETA}, "output_period": 0.001}
    result = simulate(hand)
    assert f"stays within {short(band_max(result, 20.0, 40.01), 1)} throughout 20–40 s" in (
        described("scenario-2")
    )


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
    hand = simulate({"preset": "hand-tuned"}).metrics
    tuned = simulate({"preset": "scenario-1"}).metrics
    times = [d.time for d in lqr.metrics.error_decades]
    text = described("lqr-baseline")
    assert f"≈ {np.mean(np.diff(times)):.1f} s to fall each decade" in text
    lqr_time = lqr.metrics.settling_time
    assert f"(t ≈ {lqr_time:.1f} s against {hand.settling_time:.1f} s)" in text
    assert "win in the tail" not in text
    pure = simulate({"preset": "hand-tuned", "controller": {"gamma": 0.0}}).metrics
    assert all(
        ahead.time < behind.time
        for ahead, behind in zip(lqr.metrics.error_decades, pure.error_decades, strict=True)
    )
    last = f"{lqr.metrics.error_decades[-1].time:.1f} s against {pure.error_decades[-1].time:.1f} s"
    assert f"every level down to 1e-8 ({last})" in text
    assert hand.error_decades[5].time is None and "never stays below 1e-6" in text
    assert f"reach 1e-3 first ({tuned.settling_time:.1f} s)" in text
    assert tuned.peak_force > 1.8 * lqr.metrics.peak_force and "twice the LQR's peak" in text
    tilted = {"initial_state": {"theta": 1.2}}
    assert "θ0 = 1.2 rad this LQR diverges while the hand-tuned law still converges" in text
    assert simulate({"preset": "lqr-baseline", **tilted}).status == "diverged"
    assert simulate({"preset": "hand-tuned", **tilted}).status == "converged"


# --- the benches ----------------------------------------------------------------------------

# Quanser's lab files: gearbox ratio, rotor inertia kg·m², pinion radius m, armature Ω, and
# the torque and back-EMF constants.
K_G, J_M, R_MP, R_M, K_T = 3.71, 3.9e-7, 6.35e-3, 2.6, 7.67e-3


def test_ip02_is_quansers_rig_with_the_numbers_of_its_lab_files():
    request = resolve({"preset": "ip02"})
    p, rig = request.plant, request.rig
    assert p.cart_mass == pytest.approx(0.94 + K_G**2 * J_M / R_MP**2, abs=5e-5)
    assert (p.pole_mass, p.pole_length, p.pole_inertia) == (0.230, 0.3302, 7.88e-3)
    assert p.pole_inertia == pytest.approx(0.230 * 0.6413**2 / 12, rel=1e-3)  # m L²/12
    assert (p.cart_friction, p.pivot_friction, p.cart_coulomb) == (5.4, 0.0024, 0.0)
    motor = rig.actuator
    # F = K_g K_t (V r − K_g K_m ẋ)/(R_m r²), K_m = K_t, efficiencies 1: as rounded, 1.72 and 7.7
    assert motor.force_per_volt == pytest.approx(K_G * K_T / (R_M * R_MP), rel=5e-3)
    assert motor.back_emf == pytest.approx(K_G**2 * K_T**2 / (R_M * R_MP**2), rel=5e-3)
    assert motor.voltage_limit == 10.0 and rig.track.half_length == 0.35
    assert rig.angle_limit == pytest.approx(np.radians(20))
    sensors = rig.sensors
    assert sensors.cart_resolution == 22.75e-6 and sensors.angle_resolution == 2 * np.pi / 4096
    assert (sensors.velocity.cutoff, sensors.velocity.damping) == (10.0, 0.9)
    assert request.control_period == 0.002 and request.settling_tolerance == 5e-3
    assert request.initial_state.theta == 0.1 and request.initial_state.x == 0.0
    text = described("ip02")
    assert all(name in text for name in ("config_ip02.m", "config_sp.m", "setup_ip02_sip.m"))
    assert "0.133 kg" in text and "uncertainty" in text
    assert resolve({"preset": "ip02-lqr"}).model_dump(exclude={"preset", "controller"}) == (
        request.model_dump(exclude={"preset", "controller"})
    )


def bench_metrics(name: str):
    m = simulate({"preset": name}).metrics
    return m, m.steady_rms


def test_ip02_settles_without_tripping_and_says_where_it_loses_to_the_lqr():
    result = simulate({"preset": "ip02"})
    (m, rms), (lqr, lqr_rms) = bench_metrics("ip02"), bench_metrics("ip02-lqr")
    assert result.status == "converged" and result.request.controller.kind == "api"
    text = described("ip02")
    assert "β = (" + ", ".join(f"{b:g}" for b in result.request.controller.beta) + ")" in text
    assert f"at t ≈ {m.settling_time:.2f} s without tripping" in text
    assert f"reaching the motor's {m.peak_force:.1f} N" in text
    # "it loses on every count but one": every one of them, measured
    assert lqr.settling_time < m.settling_time and lqr.peak_force < m.peak_force
    assert lqr.saturation == 0.0 < m.saturation
    assert lqr.chatter < m.chatter and lqr_rms.theta < rms.theta and lqr_rms.x < rms.x
    assert f"({lqr.settling_time:.2f} s) with less force ({lqr.peak_force:.1f} N)" in text
    assert f"this law: {100 * m.saturation:.1f} % of the periods at 10 V" in text
    assert f"jumps {m.chatter:.2f} N RMS" in text and f"the LQR's {lqr.chatter:.2f} N" in text
    assert f"{rms.theta * 1e3:.2f} mrad, about one count, against {lqr_rms.theta * 1e3:.2f}" in text
    assert f"the cart's {rms.x * 1e3:.2f} mm against {lqr_rms.x * 1e3:.2f}" in text
    count = 2 * np.pi / 4096
    assert 0.5 < rms.theta / count < 1.5 and BENCH_TOLERANCE / count == pytest.approx(3, abs=0.3)
    # the error never stays below 1e-3: the encoders' floor
    assert [d.time for d in m.error_decades][2:] == [None] * 6
    assert lqr.error_decades[2].time > 0.9 * 40.0 and lqr.error_decades[3].time is None


STARTS = {
    "initial_state.x": [-0.2, -0.1, 0.0, 0.1, 0.2],
    "initial_state.theta": [-0.2, -0.1, 0.05, 0.1, 0.2],
}


def test_ip02_quotes_how_often_each_controller_trips_from_25_starts():
    outcomes = {
        name: Counter(
            run.status for run in evaluate(BatchRequest(base={"preset": name}, grid=STARTS)).runs
        )
        for name in ("ip02", "ip02-lqr")
    }
    api, lqr = outcomes["ip02"], outcomes["ip02-lqr"]
    assert set(api) == set(lqr) == {"converged", "tripped"}
    assert api["tripped"] < lqr["tripped"]
    text = described("ip02")
    assert f"it trips from {api['tripped']}, the LQR from {lqr['tripped']}, and both settle" in text


def test_ip02_carries_an_assignment_its_gains_pass_and_scenario_1_s_fail_as_quoted():
    request = resolve({"preset": "ip02"})
    assert [g.text() for g in request.goals] == [
        "settling_time < 2",
        "saturation < 0.1",
        "max_cart_excursion <= 0.3",
    ]
    assert resolve({"preset": "ip02-lqr"}).goals == request.goals
    for name in ("ip02", "ip02-lqr"):
        assert all(goal.passed for goal in simulate({"preset": name}).goals)
    mine = simulate({"preset": "ip02"}).metrics
    text = described("ip02")
    assert "less than 10 % of the periods" in text
    passed = f"({100 * mine.saturation:.1f} %, {mine.max_cart_excursion:.3f} m)"
    assert f"These gains pass it {passed}" in text
    theirs = simulate({"preset": "ip02", "controller": {"beta": TUNED_BETA}})
    assert [goal.passed for goal in theirs.goals] == [False, False, True]
    m = theirs.metrics
    assert f"at the limit in {100 * m.saturation:.1f} % of the periods" in text
    assert f"settled only at {m.settling_time:.2f} s" in text


def test_ip02_lqr_quotes_its_run_its_weights_and_a_band_of_two_counts():
    lqr, rms = bench_metrics("ip02-lqr")
    text = described("ip02-lqr")
    weights = resolve({"preset": "ip02-lqr"}).controller
    assert f"Q = diag({', '.join(f'{w:g}' for w in weights.q)}), R = {weights.r:g}" in text
    assert f"at t ≈ {lqr.settling_time:.2f} s with at most {lqr.peak_force:.1f} N" in text
    assert lqr.saturation == 0.0 and "never at the motor's limit" in text
    assert f"jumps {lqr.chatter:.2f} N" in text and f"angle is {rms.theta * 1e3:.2f} mrad" in text
    narrow = {"settling_tolerance": 3e-3}
    tight = simulate({"preset": "ip02-lqr", **narrow}).metrics.settling_time
    loose = simulate({"preset": "ip02", **narrow}).metrics.settling_time
    assert f"within 3e-3 (two counts) at {tight:.2f} s" in text
    assert f"leaves that band until t ≈ {loose:.1f} s" in text and loose > 30.0
    baseline = simulate({"preset": "ip02", "controller": {"kind": "lqr"}}).metrics
    assert f"slower ({baseline.settling_time:.2f} s)" in text
    assert f"gentler ({baseline.peak_force:.1f} N)" in text


def test_chapter_bench_quotes_its_limit_cycle_and_what_ends_it():
    result = simulate({"preset": "chapter-bench"})
    m, rms = result.metrics, result.metrics.steady_rms
    request = result.request
    assert request.plant.cart_mass == 2.0 and request.rig.track.half_length == 0.5
    assert (
        request.rig.actuator.limit == 30.0
        and request.rig.sensors == resolve({"preset": "ip02"}).rig.sensors
    )
    assert request.controller.beta == TUNED_BETA and result.status == "completed"
    text = described("chapter-bench")
    ideal = simulate({"preset": "chapter-bench", "rig": None}).metrics
    assert f"settle here in {ideal.settling_time:.2f} s on the ideal bench" in text
    assert f"(asking {ideal.peak_force:.0f} N)" in text
    assert f"limit cycle of {rms.theta * 1e3:.2f} mrad RMS" in text
    assert f"the cart of {rms.x * 1e3:.1f} mm" in text
    assert f"jumping {m.chatter:.2f} N RMS" in text
    assert f"30 N limit in {100 * m.saturation:.1f} % of the periods" in text
    exact = {"rig": {"sensors": {"velocity": {"kind": "exact"}}}}
    settled = simulate({"preset": "chapter-bench", **exact}).metrics.settling_time
    assert f"the same gains settle at {settled:.2f} s" in text
    lqr = simulate({"preset": "chapter-bench", "controller": {"kind": "lqr"}}).metrics
    assert f"settles at {lqr.settling_time:.2f} s with {lqr.peak_force:.1f} N" in text
    assert f"and {lqr.steady_rms.theta * 1e3:.2f} mrad RMS" in text


@pytest.mark.parametrize("name", ["ip02-swing-up", "ip02-swing-up-lqr"])
def test_the_ip02_swing_ups_swing_up_catch_and_settle_within_a_minute_on_the_track(name):
    result = simulate({"preset": name})
    m, request = result.metrics, result.request
    assert request.plant == resolve({"preset": "ip02"}).plant
    assert request.rig.angle_limit is None and request.rig.track.half_length == 0.35
    assert request.initial_state.theta == pytest.approx(np.pi - 2 * np.pi / 4096)
    assert result.status == "converged" and (m.catches, m.losses) == (1, 0)
    assert m.swing_up_time < m.settling_time < 60.0
    assert m.max_cart_excursion < 0.3 and m.saturation < 0.01
    text = described(name)
    assert (
        f"catches at {'the same ' if name.endswith('lqr') else ''}t ≈ {m.swing_up_time:.2f} s"
        in text
    )
    assert f"within 5e-3 at t ≈ {m.settling_time:.2f} s" in text


def test_the_ip02_swing_up_quotes_its_run_and_the_lqr_its_lead():
    api = simulate({"preset": "ip02-swing-up"}).metrics
    lqr = simulate({"preset": "ip02-swing-up-lqr"}).metrics
    text, lqr_text = described("ip02-swing-up"), described("ip02-swing-up-lqr")
    assert f"the cart within {api.max_cart_excursion:.2f} m" in text
    assert f"the force at most {api.peak_force:.1f} N" in text
    assert f"limit in {100 * api.saturation:.2f} % of the periods" in text
    assert f"with at most {lqr.peak_force:.1f} N" in lqr_text
    assert f"limit in {100 * lqr.saturation:.2f} % of the periods" in lqr_text
    after = api.settling_time - api.last_catch_time
    assert f"the finite-time law's {after:.2f} s" in lqr_text
    lqr_after = lqr.settling_time - lqr.last_catch_time
    assert f"{lqr_after:.2f} s after the catch" in lqr_text and lqr_after < after


def _corners(request: dict) -> list:
    """The runs of ``request`` on the eight ±20 % corners of M, m and l, the model nominal."""
    resolved = resolve(request)
    full = resolved.model_dump(mode="json")
    return [simulate({**full, **case}) for case in case_overrides(resolved, 0.2)]


def test_every_corner_of_the_ip02_swing_up_is_swung_up_caught_and_settled_on_the_track():
    runs = _corners({"preset": "ip02-swing-up"})
    assert [run.status for run in runs] == ["converged"] * 8
    assert all((run.metrics.catches, run.metrics.losses) == (1, 0) for run in runs)
    assert max(run.metrics.max_cart_excursion for run in runs) < 0.32
    assert max(run.metrics.saturation for run in runs) < 0.005
    assert max(run.metrics.peak_force for run in runs) < 17.2  # the motor's stall force
    text = described("ip02-swing-up")
    caught = max(run.metrics.swing_up_time for run in runs)
    settled = max(run.metrics.settling_time for run in runs)
    assert (
        f"every corner is caught by t ≈ {caught:.1f} s and settles by t ≈ {settled:.1f} s" in text
    )


def test_the_rising_target_is_what_catches_every_corner_and_the_fixed_one_did_not():
    # The swing alone, caught by the balance lab's gains: the climbing target brings every
    # corner's pole to the catch and the catch holds it on the track; a fixed target through
    # the nominal model never brings the heavier poles up.
    catch = {"controller": {"catch": {"beta": IP02_BETA}}}
    rising = _corners({"preset": "ip02-swing-up", **catch})
    assert all(run.metrics.catches == 1 and run.status == "converged" for run in rising)
    assert max(run.metrics.max_cart_excursion for run in rising) < 0.32
    fixed_swing = {"controller": {"swing": FIXED_TARGET_SWING, "catch": {"beta": IP02_BETA}}}
    fixed = _corners({"preset": "ip02-swing-up", **fixed_swing})
    heavier = [run.status for run in fixed if run.request.plant.pole_mass > 0.23]
    assert heavier.count("never_caught") == 3


def test_no_fixed_target_swings_up_every_corner_too_low_never_catches_too_high_trips():
    """'a fixed target that brings a stiffer pole up throws a softer one over the top too fast
    to hold on the track' (the preset's words; the README's say it of the corners too)."""
    for margin in np.arange(-0.3, 0.65, 0.1):
        swing = {"energy_margin": float(margin), "energy_step": 0.0}
        statuses = Counter(
            run.status
            for run in _corners({"preset": "ip02-swing-up", "controller": {"swing": swing}})
        )
        assert statuses["converged"] < 8, (margin, statuses)
        if statuses["never_caught"] == 0:  # high enough for every pole: some go over the top
            assert statuses["tripped"] > 0, (margin, statuses)
    assert "a fixed target that brings a stiffer pole up throws a softer one over the top" in (
        " ".join(described("ip02-swing-up").split())
    )
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert (
        "throws the softer ones over the top too fast to hold on the track, and one that "
        "does not never catches them"
    ) in readme


def test_the_swing_up_needs_the_encoder_to_see_its_nudge():
    # A third of a count off π the encoder reads π and the smooth law pumps nothing: only
    # the centring answers the cart's few counts of sway, and the pole stays down.
    unseen = {"initial_state": {"theta": np.pi - 0.3 * 2 * np.pi / 4096}}
    result = simulate({"preset": "ip02-swing-up", **unseen})
    assert result.metrics.catches == 0 and result.metrics.peak_force < 1e-3
    assert np.ptp(result.trajectory.energy) < 1e-4


def test_the_chapter_swing_up_catches_then_cycles_as_chapter_bench_does():
    result = simulate({"preset": "chapter-swing-up"})
    m, request = result.metrics, result.request
    assert request.rig == resolve({"preset": "chapter-bench"}).rig
    assert request.controller.catch.beta == TUNED_BETA
    assert result.status == "completed" and m.catches == 1
    text = described("chapter-swing-up")
    assert f"catch it at t ≈ {m.swing_up_time:.1f} s" in text
    assert f"the cart within {m.max_cart_excursion:.2f} m" in text
    assert f"limit cycle ({m.steady_rms.theta * 1e3:.1f} mrad RMS" in text
    assert f"30 N limit in {100 * m.saturation:.1f} % of the periods" in text
    lqr = simulate({"preset": "chapter-swing-up", "controller": {"catch": {"kind": "lqr"}}})
    assert lqr.status == "converged"
    assert f"it settles at t ≈ {lqr.metrics.settling_time:.2f} s" in text
