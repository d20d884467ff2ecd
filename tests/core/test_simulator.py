"""Facts about the sampled-data closed loop: accuracy, outcomes, statuses and metrics."""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cartpole_ftc import simulate
from cartpole_ftc.controllers.lqr import lqr_gain
from cartpole_ftc.plant import energy
from cartpole_ftc.schema import MEASURED_COLUMNS, TRAJECTORY_COLUMNS


def read_reference(path: Path) -> np.ndarray:
    rows = [line for line in path.read_text().splitlines(keepends=True) if line[0] != "#"]
    return np.genfromtxt(io.StringIO("".join(rows)), delimiter=",", names=True)


def columns(result, names=TRAJECTORY_COLUMNS) -> dict[str, np.ndarray]:
    return {name: np.array(getattr(result.trajectory, name), dtype=float) for name in names}


def error(result) -> tuple[np.ndarray, np.ndarray]:
    c = columns(result, ("t", "x", "theta"))
    return c["t"], np.maximum(np.abs(c["x"]), np.abs(c["theta"]))


# --- accuracy -----------------------------------------------------------------------------


def test_reproduces_the_free_swing_reference(reference_data):
    reference = read_reference(reference_data / "golden-none.csv")
    result = simulate(
        {
            "controller": {"kind": "none"},
            "initial_state": {"x": 0.0, "x_dot": 0.3, "theta": 2.5, "theta_dot": 0.0},
            "duration": 10.0,
        }
    )
    ours = columns(result)
    for name in reference.dtype.names:
        np.testing.assert_allclose(ours[name], reference[name], atol=1e-6, err_msg=name)


def test_reproduces_the_api_controller_reference_with_ell_2(reference_data):
    # Pins the normal form, the recursion's exponents, the sign of b4 and the adaptive law.
    reference = read_reference(reference_data / "golden-api-ell2.csv")
    result = simulate(
        {
            "controller": {"kind": "api", "beta": [0.9, 0.3, 3.0, 64.0], "ell": 2, "gamma": 1.0},
            "duration": 10.0,
        }
    )
    ours = columns(result)
    for name in reference.dtype.names:
        np.testing.assert_allclose(ours[name], reference[name], atol=1e-6, err_msg=name)


def plant_rates(t, s, u, d):
    """(8.71) solved for the accelerations, written independently of the package."""
    M, m, l, g = 2.0, 1.0, 0.5, 9.81
    x_dot, theta, theta_dot = s[1], s[2], s[3]
    mass = np.array([[M + m, m * l * math.cos(theta)], [math.cos(theta), l]])
    force = u + d(t)
    rhs = np.array([force + m * l * theta_dot**2 * math.sin(theta), g * math.sin(theta)])
    x_ddot, theta_ddot = np.linalg.solve(mass, rhs)
    return [x_dot, x_ddot, theta_dot, theta_ddot]


def test_agrees_with_dop853_on_a_smooth_closed_loop():
    # LQR with a sine disturbance: held force within each period, smooth plant in between.
    ts, duration = 0.002, 2.0
    request = {
        "preset": "lqr-baseline",
        "initial_state": {"x": 0.5, "x_dot": 0.0, "theta": 0.4, "theta_dot": 0.0},
        "disturbance": {"kind": "sine", "amplitude": 3.0, "frequency": 5.0, "phase": 0.3},
        "duration": duration,
        "control_period": ts,
        "output_period": ts,
    }
    result = simulate(request)
    K = lqr_gain(2.0, 1.0, 0.5, 9.81, [1.0, 1.0, 10.0, 1.0], 0.01)

    def d(t):
        return 3.0 * math.sin(5.0 * t + 0.3)

    state = np.array([0.5, 0.0, 0.4, 0.0])
    states, forces = [state], []
    for k in range(round(duration / ts)):
        u = -float(K @ state)
        forces.append(u)
        sol = solve_ivp(
            plant_rates,
            (k * ts, (k + 1) * ts),
            state,
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
            args=(u, d),
        )
        state = sol.y[:, -1]
        states.append(state)
    states = np.array(states)
    ours = columns(result)
    ours_states = np.column_stack([ours["x"], ours["x_dot"], ours["theta"], ours["theta_dot"]])
    np.testing.assert_allclose(ours_states, states, atol=1e-6)
    np.testing.assert_allclose(ours["u"][:-1], forces, atol=1e-6)


