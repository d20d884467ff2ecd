"""Facts about the swing-up: the pole's energy, the swing law, and the switch to the catch."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from cartpole_ftc import simulate
from cartpole_ftc.controllers.swingup import (
    ENERGY_STEP,
    N_SWING,
    pole_energy,
    raised_target,
    wrapped,
    wrapped_angles,
)
from cartpole_ftc.presets import PAPER_BETA
from cartpole_ftc.simulator import run
from tests.support.swing_ups import WEAK_CATCH, hanging

M, m, l, g = 2.0, 1.0, 0.5, 9.81
HANGING = -2 * m * g * l  # J, the pole's energy at rest hanging


def _swingup(**controller) -> dict:
    """A swing-up of the chapter's plant from near hanging, every output period a step."""
    return {
        "initial_state": {"x": 0.0, "x_dot": 0.0, "theta": math.pi - 0.1, "theta_dot": 0.0},
        "duration": 10.0,
        "output_period": 0.001,
        "controller": {"kind": "swingup", **controller},
    }


@pytest.mark.parametrize(
    ("theta", "expected"),
    [(0.0, 0.0), (math.pi, math.pi), (-math.pi, math.pi), (2 * math.pi + 0.1, 0.1),
     (-2 * math.pi - 0.1, -0.1), (3 * math.pi - 0.2, math.pi - 0.2)],
)  # fmt: skip
def test_wrapping_puts_every_angle_in_minus_pi_to_pi(theta, expected):
    assert wrapped(theta) == pytest.approx(expected, abs=1e-12)


def test_the_energy_is_zero_upright_at_rest_and_counts_the_inertia():
    assert pole_energy(0.0, 0.0, m, l, g, 0.0) == 0.0
    assert pole_energy(math.pi, 0.0, m, l, g, 0.0) == pytest.approx(HANGING)
    assert pole_energy(math.pi, 2.0, m, l, g, 0.1) == pytest.approx(HANGING + 0.5 * 0.35 * 4)


def test_the_free_pole_keeps_its_energy():
    # u = 0, no friction: on a cart a million times heavier the pivot barely moves, and the
    # pole alone keeps its energy through whole turns.
    result = simulate(
        {
            "plant": {"cart_mass": 1e4},
            "controller": {"kind": "none"},
            "initial_state": {"x": 0, "theta": 3.0, "theta_dot": 10.0},
            "duration": 10.0,
        }
    )
    trajectory = result.trajectory
    energies = [
        pole_energy(theta, rate, m, l, g, 0.0)
        for theta, rate in zip(trajectory.theta, trajectory.theta_dot, strict=True)
    ]
    assert max(trajectory.theta) > 4 * math.pi  # it goes round and round
    assert np.ptp(energies) < 1e-3 * abs(energies[0])


def test_with_no_gains_the_law_holds_the_pivot_and_the_energy_stays():
    # Zero gains ask the cart for no acceleration: the pole swings about a pivot at rest,
    # but for the zero-order hold's lag, which shrinks with the period.
    swing = {"energy_gain": 0, "cart_gain": 0, "cart_damping": 0}
    drifts = []
    for period in (1e-3, 1e-4):
        request = _swingup(swing=swing, catch={"angle": 1e-3, "hysteresis": 0})
        request.update(control_period=period, output_period=1e-3)
        result = simulate(request)
        assert np.ptp(result.trajectory.x_dot) < 1e-3
        drifts.append(np.ptp(result.trajectory.energy))
    assert drifts[0] < 2e-4 * abs(HANGING) and drifts[1] < drifts[0] / 5
    assert result.metrics.catches == 0


def test_the_swing_raises_the_energy_monotonically_while_far_from_its_target():
    # Ė = −m l k_E E θ̇² cos² θ ≥ 0 in continuous time; the force held over a period lags the
    # zeros of θ̇ cos θ by a fraction of it, which costs a few 1e-7 J at 1 ms (and ~Ts³).
    swing = {"cart_gain": 0, "cart_damping": 0, "energy_margin": 0}
    request = _swingup(swing=swing, catch={"angle": 1e-3, "hysteresis": 0})
    request.update(control_period=1e-4, output_period=1e-4)
    energy = np.array(simulate(request).trajectory.energy)
    far = energy < 0.2 * HANGING  # more than a fifth of the way from the target, 0
    steps = np.diff(energy)[far[:-1] & far[1:]]
    assert energy[0] == pytest.approx(pole_energy(math.pi - 0.1, 0, m, l, g, 0))
    assert steps.size > 10_000 and steps.min() > -1e-9
    assert energy.max() > 0.2 * HANGING  # and it got near


