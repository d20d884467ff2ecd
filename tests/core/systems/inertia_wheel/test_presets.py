"""Facts about the inertia-wheel pendulum's presets, and the numbers they quote."""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.analysis.gains import check
from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import WheelRequest
from cartpole_ftc.systems.inertia_wheel.presets import WHEEL_RIG
from cartpole_ftc.systems.inertia_wheel.schema import KIT_PENDULUM_INERTIA, KIT_WHEEL_INERTIA

WHEEL = ("wheel-catch", "wheel-kicked", "wheel-mismatch", "wheel-lqr")
CORNERS = list(itertools.product((0.8, 1.2), repeat=2))


def corner(preset: str, pendulum: float, wheel: float) -> dict:
    """The preset with the true inertias scaled, the controller's model the kit's."""
    return {
        "preset": preset,
        "plant": {
            "pendulum_inertia": pendulum * KIT_PENDULUM_INERTIA,
            "wheel_inertia": wheel * KIT_WHEEL_INERTIA,
        },
        "model": {"pendulum_inertia": KIT_PENDULUM_INERTIA, "wheel_inertia": KIT_WHEEL_INERTIA},
    }


def within_the_rig(result) -> bool:
    m = result.metrics
    return (
        m.peak_force <= WHEEL_RIG["torque_limit"]
        and m.max_cart_excursion < WHEEL_RIG["wheel_speed_limit"]
    )


@pytest.mark.parametrize("name", WHEEL)
def test_each_wheel_preset_is_an_inertia_wheel_request(name):
    request = resolve({"preset": name})
    assert isinstance(request, WheelRequest) and request.system == "inertia_wheel"
    assert PRESETS[name].system == "inertia_wheel"


@pytest.mark.parametrize("preset", ["wheel-catch", "wheel-lqr"])
def test_both_laws_converge_from_wheel_catch_within_the_torque_and_wheel_speed_limits(preset):
    result = simulate({"preset": preset})
    assert result.status == "converged" and within_the_rig(result)
    assert result.request.initial_state.theta == 0.3


@pytest.mark.parametrize(("pendulum", "wheel"), CORNERS)
@pytest.mark.parametrize("preset", ["wheel-catch", "wheel-lqr"])
def test_both_laws_converge_in_every_corner_of_the_inertias_20_percent_box(preset, pendulum, wheel):
    result = simulate(corner(preset, pendulum, wheel))
    assert result.status == "converged" and within_the_rig(result)


def test_wheel_mismatch_is_the_hardest_corner_and_ell_1_does_not_settle_there():
    mismatch = resolve({"preset": "wheel-mismatch"})
    assert mismatch.plant.pendulum_inertia == pytest.approx(1.2 * KIT_PENDULUM_INERTIA)
    assert mismatch.plant.wheel_inertia == pytest.approx(0.8 * KIT_WHEEL_INERTIA)
    assert simulate({"preset": "wheel-mismatch"}).status == "converged"
    ell_1 = {"preset": "wheel-mismatch", "controller": {"ell": 1}}
    tripped = simulate(ell_1)
    assert tripped.status == "tripped" and "wheel_speed_limit" in tripped.reason
    assert f"within {tripped.t_end:.2f} s" in PRESETS["wheel-mismatch"].description
    free = simulate({**ell_1, "rig": None, "duration": 40})
    assert free.status == "completed" and free.metrics.steady_rms.x > 100  # rad/s of φ̇


def test_the_lqr_takes_the_same_time_per_decade_and_the_finite_time_law_stops_at_its_floor():
    lqr = simulate({"preset": "wheel-lqr"}).metrics.error_decades
    steps = np.diff([d.time for d in lqr[1:]])
    assert np.ptp(steps) < 0.01 and f"{steps.mean():.2f} s" in PRESETS["wheel-lqr"].description
    finite = [d.time for d in simulate({"preset": "wheel-catch"}).metrics.error_decades]
    assert finite[3:] == [None] * 5  # the sign term holds the error above 1e-4


@pytest.mark.parametrize("name", WHEEL)
def test_the_descriptions_quote_their_own_runs(name):
    result, text = simulate({"preset": name}), PRESETS[name].description
    m = result.metrics
    assert f"from t ≈ {m.settling_time:.1f} s" in text
    bands = re.findall(r"below (\S+) from t ≈", text)  # the band its settling time is of
    assert bands or name == "wheel-mismatch"  # which says it settles to a floor instead
    assert all(float(band) == m.settling_tolerance for band in bands)
    assert f"{m.max_cart_excursion:.0f} rad/s" in text
    if name != "wheel-mismatch":
        assert f"{m.peak_force:.2f} N·m" in text.replace("0.5 N·m", "0.50 N·m")


def test_wheel_mismatch_spins_the_wheel_fastest_of_the_corners_and_quotes_its_wobble():
    """'the worst corner of ±20 % on the inertias' (README); 'the wheel still wobbles (0.048
    rad/s RMS over the last quarter, half the band's 0.1 rad/s)' (its description)."""
    speeds = {c: simulate(corner("wheel-catch", *c)).metrics.max_cart_excursion for c in CORNERS}
    assert max(speeds, key=speeds.get) == (1.2, 0.8)  # the mismatch preset's corner
    wobble = simulate({"preset": "wheel-mismatch"}).metrics.steady_rms.x
    assert f"({wobble:.3f} rad/s RMS over the last quarter" in PRESETS["wheel-mismatch"].description
    assert 0.4 < wobble / 0.1 < 0.6  # half the band: 0.1 rad/s weighs 1e-3 at 0.01 s


def test_wheel_catch_s_first_torque_is_its_largest_and_the_kit_s_motor_could_not_hold_it():
    """'the first torque, 0.39 N·m, is the largest'; 'the kit's motor (0.054 N·m at stall)
    could not hold 0.3 rad, where gravity pulls with 0.105 N·m'."""
    result = simulate({"preset": "wheel-catch"})
    u = np.abs(np.array(result.trajectory.u))
    assert u[0] == pytest.approx(u.max())
    plant = resolve({"preset": "wheel-catch"}).plant
    pull = plant.mass_moment * plant.gravity * np.sin(0.3)
    text = PRESETS["wheel-catch"].description
    assert f"gravity pulls with {pull:.3f} N·m" in text and pull > 0.054


def test_the_lqr_holds_the_torque_limit_at_first_and_settles_after_the_finite_time_law():
    """'It asks more than the motor gives and holds the 0.5 N·m limit at first; … the error
    settles below 1e-3 from t ≈ 7.8 s, after the finite-time law's 6.8 s'."""
    lqr, finite = (simulate({"preset": name}) for name in ("wheel-lqr", "wheel-catch"))
    limit = lqr.request.rig.torque_limit
    assert np.abs(lqr.trajectory.u[0]) == pytest.approx(limit)
    text = PRESETS["wheel-lqr"].description
    assert f"holds the {limit:g} N·m limit at first" in text
    assert lqr.metrics.settling_time > finite.metrics.settling_time
    assert f"after the finite-time law's {finite.metrics.settling_time:.1f} s" in text


def test_from_the_probe_s_smaller_starts_the_mismatched_wheel_s_wobble_stays_above_the_band():
    """'from smaller starts, as the gain check's probe finds, that wobble stays above the
    band'."""
    probe = check(resolve({"preset": "wheel-mismatch"})).probe
    assert not probe.converged and all(run.status == "completed" for run in probe.runs)
    assert "as the gain check's probe finds" in PRESETS["wheel-mismatch"].description
