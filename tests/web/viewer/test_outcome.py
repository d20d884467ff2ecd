"""Facts about the words the page shows for a run."""

from __future__ import annotations

import pytest

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.systems import registry
from cartpole_ftc.viewer import kicks, outcome
from tests.support.swing_ups import FIXED_TARGET_SWING, WEAK_CATCH, hanging


def test_a_converged_run_says_so_with_its_settling_time():
    played = run(resolve({"preset": "scenario-1"}))
    line = outcome.final_outcome(played)
    assert line.startswith("**Outcome: converged**")
    assert f"t = {played.settling_time:.3f} s" in line


def test_the_printed_gains_say_diverged_with_time_and_reason():
    played = run(resolve({"preset": "paper-gains"}))
    line = outcome.final_outcome(played)
    assert line.startswith(f"**Outcome: diverged** at t = {played.stop_time:.4g} s")
    assert played.reason in line
    assert "diverges" in outcome.preview_line(played)


def test_a_run_too_short_to_settle_is_completed():
    played = run(resolve({"preset": "scenario-1", "duration": 2.0}))
    assert outcome.final_outcome(played).startswith("**Outcome: completed**")
    assert "completes" in outcome.preview_line(played)


def test_a_swing_up_never_caught_or_lost_says_so_and_why():
    never = run(resolve(hanging(0.0)))
    assert outcome.final_outcome(never) == f"**Outcome: never caught** — {never.reason}."
    assert "**never caught**" in outcome.preview_line(never)
    lost = run(resolve(hanging(1.0, beta=WEAK_CATCH)))
    assert outcome.final_outcome(lost) == f"**Outcome: lost** — {lost.reason}."
    assert "**lost** after its catch" in outcome.preview_line(lost)


def test_counts_are_said_in_words_a_swing_ups_only_where_there_are_some():
    counts = {"converged": 3, "completed": 0, "diverged": 1, "tripped": 0}
    assert outcome.counted({**counts, "never_caught": 0, "lost": 0}) == (
        "3 converged, 0 completed, 1 diverged, 0 tripped"
    )
    assert outcome.counted({**counts, "never_caught": 2, "lost": 0}) == (
        "3 converged, 0 completed, 1 diverged, 0 tripped, 2 never caught"
    )


def test_every_metric_has_a_unit():
    played = run(resolve({"preset": "lqr-baseline"}))
    units = [value.split()[-1] for _, value in outcome.metrics(played)[1:]]
    assert units == ["N", "N²·s", "m·s", "rad·s", "m", "N"]
    assert "settling time **7.119 s" in outcome.metrics_line(played)


def test_the_invalid_line_says_nothing_was_sent_and_lists_each_problem():
    line = outcome.invalid(["M (plant.cart_mass): too small", "β1 (controller.beta[0]): bad"])
    assert "nothing sent" in line and "plant.cart_mass" in line and "controller.beta[0]" in line


def test_a_preset_s_goals_get_one_line_of_verdicts_and_none_without_goals():
    request = resolve({"preset": "ip02"})
    line = outcome.goals_line(run(request), request.goals)
    assert line.startswith("**Goals: passed** (3 of 3 passed) — ✓ settling_time < 2: passed")
    failing = resolve({"preset": "ip02", "controller": {"beta": [0.65, 0.23, 1.26, 97.0]}})
    line = outcome.goals_line(run(failing), failing.goals)
    assert line.startswith("**Goals: failed** (0 of 3 passed) — ✗ settling_time < 2: failed")
    assert outcome.goals_line(run(resolve({"duration": 1.0})), []) == ""


def kicked(time: float, force: float = 100.0):
    return resolve(
        {"preset": "scenario-1", "kicks": [{"time": time, "force": force, "duration": 0.1}]}
    )


def test_a_kick_after_settling_is_reported_as_a_recovery_from_it():
    request = kicked(6.0)
    played = run(request)
    line = outcome.final_outcome(played, request)
    recovery = played.settling_time - 6.0
    assert line.startswith(f"**Outcome: converged** — recovered in {recovery:.2f} s from the kick")
    before = run(resolve({"preset": "scenario-1"})).settling_time
    earlier = outcome.settled_before(played, request, 6.0)  # from the samples, every 10 ms
    assert before <= earlier < before + request.output_period
    assert f"settled by {earlier:.2f} s, kicked out" in line
    assert f"again from t = {played.settling_time:.3f} s on" in line
    assert 2.0 < recovery < 3.0  # the default kick: 100 N for 0.1 s


def test_a_kick_before_settling_or_too_small_to_unsettle_is_not_a_recovery():
    early = kicked(1.0)
    line = outcome.final_outcome(run(early), early)
    assert "after the kick at 1.00 s (it had not settled before it)" in line
    tiny = kicked(6.0, force=1e-3)
    played = run(tiny)
    assert played.settling_time < 6.0  # it never left the band
    assert outcome.final_outcome(played, tiny) == outcome.final_outcome(played)


def test_the_default_kick_moves_g_hat_enough_to_see():
    base = run(resolve({"preset": "scenario-1"}))
    played = run(kicked(6.0, kicks.DEFAULT_FORCE))
    rise = played.final_g_hat - base.final_g_hat
    assert rise > 0.1 * base.final_g_hat  # a tenth of Ĝ's axis at least: 20 N gave 0.3 %


def test_a_tripped_run_says_which_limit_it_reached_where_and_when():
    played = run(resolve({"preset": "ip02", "initial_state": {"x": 0.3, "theta": 0.15}}))
    line = outcome.final_outcome(played)
    assert played.status == "tripped"
    assert line.startswith("**Outcome: tripped** — the cart reached the end of the track")
    assert f"at t = {played.stop_time:.4g} s" in line and "|x| = 0.35" in line
    assert line.count("t = ") == 1  # the time is said once
    assert "trips" in outcome.preview_line(played)