def test_the_target_rises_by_its_step_once_a_visit_to_the_upper_half():
    swing = np.zeros(N_SWING)
    swing[ENERGY_STEP] = 0.05
    assert raised_target(-1.0, False, 2.0, 3.0, swing) == (-1.0, True)  # below: armed
    assert raised_target(-1.0, True, 0.7, -3.0, swing) == (-1.0, True)  # still rising
    assert raised_target(-1.0, True, -0.7, 3.0, swing) == (-1.0, True)  # rising, other side
    target, armed = raised_target(-1.0, True, 0.7, 0.01, swing)  # turned back at 0.7 rad
    assert (target, armed) == (pytest.approx(-0.95), False)
    assert raised_target(target, False, 0.8, 0.5, swing) == (target, False)  # once a visit
    assert raised_target(target, False, 1.6, 0.5, swing) == (target, True)  # below again
    assert raised_target(-1.0, True, 1.2, 2.0, np.zeros(N_SWING)) == (-1.0, False)  # step 0


def test_a_target_short_of_upright_never_catches_unless_it_may_climb():
    # E_0 = −1 J turns the chapter's pole back at about 0.65 rad, short of the 0.35 rad catch
    # for good; allowed to climb from there it reaches the catch.
    swing = {"energy_margin": -1.0}
    fixed = simulate({**_swingup(swing=swing), "duration": 20.0})
    climbing = simulate({**_swingup(swing={**swing, "energy_step": 0.3}), "duration": 20.0})
    assert fixed.metrics.catches == 0 and fixed.status == "never_caught"
    assert 0.35 < np.abs([wrapped(theta) for theta in fixed.trajectory.theta]).min() < 0.8
    assert climbing.metrics.catches == 1 and climbing.status == "converged"
    # the target climbing from −1 J in steps of 0.3 J, the pole is caught below 0.3 J
    before = np.array(climbing.trajectory.t) < climbing.metrics.swing_up_time
    assert max(climbing.trajectory.energy[i] for i in np.flatnonzero(before)) < 0.3


def _modes_and_angles(result):
    mode = np.array(result.trajectory.mode)
    angle = np.abs([wrapped(theta) for theta in result.trajectory.theta])
    return mode, angle


def test_the_catch_is_at_the_catch_angle_and_the_release_past_the_hysteresis():
    catch = {"kind": "api", "beta": PAPER_BETA, "angle": 0.3, "hysteresis": 0.2}
    result = simulate(_swingup(catch=catch))
    mode, angle = _modes_and_angles(result)
    caught = np.flatnonzero(np.diff(mode) == 1) + 1
    released = np.flatnonzero(np.diff(mode) == -1) + 1
    assert caught.size >= 1 and released.size >= 1  # the printed gains lose the pole
    assert np.all(angle[caught] < 0.3) and np.all(angle[caught - 1] >= 0.3)
    assert np.all(angle[released] > 0.5) and np.all(angle[released - 1] <= 0.5)
    assert result.metrics.catches == caught.size
    assert result.metrics.losses == released.size
    assert result.metrics.swing_up_time == pytest.approx(result.trajectory.t[caught[0]])


def test_a_lost_catch_goes_back_to_swinging_and_the_run_goes_on():
    catch = {"kind": "api", "beta": PAPER_BETA, "angle": 0.3, "hysteresis": 0.2}
    result = simulate(_swingup(catch=catch))
    mode, _ = _modes_and_angles(result)
    assert result.status != "diverged"
    assert result.metrics.losses >= 1
    assert result.t_end == pytest.approx(10.0)
    first_loss = np.flatnonzero(np.diff(mode) == -1)[0] + 1
    assert mode[first_loss] == 0
    assert np.ptp(result.trajectory.energy[first_loss:]) > 0.1  # swinging again


def test_a_swing_up_that_never_catches_is_never_caught_and_says_why():
    outcome = run(simulate(hanging(0.0)).request)  # at rest hanging the law asks nothing
    result = simulate(hanging(0.0))
    assert outcome.status == result.status == "never_caught"
    assert outcome.reason == result.reason
    assert "never brought |θ| within the catch angle in 15 s" in result.reason
    assert (result.metrics.catches, result.metrics.swing_up_time) == (0, None)
    assert outcome.loss_time is None