# --- outcomes of the presets ---------------------------------------------------------------


def test_scenario_1_settles_within_1e_3_after_20_s_with_bounded_force():
    result = simulate({"preset": "hand-tuned"})
    t, e = error(result)
    assert result.status == "converged"
    assert np.all(e[t >= 20.0] <= 1e-3)
    assert result.metrics.peak_force <= 300.0
    assert result.metrics.settling_time < 20.0


def test_scenario_2_attenuates_the_sine_disturbance_below_the_tolerance():
    result = simulate({"preset": "scenario-2"})
    t, e = error(result)
    assert result.status == "converged"
    assert np.all(e[t >= 20.0] <= 1e-4)  # settled before, it stays settled
    # The disturbance really acted: the error rose fourfold over its floor while it did.
    assert e[(t >= 20.0) & (t < 35.0)].max() > 4 * e[(t >= 15.0) & (t < 20.0)].max()
    assert result.metrics.final_g_hat > simulate({"preset": "scenario-1"}).metrics.final_g_hat


def test_the_printed_gains_diverge_within_a_second_and_say_why():
    result = simulate({"preset": "paper-gains"})
    assert result.status == "diverged"
    assert result.t_end < 1.0
    assert "θ" in result.reason and "theta_max" in result.reason
    assert result.metrics.peak_force > 1000.0


# --- robustness of the default gains --------------------------------------------------------

