"""Facts about robust scoring: the cases, feasibility, the objectives and how runs fall short."""

from __future__ import annotations

import dataclasses
from dataclasses import replace

import numpy as np
import pytest

from cartpole_ftc.analysis.robust import (
    LASTING,
    Limits,
    case_overrides,
    corner_plants,
    decades_short,
    evaluate,
    itae,
    limits_for,
    score,
    shortfall,
)
from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from tests.support.swing_ups import WEAK_CATCH, hanging

SHORT = {"duration": 15.0, "control_period": 0.002, "output_period": 0.02}


def test_the_corners_are_the_eight_sign_patterns_of_the_mismatch_on_m_m_and_l():
    plant = {"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.5, "gravity": 9.81}
    corners = corner_plants(plant, 0.2)
    triples = [(c["cart_mass"], c["pole_mass"], c["pole_length"]) for c in corners]
    expected = [(M, m, l) for M in (1.6, 2.4) for m in (0.8, 1.2) for l in (0.4, 0.6)]
    assert np.array(triples) == pytest.approx(np.array(expected))
    assert {c["gravity"] for c in corners} == {9.81}
    assert corner_plants(plant, 0.0) == [plant]


def test_every_case_pins_the_model_to_the_nominal_values_and_crosses_initial_states():
    request = resolve({"preset": "hand-tuned"})  # model null: the plant is the nominal model
    states = [{"x": 1.0, "x_dot": 0, "theta": 0.5, "theta_dot": 0}, {"x": -1.0}]
    cases = case_overrides(request, 0.2, states)
    assert len(cases) == 16
    assert {tuple(c["model"].values()) for c in cases} == {(2.0, 1.0, 0.5)}
    assert [c["initial_state"]["x"] for c in cases[:2]] == [1.0, -1.0]
    assert case_overrides(request, 0.2)[0]["initial_state"] == request.initial_state.model_dump()


def test_a_settled_run_within_the_limits_is_worth_its_settling_time():
    request = resolve({"preset": "hand-tuned"})
    outcome = run(request)
    assert score(outcome, request, "settling_time", Limits()) == (outcome.settling_time, 0.0)
    value, _ = score(outcome, request, "control_energy", Limits())
    assert value == outcome.control_energy


def test_a_run_over_a_limit_is_infeasible_held_until_it_first_broke_it_and_by_its_excess():
    request = resolve({"preset": "hand-tuned"})  # peak |u| ≈ 130 N at once, max |x| ≈ 8 m
    outcome = run(request)
    value, violation = score(outcome, request, "settling_time", Limits(peak_force=100.0))
    short = shortfall(outcome, request, Limits(peak_force=100.0))
    assert value is None and short.failure == "force_limit" and short.held_for == 0.0
    assert short.excess == pytest.approx(outcome.peak_force / 100.0 - 1.0)
    far = short.excess / (1 + short.excess)
    assert violation == short.violation == pytest.approx(1 + LASTING + (1 - LASTING) * far)
    short = shortfall(outcome, request, Limits(excursion=4.0))
    first_over = outcome.samples[np.abs(outcome.samples[:, 1]) > 4.0][0, 0]
    assert short.failure == "excursion_limit" and short.held_for == first_over > 0
    assert short.excess == pytest.approx(outcome.max_cart_excursion / 4.0 - 1.0)
    soon = 1 - first_over / request.duration
    assert short.violation == pytest.approx(
        1 + LASTING * soon + (1 - LASTING) * short.excess / (1 + short.excess)
    )


def test_a_run_that_never_settles_held_the_whole_run_and_ended_decades_short():
    request = resolve({"preset": "hand-tuned", **SHORT, "duration": 12.0})  # below 1e-1 at 9.5 s
    outcome = run(request)
    assert outcome.status == "completed" and outcome.error_decades[:2] == (
        (0.1, 9.532),
        (0.01, None),
    )
    short = shortfall(outcome, request, Limits(peak_force=1e6, excursion=1e6))
    assert short.failure == "unsettled" and short.held_for == 12.0
    assert short.excess == decades_short(outcome) == 2  # 1e-1 is two decades above 1e-3
    assert shortfall(run(resolve({"preset": "hand-tuned"})), request, Limits()) is None


def test_decades_short_counts_whole_decades_to_the_tolerance():
    settled = run(resolve({"preset": "hand-tuned"}))
    diverged = run(resolve({"preset": "paper-gains"}))
    assert decades_short(settled) == 0
    assert decades_short(diverged) == 3  # not even below 1e-1 for good: one past 1e-1, 1e-2


def test_diverging_is_worse_than_not_settling_and_diverging_sooner_is_worse_still():
    unsettled = resolve({"preset": "hand-tuned", **SHORT, "duration": 5.0})
    early = resolve({"preset": "paper-gains"})
    late = resolve({"preset": "hand-tuned", "controller": {"beta": [1, 1, 3, 20], "ell": 5}})
    limits = Limits(peak_force=1e6, excursion=1e6)
    _, v_unsettled = score(run(unsettled), unsettled, "settling_time", limits)
    _, v_early = score(run(early), early, "settling_time", limits)
    _, v_late = score(run(late), late, "settling_time", limits)
    assert 0 < v_unsettled < v_late < v_early


def test_itae_integrates_time_times_the_larger_error():
    t = np.linspace(0.0, 30.0, 30001)
    samples = np.zeros((t.size, 11))
    samples[:, 0] = t
    samples[:, 1] = 2.0 + np.exp(-t)  # x − x_ref = e^(−t)
    samples[:, 3] = 0.5 * np.exp(-t)  # smaller than the x error throughout
    outcome = replace(run(resolve({"duration": 0.1})), samples=samples)
    assert itae(outcome, x_ref=2.0) == pytest.approx(1.0, rel=1e-6)  # ∫ t e^(−t) dt


def test_evaluating_a_chunk_scores_each_run_in_order():
    requests = [
        resolve({"preset": "hand-tuned", **SHORT, "initial_state": {"x": x, "theta": 0.2}})
        for x in (0.1, 0.5)
    ]
    scored = evaluate([({}, r) for r in requests], "settling_time", Limits())
    assert [s[0] for s in scored] == ["converged", "converged"]
    assert [s[3] for s in scored] == [run(r).settling_time for r in requests]
    assert [s[4:] for s in scored] == [(0.0, None, None)] * 2  # no violation, failure, held_for
    (failing,) = evaluate([({}, requests[0])], "settling_time", Limits(peak_force=1.0))
    assert failing[3] is None and failing[4] >= 1 and failing[5:] == ("force_limit", 0.0)


def test_a_run_that_trips_is_infeasible_held_until_the_trip_named_before_the_track_limit():
    request = resolve({"preset": "ip02-lqr", "initial_state": {"x": 0.2, "theta": 0.2}})
    outcome = run(request)
    assert outcome.status == "tripped"
    track = Limits(peak_force=1e6, excursion=request.rig.track.half_length)
    short = shortfall(outcome, request, track)  # past the excursion limit at the same instant
    assert short.failure == "tripped" and short.held_for == outcome.stop_time == 0.194
    assert shortfall(outcome, request, Limits(peak_force=1e6, excursion=1e6)).failure == "tripped"


def test_a_run_at_the_actuator_limit_too_often_is_infeasible_by_how_far_past_the_share():
    request = resolve({"preset": "ip02"})  # settles, at 10 V in about 0.1 % of the periods
    outcome = run(request)
    assert outcome.status == "converged" and 0 < outcome.saturation < 0.01
    wide = Limits(peak_force=1e6, excursion=1e6, saturation=0.2)
    assert shortfall(outcome, request, wide) is None
    strict = Limits(peak_force=1e6, excursion=1e6, saturation=outcome.saturation / 2)
    short = shortfall(outcome, request, strict)
    assert short.failure == "saturation" and short.held_for == request.duration
    assert short.excess == pytest.approx(1.0)  # twice the share allowed
    never = shortfall(outcome, request, Limits(peak_force=1e6, excursion=1e6, saturation=0.0))
    assert never.failure == "saturation" and never.excess == pytest.approx(outcome.saturation)


def test_a_swing_up_never_caught_never_held_the_pole_and_one_lost_held_until_the_loss():
    wide = Limits(peak_force=1e6, excursion=1e6)
    never = resolve(hanging(0.0))
    short = shortfall(run(never), never, wide)
    assert (short.failure, short.held_for) == ("never_caught", 0.0)
    lost = resolve(hanging(1.0, beta=WEAK_CATCH))
    outcome = run(lost)
    later = shortfall(outcome, lost, wide)
    assert later.failure == "lost" and later.held_for == outcome.loss_time > 0
    assert 1 <= later.violation < short.violation < 2


def test_a_swing_ups_itae_is_of_the_angle_wrapped_as_its_settling_error_is():
    request = resolve({"preset": "ip02-swing-up"})
    outcome = run(request)
    samples = outcome.samples.copy()
    samples[:, 3] += 4 * np.pi  # two turns more: the same pole
    wrapped = itae(outcome, 0.0)
    assert itae(dataclasses.replace(outcome, samples=samples), 0.0) == pytest.approx(wrapped)
    t, x, theta = outcome.samples[:, 0], outcome.samples[:, 1], outcome.samples[:, 3]
    unwrapped = np.trapezoid(t * np.maximum(np.abs(x), np.abs(theta)), t)
    assert wrapped < unwrapped  # hanging counts as π from upright, not as 0 or 2π
    wide = Limits(peak_force=1e6, excursion=1e6)  # its catch brakes past the stall force
    assert score(outcome, request, "itae", wide)[0] == wrapped


@pytest.mark.parametrize(
    ("preset", "expected"),
    [
        ("ip02", (1.72 * 10.0, 0.35)),  # a DC motor's stall force, the track's half-length
        ("chapter-bench", (30.0, 0.5)),  # a force limit
        ("scenario-1", (300.0, 10.0)),  # no rig
    ],
)
def test_the_limits_come_from_the_rig_unless_given(preset, expected):
    request = resolve({"preset": preset})
    assert limits_for(request) == Limits(*expected, saturation=0.2)
    assert limits_for(request, 50.0, 2.0, 0.5) == Limits(50.0, 2.0, 0.5)
    assert limits_for(request, excursion=2.0) == Limits(expected[0], 2.0, 0.2)