def test_a_swing_up_caught_and_lost_for_good_is_lost_and_says_when():
    result = simulate(hanging(1.0, beta=WEAK_CATCH))
    outcome = run(result.request)
    m = result.metrics
    assert result.status == outcome.status == "lost"
    assert m.catches == m.losses >= 1 and result.trajectory.mode[-1] == 0
    assert m.last_catch_time < outcome.loss_time < 15.0
    back = result.trajectory.t.index(outcome.loss_time)  # the first sample swinging again
    assert result.trajectory.mode[back - 1 : back + 1] == [1, 0]
    assert f"the last at t = {m.last_catch_time:.4g} s" in result.reason
    assert f"lost back to the swing at t ≈ {outcome.loss_time:.4g} s" in result.reason


def test_a_swing_up_balancing_at_its_end_without_settling_is_completed():
    result = simulate(hanging(3.0, beta=WEAK_CATCH))  # lost, caught again, not settled
    m = result.metrics
    assert result.status == "completed" and result.reason is None
    assert m.catches == m.losses + 1 and m.losses >= 1 and result.trajectory.mode[-1] == 1


def _noisy_catch(hysteresis: float):
    """A pole released at rest just outside the catch angle, read through a noisy encoder:
    the reading crosses the angle back and forth while the LQR pulls it in."""
    request = _swingup(catch={"kind": "lqr", "angle": 0.3, "hysteresis": hysteresis})
    request["initial_state"]["theta"] = 0.305
    request["rig"] = {"sensors": {"noise": {"theta": 0.02}, "seed": 3}}
    request["duration"] = 3.0
    return simulate(request)


def test_the_hysteresis_keeps_a_noisy_reading_from_chattering_between_modes():
    assert _noisy_catch(0.0).metrics.catches > 3  # the test does provoke it
    held = _noisy_catch(0.1)
    assert (held.metrics.catches, held.metrics.losses) == (1, 0)
    assert abs(held.trajectory.theta[-1]) < 0.05


def test_z_is_null_while_swinging_and_of_the_wrapped_angle_while_balancing():
    result = simulate(_swingup())
    mode = np.array(result.trajectory.mode)
    z3 = result.trajectory.z3
    assert set(mode.tolist()) == {0, 1}
    assert all(z3[i] is None for i in np.flatnonzero(mode == 0))
    for i in np.flatnonzero(mode == 1)[::100]:
        assert z3[i] == pytest.approx(wrapped(result.trajectory.theta[i]))


def test_the_swing_up_settles_after_its_last_catch_on_the_wrapped_angle():
    result = simulate({**_swingup(), "duration": 20.0})
    metrics = result.metrics
    assert result.status == "converged"
    assert metrics.catches >= 1 and metrics.losses == metrics.catches - 1
    assert metrics.last_catch_time < metrics.settling_time < 20.0
    assert result.trajectory.mode[-1] == 1


def test_a_swing_up_is_reproducible_from_its_request():
    request = _swingup()
    request["rig"] = {"sensors": {"noise": {"theta": 1e-3, "x": 1e-4}, "seed": 5}}
    first, second = run(simulate(request).request), run(simulate(request).request)
    np.testing.assert_array_equal(first.samples, second.samples)
    assert first.swing == second.swing


def test_other_controllers_carry_no_swing_fields():
    result = simulate({"duration": 1.0}).model_dump()
    assert "mode" not in result["trajectory"] and "energy" not in result["trajectory"]
    assert "catches" not in result["metrics"] and "swing" not in result["request"]["controller"]


def test_a_release_past_the_normal_form_is_refused_naming_the_field():
    with pytest.raises(ValidationError) as error:
        simulate(_swingup(catch={"angle": 1.0, "hysteresis": 0.6}))
    assert error.value.errors()[0]["loc"] == ("controller", "catch", "hysteresis")
    assert "theta_max" in str(error.value)


def test_angles_wrap_element_by_element_to_minus_pi_exclusive_pi_inclusive_as_one_does():
    theta = np.array([0.0, math.pi, -math.pi, 3 * math.pi, 2 * math.pi - 0.1, -7.0, 5.29, 100.0])
    found = wrapped_angles(theta)
    assert found == pytest.approx([wrapped(v) for v in theta], abs=1e-12)
    assert np.all(found > -math.pi) and np.all(found <= math.pi)
    assert found[1] == found[2] == pytest.approx(math.pi)