def swing_outcome_of(request: dict) -> tuple[str, object]:
    """The final line of a swing-up request's run, and the run."""
    resolved = resolve(request)
    played = run(resolved)
    return outcome.final_outcome(played, resolved), played


def test_a_swing_up_that_settles_says_when_it_swung_up_where_it_caught_and_how_soon_it_settled():
    line, played = swing_outcome_of({"preset": "ip02-swing-up"})
    assert line == (
        "**Outcome: converged** — swung up in 9.71 s, caught at |θ| = 0.35 rad, settled "
        "3.67 s later: max(|x − x_ref|, |θ|) < 0.005 from t = 13.378 s on."
    )
    assert played.settling_time - played.swing[3] == pytest.approx(3.67, abs=0.005)
    lqr, _ = swing_outcome_of({"preset": "ip02-swing-up-lqr"})
    assert "swung up in 9.71 s" in lqr and "settled 1.33 s later" in lqr


def test_a_swing_up_caught_but_never_settled_says_it_balanced_to_the_end():
    line, _ = swing_outcome_of({"preset": "chapter-swing-up"})
    assert line == (
        "**Outcome: completed** — swung up in 3.20 s, caught at |θ| = 0.35 rad, balanced "
        "to the end without settling to within 0.005."
    )


def test_a_swing_up_never_caught_says_in_how_long_and_what_the_catch_wanted():
    line, _ = swing_outcome_of({"preset": "ip02-swing-up", "duration": 4.0})
    assert line.startswith("**Outcome: never caught** in 4 s — the swing did not bring")
    assert "below the catch angle 0.35 rad" in line


def test_a_swing_up_lost_after_its_catch_says_when_and_a_recatch_is_counted():
    weak = {
        "preset": "ip02-swing-up",
        "controller": {"swing": FIXED_TARGET_SWING, "catch": {"kind": "api", "beta": [1] * 4}},
    }
    line, _ = swing_outcome_of({**weak, "duration": 7.1})
    assert line.startswith("**Outcome: lost** after catch at t = 6.80 s — swung up")
    assert "|θ| passed 0.6 rad" in line and "in 7.1 s" in line
    again, played = swing_outcome_of(weak)
    catches, losses, _, last = played.swing
    assert f"lost {losses} times, caught for the last time at t = {last:.2f} s" in again
    assert f"catches **{catches} (lost {losses}), the last at {last:.3f} s" in (
        outcome.metrics_line(played)
    )


def test_a_swing_up_that_trips_says_in_which_mode():
    line, played = swing_outcome_of(
        {"preset": "ip02-swing-up", "rig": {"track": {"half_length": 0.1}}}
    )
    assert played.status == "tripped"
    assert line == f"**Outcome: tripped** while swinging — {played.reason}."


def test_a_swing_up_s_preview_and_metrics_name_its_catch():
    played = run(resolve({"preset": "ip02-swing-up"}))
    assert "caught at 9.71 s" in outcome.preview_line(played)
    assert outcome.metrics(played)[:2] == [("swing-up time", "9.712 s"), ("catches", "1 (lost 0)")]
    never = run(resolve({"preset": "ip02-swing-up", "duration": 4.0}))
    assert "never caught" in outcome.preview_line(never)
    assert outcome.metrics(never)[0] == ("swing-up time", "never")
    assert "swing-up time" not in outcome.metrics_line(run(resolve({"preset": "ip02"})))


def test_while_a_swing_up_plays_the_status_line_says_its_mode():
    line = outcome.playing(4.2, 30.0, mode="swinging")
    assert line == "**Outcome:** running — t = 4.20 s of 30.00 s, swinging."
    assert outcome.playing(4.2, 30.0) == "**Outcome:** running — t = 4.20 s of 30.00 s."


def test_a_wheel_run_is_told_in_the_wheels_words_and_units():
    run = registry.run(resolve({"preset": "wheel-catch"}))
    request = resolve({"preset": "wheel-catch"})
    line = outcome.final_outcome(run, request)
    assert line.startswith("**Outcome: converged** — settled at t = 6.8")
    assert "max(|θ|, 0.01 s·|φ̇|) < 0.001" in line and "x_ref" not in line
    preview = outcome.preview_line(run)
    assert "peak |τ| 0.3915 N·m" in preview and "max |φ̇| 850 rad/s" in preview
    named = dict(outcome.metrics(run))
    assert named["peak |τ|"] == "0.3915 N·m"
    assert named["∫τ² dt"].endswith(" (N·m)²·s")
    assert named["∫|φ̇| dt"].endswith(" rad") and named["max |φ̇|"].endswith(" rad/s")
    assert named["final Ĝ"].endswith(" N·m") and "max |x|" not in named


def test_a_wheel_that_passes_its_speed_limit_is_tripped_in_its_words():
    request = resolve({"preset": "wheel-catch", "rig": {"wheel_speed_limit": 300.0}})
    run = registry.run(request)
    line = outcome.final_outcome(run, request)
    assert line.startswith("**Outcome: tripped** — the wheel passed the rig's wheel_speed_limit")
    assert "(300 rad/s)" in line
    assert outcome.preview_line(run).startswith("Preview: **trips** at t = ")


def test_a_kicked_wheel_recovers_in_its_own_error():
    request = resolve({"preset": "wheel-kicked"})
    line = outcome.final_outcome(registry.run(request), request)
    assert "recovered in" in line and "from the kick at 1.00 s" in line
    assert "max(|θ|, 0.01 s·|φ̇|)" in line