NOMINAL = {"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.5}


@pytest.mark.parametrize(
    ("cart", "pole", "length"),
    [
        (0.8, 0.8, 0.8),
        (1.2, 1.2, 1.2),
        (0.8, 1.2, 0.8),
        (1.2, 0.8, 1.2),
        (1.2, 1.2, 0.8),
        (0.8, 0.8, 1.2),
    ],
)
def test_default_gains_converge_when_the_plant_is_20_percent_off_the_model(cart, pole, length):
    plant = {"cart_mass": 2.0 * cart, "pole_mass": 1.0 * pole, "pole_length": 0.5 * length}
    result = simulate({"preset": "hand-tuned", "plant": plant, "model": NOMINAL})
    t, e = error(result)
    assert result.status == "converged"
    assert np.all(e[t >= 25.0] <= 1e-3)


@pytest.mark.parametrize(
    ("x", "theta"),
    [
        (-1.0, -math.pi / 3),
        (1.0, -math.pi / 3),
        (-1.0, math.pi / 3),
        (0.0, math.pi / 3),
        (1.5, 1.0),
        (2.0, 0.0),
        (1.0, 1.2),
    ],
)
def test_default_gains_converge_from_other_initial_states(x, theta):
    result = simulate({"preset": "hand-tuned", "initial_state": {"x": x, "theta": theta}})
    t, e = error(result)
    assert result.status == "converged"
    assert np.all(e[t >= 25.0] <= 1e-3)


# --- the loop's contract -----------------------------------------------------------------


def test_samples_are_spaced_by_the_output_period_and_end_at_the_duration():
    result = simulate({"preset": "hand-tuned", "duration": 5.0, "output_period": 0.05})
    t = np.array(result.trajectory.t)
    assert len(t) == 101
    np.testing.assert_allclose(np.diff(t), 0.05, atol=1e-12)
    assert result.t_end == pytest.approx(5.0)


def test_force_is_held_over_each_period():
    fine = simulate({"preset": "hand-tuned", "duration": 0.5, "output_period": 0.001})
    coarse = simulate(
        {"preset": "hand-tuned", "duration": 0.5, "control_period": 0.01, "output_period": 0.01}
    )
    # Same first decision, then the slower controller lags: ZOH is not the continuous law.
    assert fine.trajectory.u[0] == pytest.approx(coarse.trajectory.u[0])
    assert fine.trajectory.x[10] != pytest.approx(coarse.trajectory.x[1], abs=1e-9)


def test_actuator_limit_bounds_the_force():
    result = simulate({"preset": "hand-tuned", "controller": {"u_max": 50.0}, "duration": 5.0})
    assert max(abs(u) for u in result.trajectory.u) <= 50.0
    assert result.metrics.peak_force == pytest.approx(50.0)


def test_adaptive_gain_only_grows():
    g_hat = np.array(simulate({"preset": "scenario-2"}).trajectory.g_hat)
    assert g_hat[0] == 0.0
    assert np.all(np.diff(g_hat) >= 0.0)


def test_a_run_that_blows_up_stops_with_finite_numbers():
    result = simulate(
        {
            "controller": {"kind": "lqr", "q": [1e9, 1e9, 1e9, 1e9], "r": 1e-9},
            "initial_state": {"theta": 1.4},
            "duration": 5.0,
            "control_period": 0.05,
            "output_period": 0.05,
        }
    )
    assert result.status == "diverged"
    assert "grew without bound" in result.reason
    text = result.model_dump_json()
    assert "NaN" not in text and "Infinity" not in text


def test_metrics_of_a_known_run():
    result = simulate(
        {"controller": {"kind": "none"}, "initial_state": {"theta": 0.0, "x": 2.0}, "duration": 3.0}
    )
    m = result.metrics
    assert result.status == "completed"  # at rest, but 2 m from the set-point
    assert m.peak_force == 0.0 and m.control_energy == 0.0
    assert m.iae_x == pytest.approx(6.0) and m.iae_theta == 0.0
    assert m.max_cart_excursion == 2.0 and m.settling_time is None


def test_settling_time_is_when_the_error_last_left_the_band():
    result = simulate({"preset": "hand-tuned"})
    t, e = error(result)
    settled = result.metrics.settling_time
    assert np.all(e[t >= settled] <= 1e-3)
    assert np.any(e[(t < settled) & (t >= settled - 0.1)] > 1e-3 * 0.9)


def test_noise_is_reproducible_from_its_seed():
    request = {
        "preset": "hand-tuned",
        "duration": 5.0,
        "disturbance": {"kind": "noise", "amplitude": 2.0, "seed": 7},
    }
    first, again = simulate(request), simulate(request)
    other = simulate({**request, "disturbance": {**request["disturbance"], "seed": 8}})
    assert first.trajectory.x == again.trajectory.x
    assert first.trajectory.x != other.trajectory.x


# --- time per decade ------------------------------------------------------------------------

LEVELS = (1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)


def last_times_above(result) -> list[float | None]:
    """By hand from a dense trajectory (one sample per control period): per level, the last
    sample time whose error is above it; None if the last sample is; 0 if none is."""
    t, e = error(result)
    times = []
    for level in LEVELS:
        above = np.flatnonzero(e > level)
        if above.size and above[-1] == len(t) - 1:
            times.append(None)
        else:
            times.append(float(t[above[-1]]) if above.size else 0.0)
    return times


def decade_times(result) -> np.ndarray:
    """Seconds from each level to the next, for the levels the run reached."""
    times = [d.time for d in result.metrics.error_decades if d.time is not None]
    return np.diff(times)


@pytest.mark.parametrize(
    "request_",
    [
        {"preset": "hand-tuned", "controller": {"gamma": 0.0}, "duration": 25.0},
        {"preset": "lqr-baseline", "duration": 12.0},  # stops before the smallest levels
    ],
)
def test_error_decades_agree_with_a_hand_computation_on_a_dense_trajectory(request_):
    result = simulate({**request_, "output_period": 0.001})
    decades = result.metrics.error_decades
    assert [d.level for d in decades] == list(LEVELS)
    assert [d.time for d in decades] == pytest.approx(last_times_above(result), abs=1e-12)


def test_error_decades_are_null_when_a_level_is_never_left_and_zero_when_never_exceeded():
    lqr = simulate({"preset": "lqr-baseline", "duration": 12.0}).metrics.error_decades
    assert lqr[0].time is not None and lqr[-1].time is None
    at_rest = simulate(
        {"controller": {"kind": "none"}, "initial_state": {"theta": 0.0, "x": 0.0}, "duration": 1}
    )
    assert [d.time for d in at_rest.metrics.error_decades] == [0.0] * len(LEVELS)
    away = simulate(
        {"controller": {"kind": "none"}, "initial_state": {"theta": 0.0, "x": 2.0}, "duration": 1}
    )
    assert [d.time for d in away.metrics.error_decades] == [None] * len(LEVELS)


def test_a_diverged_run_has_no_error_decades():
    decades = simulate({"preset": "paper-gains"}).metrics.error_decades
    assert [d.time for d in decades] == [None] * len(LEVELS)


def test_decade_times_shrink_under_the_finite_time_law_and_stay_constant_under_lqr():
    finite = decade_times(simulate({"preset": "hand-tuned", "controller": {"gamma": 0.0}}))
    lqr = decade_times(simulate({"preset": "lqr-baseline"}))
    assert len(finite) >= 6 and len(lqr) >= 6
    tail = finite[1:6]  # from 1e-2 down: each decade takes at least 15 % less than the last
    assert np.all(tail[1:] < 0.85 * tail[:-1])
    assert np.ptp(lqr[1:6]) < 0.05 * lqr[1:6].mean()  # exponential: the same time each


# --- kicks ----------------------------------------------------------------------------------

KICK = {"time": 1.0, "force": 20.0, "duration": 0.1}


def test_a_kick_changes_the_run_from_its_time_on_and_not_before():
    base = {"preset": "hand-tuned", "duration": 3.0}
    calm, kicked = columns(simulate(base)), columns(simulate({**base, "kicks": [KICK]}))
    before, after = calm["t"] <= 1.0, calm["t"] > 1.0
    for name in ("x", "x_dot", "theta", "theta_dot", "u"):
        np.testing.assert_array_equal(kicked[name][before], calm[name][before], err_msg=name)
        assert np.all(kicked[name][after][:5] != calm[name][after][:5]), name


def test_kicks_add_up():
    base = {"preset": "hand-tuned", "duration": 2.0}
    one = columns(simulate({**base, "kicks": [KICK]}))
    halves = [{**KICK, "duration": 0.05}, {**KICK, "time": 1.05, "duration": 0.05}]
    two = columns(simulate({**base, "kicks": halves}))
    for name in ("x", "x_dot", "theta", "theta_dot", "u"):
        np.testing.assert_allclose(two[name], one[name], rtol=0, atol=1e-9, err_msg=name)


def horizontal_momentum(c: dict[str, np.ndarray], M=2.0, m=1.0, l=0.5) -> np.ndarray:
    """(M + m)ẋ + m l θ̇ cos θ: only external horizontal forces change it (8.71)."""
    return (M + m) * c["x_dot"] + m * l * c["theta_dot"] * np.cos(c["theta"])


@pytest.mark.parametrize("start", [1.0, 1.00037])
def test_a_kick_changes_the_momentum_by_its_impulse(start):
    # No controller, pole hanging at rest: the 20 N, 0.1 s pulse is the only horizontal force,
    # so the cart–pole's horizontal momentum steps from 0 to 2 N·s and stays there, whether
    # or not the pulse starts on a control instant.
    result = simulate(
        {
            "controller": {"kind": "none"},
            "initial_state": {"x": 0.0, "x_dot": 0.0, "theta": math.pi, "theta_dot": 0.0},
            "kicks": [{**KICK, "time": start}],
            "duration": 2.0,
            "output_period": 0.001,
        }
    )
    c = columns(result)
    p = horizontal_momentum(c)
    assert np.all(np.abs(p[c["t"] <= 1.0]) < 1e-15)  # sin(π) is not exactly 0 in floats
    after = p[c["t"] >= start + 0.1 + 0.001]
    assert after == pytest.approx(2.0, abs=1e-9)


# --- the force's envelope -------------------------------------------------------------------


def test_the_envelope_bounds_u_over_each_output_bin():
    base = {"preset": "hand-tuned", "duration": 2.0}
    dense = columns(simulate({**base, "output_period": 0.001}))
    coarse = columns(simulate({**base, "output_period": 0.01}))
    u = dense["u"]
    bins = [u[k : k + 10] for k in range(0, len(u) - 1, 10)] + [u[-1:]]
    np.testing.assert_array_equal(coarse["u_min"], [b.min() for b in bins])
    np.testing.assert_array_equal(coarse["u_max"], [b.max() for b in bins])
    np.testing.assert_array_equal(dense["u_min"], u)
    np.testing.assert_array_equal(dense["u_max"], u)


def test_the_envelope_shows_the_chattering_that_sampled_u_aliases():
    # Between 0.67 and 0.76 s of hand-tuned, u alternates every control period between about
    # +8 and −6 N. Samples every 10 ms all fall on the same phase of it, so u alone is smooth;
    # the envelope shows the 14 N band.
    c = columns(simulate({"preset": "hand-tuned", "duration": 1.0, "output_period": 0.01}))
    window = (c["t"] >= 0.67) & (c["t"] < 0.76)
    band = (c["u_max"] - c["u_min"])[window]
    assert band.min() > 10.0 and band.max() > 14.0
    assert np.abs(np.diff(c["u"][window], 2)).max() < 1.0


# --- ending a run once it has settled for good ----------------------------------------------


def outcome(request: dict, stop_when_settled: bool):
    from cartpole_ftc.results import resolve
    from cartpole_ftc.simulator import run

    return run(resolve(request), stop_when_settled=stop_when_settled)


STARTS = [(x, theta) for x in (-2.0, 0.0, 1.5) for theta in (-1.2, -0.3, 0.6, 1.3)]


@pytest.mark.parametrize("preset", ["scenario-1", "hand-tuned"])
def test_a_run_ended_once_settled_has_the_full_runs_status_settling_time_and_peak(preset):
    ended = 0
    for x, theta in STARTS:
        request = {"preset": preset, "duration": 20.0, "initial_state": {"x": x, "theta": theta}}
        full, early = outcome(request, False), outcome(request, True)
        assert (early.status, early.settling_time) == (full.status, full.settling_time)
        assert early.peak_force == full.peak_force
        assert early.max_cart_excursion == full.max_cart_excursion
        if early.status != "converged":
            assert early.stop_time == full.stop_time  # a diverged run ends where it did
        elif early.stop_time < 20.0:
            ended += 1
            assert early.samples[-1, 0] == early.stop_time  # the last instant is a row
            assert early.stop_time >= early.settling_time + 1.0  # held quiet for 1 s
            assert early.control_energy < full.control_energy
            whole = early.samples.shape[0] - 2  # the last bin before the end may be cut short
            assert np.array_equal(early.samples[:whole], full.samples[:whole])
    assert ended >= 6


def test_a_run_is_not_ended_before_its_disturbance_and_kicks_are_over():
    # scenario-2 settles at 3.6 s, long before its disturbance acts (20 s ≤ t < 35 s)
    disturbed = outcome({"preset": "scenario-2"}, True)
    assert 36.0 <= disturbed.stop_time < 40.0
    kicked = {"preset": "scenario-1", "kicks": [{"time": 10.0, "force": 20.0, "duration": 0.1}]}
    early = outcome(kicked, True)
    assert early.stop_time > 11.1
    assert early.settling_time == outcome(kicked, False).settling_time > 10.0
    forever = {"preset": "scenario-2", "disturbance": {"t_end": None}}
    assert outcome(forever, True).stop_time == 40.0  # a disturbance that never ends


@pytest.mark.parametrize("gamma", [0.0, 1.0])
def test_an_early_end_keeps_the_decades_down_to_its_quiet_level_only(gamma):
    request = {"preset": "scenario-1", "controller": {"gamma": gamma}}
    full, early = outcome(request, False), outcome(request, True)
    assert early.stop_time < 40.0
    assert early.error_decades[:5] == full.error_decades[:5]  # down to 1e-5
    assert all(t is None for _, t in early.error_decades[5:])  # not watched long enough


# --- the bench: friction, inertia and the rig in the loop ------------------------------------

RIGID = {"pole_inertia": 0.02, "cart_friction": 1.5, "cart_coulomb": 0.8, "pivot_friction": 0.03}


def rigid_rates(t, s):
    """The uncontrolled cart–pole with J and friction, from its Lagrangian, independently."""
    M, m, l, g = 2.0, 1.0, 0.5, 9.81
    J, b, F_c, c = (RIGID[k] for k in RIGID)
    x_dot, theta, theta_dot = s[1], s[2], s[3]
    mass = np.array([[M + m, m * l * math.cos(theta)], [m * l * math.cos(theta), m * l * l + J]])
    friction = b * x_dot + F_c * math.tanh(x_dot / 0.01)
    rhs = [m * l * theta_dot**2 * math.sin(theta) - friction, m * g * l * math.sin(theta)]
    rhs[1] -= c * theta_dot
    x_ddot, theta_ddot = np.linalg.solve(mass, rhs)
    return [x_dot, x_ddot, theta_dot, theta_ddot]


def test_agrees_with_dop853_on_an_uncontrolled_run_with_inertia_and_friction():
    start = [0.1, 0.8, 2.0, 3.0]
    result = simulate(
        {
            "plant": RIGID,
            "controller": {"kind": "none"},
            "initial_state": dict(zip(("x", "x_dot", "theta", "theta_dot"), start, strict=True)),
            "duration": 5.0,
            "output_period": 0.01,
        }
    )
    t = np.array(result.trajectory.t)
    solution = solve_ivp(rigid_rates, (0, 5.0), start, "DOP853", t, rtol=1e-12, atol=1e-12)
    ours = columns(result)
    ours_states = np.column_stack([ours["x"], ours["x_dot"], ours["theta"], ours["theta_dot"]])
    np.testing.assert_allclose(ours_states, solution.y.T, atol=1e-7)
    e = energy(ours_states, 2.0, 1.0, 0.5, 9.81, RIGID["pole_inertia"])
    assert e[-1] < e[0] - 1.0  # the friction really acted (it took out more than 1 J)


def test_a_coasting_cart_trips_at_the_end_of_the_track_when_it_gets_there():
    # The pole hangs at rest, no force: the cart coasts at v0, so it passes the limit at
    # (limit − x0)/v0, and the run ends at the first control instant after that.
    x0, v0, limit = 0.1, 0.3, 0.35
    result = simulate(
        {
            "controller": {"kind": "none"},
            "initial_state": {"x": x0, "x_dot": v0, "theta": math.pi, "theta_dot": 0.0},
            "rig": {"track": {"half_length": limit}},
            "duration": 3.0,
        }
    )
    assert result.status == "tripped"
    arrival = (limit - x0) / v0
    assert arrival < result.t_end <= arrival + 0.001
    assert result.trajectory.t[-1] == result.t_end and result.trajectory.x[-1] > 0.35
    assert result.reason.startswith("the cart reached the end of the track (half_length 0.35 m)")
    assert f"at t = {result.t_end:.4g} s" in result.reason
    assert result.metrics.settling_time is None
    assert result.metrics.max_cart_excursion == result.trajectory.x[-1]
    assert all(d.time is None for d in result.metrics.error_decades)


def test_the_watchdog_trips_when_the_pole_falls_past_its_angle():
    result = simulate(
        {
            "controller": {"kind": "none"},
            "initial_state": {"x": 0.0, "theta": 0.05},
            "rig": {"angle_limit": 0.3},
        }
    )
    assert result.status == "tripped" and "angle_limit (0.3 rad)" in result.reason
    assert abs(result.trajectory.theta[-1]) > 0.3 >= abs(result.trajectory.theta[-2])


IDEAL_RIG = {"track": None, "angle_limit": None, "actuator": None, "sensors": None, "delay": 0}


@pytest.mark.parametrize("preset", ["scenario-2", "lqr-baseline", "paper-gains"])
def test_an_ideal_rig_computes_exactly_the_numbers_of_no_rig_and_shows_the_true_state(preset):
    bare = simulate({"preset": preset, "duration": 10.0})
    rigged = simulate({"preset": preset, "duration": 10.0, "rig": IDEAL_RIG})
    for name in TRAJECTORY_COLUMNS:
        assert getattr(rigged.trajectory, name) == getattr(bare.trajectory, name), name
    assert rigged.metrics == bare.metrics and rigged.status == bare.status
    c = columns(rigged, TRAJECTORY_COLUMNS + MEASURED_COLUMNS)
    for seen, true in zip(MEASURED_COLUMNS, ("x", "theta", "x_dot", "theta_dot"), strict=True):
        np.testing.assert_array_equal(c[seen], c[true])
    assert bare.trajectory.x_measured is None  # and no rig, no such columns
    assert "x_measured" not in bare.model_dump_json()


SENSED = {
    "preset": "lqr-baseline",
    "initial_state": {"x": 0.1, "theta": 0.1},
    "duration": 5.0,
    "output_period": 0.001,
    "rig": {
        "sensors": {
            "cart_resolution": 1e-3,
            "angle_resolution": 2 * math.pi / 4096,
            "noise": {"x": 2e-3, "theta": 1e-3},
            "seed": 5,
            "velocity": {"kind": "filtered_difference", "cutoff": 20.0, "damping": 0.7},
        }
    },
}


def test_the_measured_columns_are_whole_counts_of_the_encoders():
    c = columns(simulate(SENSED), ("x", "x_measured", "theta", "theta_measured"))
    for name, resolution in (("x_measured", 1e-3), ("theta_measured", 2 * math.pi / 4096)):
        counts = np.rint(c[name] / resolution)
        np.testing.assert_array_equal(counts * resolution, c[name])
        assert len(np.unique(counts)) > 5  # they really do move
    assert np.any(c["x_measured"] != c["x"])


def test_the_same_seed_gives_the_same_run_and_another_seed_another():
    first, again = simulate(SENSED), simulate(SENSED)
    other = simulate({**SENSED, "rig": {"sensors": {**SENSED["rig"]["sensors"], "seed": 6}}})
    assert first.trajectory == again.trajectory and first.metrics == again.metrics
    assert first.trajectory.x_measured != other.trajectory.x_measured
    assert first.trajectory.x != other.trajectory.x  # the controller saw, and did, otherwise


def test_the_controller_sees_only_the_sensors():
    # The LQR's force at t = 0 is −K·(what it measured), not −K·(the true state); the
    # filtered velocities start at rest whatever the true ones are.
    sensed = simulate({**SENSED, "initial_state": {"x": 0.1, "x_dot": 0.3, "theta": 0.1}})
    c = columns(sensed, ("u", "x_measured", "theta_measured", "x_dot_estimated"))
    K = lqr_gain(2.0, 1.0, 0.5, 9.81, [1.0, 1.0, 10.0, 1.0], 0.01)
    assert c["x_dot_estimated"][0] == 0.0
    seen = [c["x_measured"][0], 0.0, c["theta_measured"][0], 0.0]
    assert c["u"][0] == pytest.approx(-float(K @ seen), rel=1e-12)


def test_a_delay_applies_the_same_forces_later():
    base = {"preset": "hand-tuned", "duration": 1.0, "output_period": 0.001}
    delayed = columns(simulate({**base, "rig": {"delay": 3}}))
    assert np.all(delayed["u"][:3] == 0.0)
    first = columns(simulate(base))["u"][0]
    assert delayed["u"][3] == pytest.approx(first, rel=1e-6)  # the state barely moved by then


def test_a_force_actuator_limits_the_force_and_counts_the_saturated_periods():
    result = simulate({"preset": "hand-tuned", "rig": {"actuator": {"kind": "force", "limit": 60}}})
    u = np.array(result.trajectory.u)
    assert np.max(np.abs(u)) == 60.0 and result.metrics.peak_force == 60.0
    dense = simulate(
        {
            "preset": "hand-tuned",
            "rig": {"actuator": {"kind": "force", "limit": 60}},
            "output_period": 0.001,
        }
    )
    at_limit = np.abs(np.array(dense.trajectory.u[:-1])) == 60.0
    assert result.metrics.saturation == pytest.approx(at_limit.mean(), abs=1e-12)
    assert 0 < result.metrics.saturation < 0.1


def test_a_dc_motor_gives_the_force_asked_for_until_its_voltage_limit():
    motor = {"kind": "dc_motor", "voltage_limit": 10.0, "force_per_volt": 1.72, "back_emf": 7.7}
    base = {"preset": "lqr-baseline", "initial_state": {"x": 0.1, "theta": 0.02}, "duration": 3}
    c = columns(simulate({**base, "output_period": 0.001, "rig": {"actuator": motor}}))
    # With the true velocity measured the amplifier cancels the back-EMF: at every sample
    # instant the cart gets the LQR's force for the state it is in (the force then falls
    # within the period as the cart speeds up).
    K = lqr_gain(2.0, 1.0, 0.5, 9.81, [1.0, 1.0, 10.0, 1.0], 0.01)
    asked = -(np.column_stack([c["x"], c["x_dot"], c["theta"], c["theta_dot"]]) @ K)
    np.testing.assert_allclose(c["u"], asked, rtol=1e-9, atol=1e-12)
    assert np.max(np.abs(c["x_dot"])) > 0.05  # the back-EMF had something to cancel
    stalled = simulate(
        {**base, "initial_state": {"x": 0.1, "theta": 0.3}, "rig": {"actuator": motor}}
    )
    assert stalled.metrics.peak_force <= 17.2 + 1e-9 and stalled.metrics.saturation > 0


def test_the_last_quarters_metrics_of_a_known_run():
    # At rest 2 cm from the set-point: the force is constant, so it never jumps, and the
    # error is 0.02 m and 0 rad throughout the last quarter.
    m = simulate(
        {
            "controller": {"kind": "none"},
            "initial_state": {"x": 0.02, "theta": 0.0},
            "duration": 4.0,
        }
    ).metrics
    assert m.chatter == 0.0 and m.saturation == 0.0
    assert m.steady_rms.x == pytest.approx(0.02) and m.steady_rms.theta == 0.0


def test_chatter_is_the_rms_of_the_forces_jumps_over_the_last_quarter():
    result = simulate({"preset": "hand-tuned", "duration": 4.0, "output_period": 0.001})
    c = columns(result)
    last = c["t"][:-1] >= 3.0  # the applied forces of the last quarter's periods
    jumps = np.diff(c["u"][:-1])[last[1:]]
    assert result.metrics.chatter == pytest.approx(np.sqrt(np.mean(jumps**2)), rel=1e-9)
    rms = np.sqrt(np.mean(c["theta"][c["t"] >= 3.0] ** 2))
    assert result.metrics.steady_rms.theta == pytest.approx(rms, rel=1e-9)


def test_a_run_that_stops_before_its_last_quarter_has_no_steady_metrics():
    m = simulate({"preset": "paper-gains"}).metrics
    assert m.chatter is None and m.steady_rms is None


def test_the_settling_tolerance_is_the_requests():
    loose = simulate({"preset": "hand-tuned", "settling_tolerance": 0.05}).metrics
    tight = simulate({"preset": "hand-tuned"}).metrics
    assert loose.settling_tolerance == 0.05 and tight.settling_tolerance == 1e-3
    assert loose.settling_time < tight.settling_time
