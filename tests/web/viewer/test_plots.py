"""Facts about the charts' data: decimation keeps the extremes within the point budget."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import viser

from cartpole_ftc.batch import apply_overrides
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import DEFAULT_BETA
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer.plots import (
    CHARTS,
    ENERGY,
    MAX_POINTS,
    MODES,
    PADDING,
    PREVIEWS,
    U_ENVELOPE,
    WHEEL_CHARTS,
    X_THETA,
    ChartSet,
    Prefixes,
    axis_ticks,
    bucket_width,
    chart_data,
    chart_values,
    decimate,
    force_limit,
    gap_starts,
    prefix_data,
    scales_and_axes,
    series_of,
    settled_change,
    time_scale,
    torque_limit,
    varying,
    wheel_speed_limit,
)
from cartpole_ftc.viewer.recording import Recording
from tests.support.swing_ups import FIXED_TARGET_SWING

FIXED = {"controller": {"swing": FIXED_TARGET_SWING}}


def test_short_runs_are_not_decimated():
    assert bucket_width(MAX_POINTS, 4) == 1
    assert np.array_equal(decimate(np.zeros((10, 2)), 1), np.arange(10))


@pytest.mark.parametrize("series", [1, 2, 4])
@pytest.mark.parametrize("rows", [1201, 4001, 60001])
def test_a_whole_run_fits_the_point_budget(rows, series):
    values = np.random.default_rng(1).standard_normal((rows, series))
    keep = decimate(values, bucket_width(rows, series))
    assert len(keep) <= MAX_POINTS
    assert keep[0] == 0 and keep[-1] == rows - 1
    assert np.all(np.diff(keep) > 0)


def test_every_peak_survives_decimation():
    t = np.linspace(0, 40, 4001)
    values = np.column_stack([np.sin(7 * t), np.where(np.arange(4001) == 2345, 50.0, 0.0)])
    keep = decimate(values, bucket_width(4001, 2))
    assert values[keep, 0].max() == values[:, 0].max()
    assert values[keep, 0].min() == values[:, 0].min()
    assert 2345 in keep


def test_nan_values_do_not_hide_the_finite_ones():
    values = np.array([[1.0], [np.nan], [np.nan], [np.nan], [5.0], [np.nan], [-3.0], [0.0]])
    keep = decimate(values, 4)
    assert {0, 4, 6, 7} <= set(keep.tolist())


def test_bucket_edges_do_not_move_as_the_run_grows():
    values = np.random.default_rng(2).standard_normal((4001, 1))
    width = bucket_width(4001, 1)
    early = decimate(values[:2000], width)
    later = decimate(values[:3000], width)
    whole_buckets = early[early < (2000 // width) * width]
    assert set(whole_buckets.tolist()) <= set(later.tolist())


def test_chart_data_is_time_then_one_array_per_line_up_to_the_rows_asked():
    recording = Recording.of(resolve({"preset": "scenario-2"}))
    data = chart_data(recording, chart_values(recording, X_THETA), 500, 1)
    assert len(data) == 5  # t, x, θ and the measured x, θ (none on the ideal bench)
    assert np.array_equal(data[0], recording.t[:500])
    assert np.array_equal(data[1], recording.column("x")[:500])


def test_a_reference_adds_a_twin_per_line_on_the_runs_times_and_ends_where_it_ends():
    recording = Recording.of(resolve({"preset": "hand-tuned"}))
    reference = Recording.of(resolve({"preset": "hand-tuned", "duration": 10.0}))
    values = chart_values(recording, X_THETA, reference)
    assert values.shape == (len(recording.t), 6)  # the measured lines have no twins
    early = recording.t <= 10.0
    assert np.allclose(values[early, 4], values[early, 0])  # the same run, dashed
    assert np.isnan(values[~early, 4]).all()
    series = series_of(X_THETA, True)
    assert [s["label"] for s in series[5:]] == ["reference x (m)", "reference θ (rad)"]
    assert all(s["dash"] and s["stroke"] == "#868e96" for s in series[5:])


def test_x_and_theta_share_their_zero_line():
    recording = Recording.of(resolve({"preset": "hand-tuned"}))
    (x_axis, theta_axis) = axis_ticks(X_THETA, chart_values(recording, X_THETA))
    for axis in (x_axis, theta_axis):
        assert axis.low == -axis.high and 0.0 in axis.splits


def test_u_is_an_envelope_whose_band_holds_every_control_period():
    recording = Recording.of(resolve({"preset": "hand-tuned", "duration": 2.0}))
    values = chart_values(recording, U_ENVELOPE)
    assert (values[:, 0] >= values[:, 1]).all()
    # the period-2 chattering of the first second is a band ~14 N wide, not a line
    first_second = recording.t < 1.0
    assert (values[first_second, 0] - values[first_second, 1]).max() > 10.0
    assert (values[:, 0] >= recording.column("u")).all()


@pytest.mark.parametrize(
    ("preset", "charts"),
    [
        ("paper-gains", tuple(c for c in CHARTS if c not in WHEEL_CHARTS)),
        ("wheel-catch", WHEEL_CHARTS),
    ],
)
def test_every_y_axis_is_wide_enough_for_its_labels_and_leaves_room_at_the_top(preset, charts):
    recording = Recording.of(resolve({"preset": preset}))
    for chart in charts:
        _, axes = scales_and_axes(
            chart, recording.end, axis_ticks(chart, chart_values(recording, chart))
        )
        for axis in (a for a in axes[1:] if a.get("show", True)):  # the mode strip's is hidden
            assert axis["size"] >= 7 * max(len(v) for v in axis["values"])
    assert PADDING[0] >= 10


def test_every_chart_names_units_on_its_axes():
    for chart in CHARTS:
        assert all("(" in line.label for line in chart.lines)
        assert all("(" in label for _, label in chart.axes)


def test_the_time_axis_spans_the_whole_run_and_is_not_a_date():
    scale = time_scale(40.0)["x"]
    assert scale["time"] is False and scale["range"] == (0.0, 40.0)


@pytest.mark.parametrize("width", [1, 2, 7, 13])
def test_a_growing_run_is_decimated_as_if_each_prefix_were_decimated_afresh(width):
    values = np.random.default_rng(2).standard_normal((500, 3))
    values[40:90, 1] = np.nan  # z is undefined while |θ| ≥ π/2
    values[100:140] = np.nan
    prefixes = Prefixes(values, width)
    for rows in [1, 2, 3, 12, 13, 14, 99, 100, 101, 139, 140, 141, 499, 500]:
        assert np.array_equal(prefixes.keep(rows), decimate(values[:rows], width)), rows


def test_prefix_data_is_chart_data():
    recording = Recording.of(resolve({"preset": "scenario-2"}))
    width = bucket_width(len(recording.t), len(X_THETA.lines))
    values = chart_values(recording, X_THETA)
    prefixes = Prefixes(values, width)
    for rows in (1, 500, 2345, len(recording.t)):
        fast = prefix_data(recording, prefixes, rows)
        slow = chart_data(recording, values, rows, width)
        assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(fast, slow, strict=True))


def test_g_hat_s_change_once_settled_is_drawn_in_millinewtons_on_its_own_axis():
    hand_tuned = {"beta": list(DEFAULT_BETA)}
    recording = Recording.of(resolve({"preset": "scenario-2", "controller": hand_tuned}))
    change = settled_change(recording)
    start = int(np.searchsorted(recording.t, recording.run.settling_time))
    assert np.isnan(change[:start]).all() and change[start] == 0.0
    g_hat = recording.column("g_hat")
    assert change[-1] == pytest.approx((g_hat[-1] - g_hat[start]) * 1e3)
    assert 0.05 < change[-1] < 0.1  # 0.21885 → 0.21893 N under the 1 N disturbance
    chart = CHARTS[-1]
    _, g_axis = axis_ticks(chart, chart_values(recording, chart))
    assert g_axis.high - g_axis.low < 0.2
    never = Recording.of(resolve({"preset": "hand-tuned", "duration": 2.0}))
    assert np.isnan(settled_change(never)).all()


def test_the_actuator_limit_is_the_rigs_force_its_motor_at_rest_or_the_controllers_clip():
    motor = resolve({"preset": "ip02"})
    assert force_limit(motor) == pytest.approx((17.2, "the motor at rest, 10 V"))
    assert force_limit(resolve({"preset": "chapter-bench"})) == (30.0, "the rig's force limit")
    clipped = resolve({"preset": "scenario-1", "controller": {"u_max": 50.0}})
    assert force_limit(clipped) == (50.0, "the controller's clip u_max")
    assert force_limit(resolve({"preset": "scenario-1"})) is None


def test_the_u_chart_bands_the_limit_and_its_legend_says_what_sets_it():
    recording = Recording.of(resolve({"preset": "ip02", "duration": 2.0}))
    values = chart_values(recording, U_ENVELOPE)
    assert np.all(values[:, 2] == pytest.approx(17.2)) and np.all(values[:, 3] == -values[:, 2])
    assert (values[:, 0] <= 17.2 + 1e-9).all()  # the cart never gets more than at rest
    labels = [s["label"] for s in series_of(U_ENVELOPE, False, recording)]
    assert labels[3:5] == ["+limit 17.2 N (the motor at rest, 10 V)", "−limit 17.2 N"]
    assert (2, 3) in [band[:2] for band in U_ENVELOPE.bands]
    ideal = Recording.of(resolve({"preset": "scenario-1", "duration": 2.0}))
    assert np.isnan(chart_values(ideal, U_ENVELOPE)[:, 2:]).all()  # nothing drawn
    assert [s["label"] for s in series_of(U_ENVELOPE, False, ideal)[3:]] == [
        "+limit: none",
        "−limit: none",
    ]


def test_the_measured_states_are_counts_drawn_over_the_true_ones_only_when_asked():
    recording = Recording.of(resolve({"preset": "ip02", "duration": 2.0}))
    assert recording.sensed
    assert np.isnan(chart_values(recording, X_THETA)[:, 2:]).all()  # not asked for
    values = chart_values(recording, X_THETA, measured=True)
    counts = values[:, 2] / recording.request.rig.sensors.cart_resolution
    assert np.allclose(counts, np.round(counts), atol=1e-6)  # what an encoder gives
    assert np.abs(values[:, 3] - values[:, 1]).max() <= 2 * math.pi / 4096  # within a count
    shown = [s.get("show") for s in series_of(X_THETA, False, recording, measured=True)[3:]]
    assert shown == [True, True]
    hidden = [s.get("show") for s in series_of(X_THETA, False, recording)[3:]]
    assert hidden == [False, False]
    ideal = Recording.of(resolve({"preset": "scenario-1", "duration": 1.0}))
    assert not ideal.sensed
    assert np.isnan(chart_values(ideal, X_THETA, measured=True)[:, 2:]).all()
    asked = [s.get("show") for s in series_of(X_THETA, False, ideal, measured=True)[3:]]
    assert asked == [False, False]  # nothing measured to draw


def test_columns_that_do_not_vary_cost_one_row_a_bucket_not_two_each():
    recording = Recording.of(resolve({"preset": "ip02", "duration": 40.0}))
    values = chart_values(recording, U_ENVELOPE)  # u's envelope and the two limit lines
    assert varying(values) == (2, 1)
    width = bucket_width(len(recording.t), 2, extra=1)
    assert width < bucket_width(len(recording.t), 4)
    assert len(decimate(values, width)) <= MAX_POINTS
    assert varying(chart_values(recording, X_THETA)) == (2, 1)  # the measured lines hidden


def joined_across_a_gap(values: np.ndarray, keep: np.ndarray) -> list[tuple[int, int, int]]:
    """(series, row, row) of every two kept rows, finite and next to each other among the
    kept ones, between which ``values`` has a NaN: a line uPlot would draw across a gap."""
    joined = []
    for k in range(values.shape[1]):
        for a, b in itertools.pairwise(keep):
            pair = values[[a, b], k]
            if np.isfinite(pair).all() and np.isnan(values[a:b, k]).any():
                joined.append((k, int(a), int(b)))
    return joined


@pytest.mark.parametrize("width", [2, 7, 50])
def test_decimation_keeps_a_null_inside_every_gap_so_no_line_crosses_one(width):
    rng = np.random.default_rng(5)
    values = rng.standard_normal((3000, 3))
    for start in rng.integers(0, 2990, 40):  # gaps of 1 to 9 rows, shorter than a bucket
        values[start : start + rng.integers(1, 10), rng.integers(0, 3)] = np.nan
    keep = decimate(values, width)
    assert joined_across_a_gap(values, keep) == []
    assert set(gap_starts(values).tolist()) <= set(keep.tolist())
    prefixes = Prefixes(values, width)
    for rows in (5, 1234, 2999, 3000):
        assert np.array_equal(prefixes.keep(rows), decimate(values[:rows], width)), rows


def test_a_run_with_many_gaps_still_fits_the_point_budget():
    values = np.random.default_rng(6).standard_normal((60001, 2))
    values[::300, 0] = np.nan  # 201 gaps
    gaps = len(gap_starts(values))
    keep = decimate(values, bucket_width(60001, 2, gaps=gaps))
    assert gaps == 200 and len(keep) <= MAX_POINTS  # row 0 is no gap: nothing before it


@pytest.fixture(scope="module")
def swung() -> Recording:
    """The ip02-swing-up preset: hanging at rest, caught at t ≈ 9.71 s."""
    return Recording.of(resolve({"preset": "ip02-swing-up"}))


def _caught_at(recording: Recording) -> float:
    """The run's first catch, s, as the simulator counts it."""
    return run(recording.request).swing[2]


def test_a_swing_up_draws_theta_wrapped_and_never_strokes_from_plus_to_minus_pi(swung):
    values = chart_values(swung, X_THETA)
    theta = values[:, 1]
    assert np.nanmax(np.abs(theta)) <= math.pi
    assert np.nanmax(np.abs(swung.column("theta"))) > 5  # recorded unwrapped, past 3π/2
    keep = decimate(values, bucket_width(len(swung.t), *varying(values)))
    drawn = theta[keep]
    finite_pairs = np.isfinite(drawn[:-1]) & np.isfinite(drawn[1:])
    assert np.abs(np.diff(drawn))[finite_pairs].max() < math.pi / 2
    assert joined_across_a_gap(values, keep) == []
    labels = [s["label"] for s in series_of(X_THETA, False, swung)]
    assert labels[2] == "θ wrapped to (−π, π] (rad)"
    other = Recording.of(resolve({"preset": "ip02"}))
    assert [s["label"] for s in series_of(X_THETA, False, other)][2] == "θ (rad)"
    assert np.array_equal(chart_values(other, X_THETA)[:, 1], other.column("theta"))


def test_a_swing_up_s_z_are_gaps_while_it_swings_and_drawn_once_caught(swung):
    z_chart = CHARTS[3]
    assert z_chart.title.startswith("Normal form z1")
    values = chart_values(swung, z_chart)
    swinging = swung.column("mode") == 0
    assert np.isnan(values[swinging]).all()  # gaps, not zeros
    assert np.isfinite(values[~swinging]).all()
    keep = decimate(values, bucket_width(len(swung.t), *varying(values)))
    t, *series = chart_data(swung, values, len(swung.t), bucket_width(len(swung.t), 4))
    assert all(np.isnan(column[t < _caught_at(swung)]).all() for column in series)
    assert joined_across_a_gap(values, keep) == []


def test_the_mode_strip_and_energy_charts_are_a_swing_up_s_alone(swung):
    assert MODES.shown_for(swung) and ENERGY.shown_for(swung)
    other = Recording.of(resolve({"preset": "scenario-1"}))
    assert not MODES.shown_for(other) and not ENERGY.shown_for(other)
    others = (MODES, ENERGY, *WHEEL_CHARTS)
    assert all(chart.shown_for(other) for chart in CHARTS if chart not in others)


def test_the_mode_strip_fills_swinging_then_balancing(swung):
    values = chart_values(swung, MODES)
    caught = swung.t >= _caught_at(swung)  # the first row after the catch
    assert np.all(values[~caught] == [1.0, 0.0]) and np.all(values[caught] == [0.0, 1.0])
    series = series_of(MODES, False, swung)
    assert [s["label"] for s in series[1:]] == ["swinging (mode 0)", "balancing (mode 1)"]
    assert all("fill" in s and s["width"] == 0 for s in series[1:])
    found = axis_ticks(MODES, values)[0]
    assert (found.low, found.high, found.splits) == (0.0, 1.0, ())
    scales, axes = scales_and_axes(MODES, swung.end, [found])
    assert scales["mode"]["range"] == (0.0, 1.0)
    assert axes[1] == {"scale": "mode", "show": False}  # the legend names the strips


def test_the_energy_chart_rises_from_hanging_to_the_upright_line_and_the_swing_target(swung):
    values = chart_values(swung, ENERGY)
    plant = swung.request.plant
    hanging = -2 * plant.pole_mass * plant.gravity * plant.pole_length
    assert values[0, 0] == pytest.approx(hanging, rel=1e-3)
    assert np.all(values[:, 1] == 0.0)  # the upright energy, J
    assert np.all(values[:, 2] == swung.request.controller.swing.energy_margin)
    assert abs(values[-1, 0]) < 1e-3  # balanced upright at rest: E ≈ 0
    labels = [s["label"] for s in series_of(ENERGY, False, swung)]
    target = "swing target E₀ from -0.25 J, +0.06 J a turn"  # the line is where it starts
    assert labels[1:] == ["E (J)", "upright at rest (0 J)", target]
    fixed = Recording.of(resolve(apply_overrides({"preset": "ip02-swing-up"}, FIXED)))
    assert series_of(ENERGY, False, fixed)[3]["label"] == "swing target E₀ (0.1 J)"
    found = axis_ticks(ENERGY, values)[0]
    assert found.low < hanging and found.high > 0


def test_a_wheel_run_shows_the_wheels_charts_and_none_of_the_carts():
    wheel = Recording.of(resolve({"preset": "wheel-catch"}))
    cart = Recording.of(resolve({"preset": "scenario-1"}))
    for chart in (*CHARTS, *PREVIEWS):
        if chart in WHEEL_CHARTS or chart is PREVIEWS[1]:
            assert chart.shown_for(wheel) and not chart.shown_for(cart), chart.title
        elif chart.applies is not None:
            assert not chart.shown_for(wheel), chart.title


def test_the_wheel_speed_chart_draws_the_rigs_limit_as_a_labelled_band():
    recording = Recording.of(resolve({"preset": "wheel-catch"}))
    chart = next(c for c in WHEEL_CHARTS if c.lines[0].column == "phi_dot")
    values = chart_values(recording, chart)
    assert np.array_equal(values[:, 0], recording.column("phi_dot"))
    assert (values[:, 1] == 1500.0).all() and (values[:, 2] == -1500.0).all()
    assert chart.bands == ((1, 2, chart.bands[0][2]),)
    assert "1500 rad/s" in chart.lines[1].label_for(recording)
    assert "trips" in chart.lines[1].label_for(recording)
    assert wheel_speed_limit(resolve({"preset": "wheel-catch", "rig": None})) is None


def test_the_torque_chart_is_in_newton_metres_with_the_least_of_the_two_limits():
    request = resolve({"preset": "wheel-catch"})
    assert torque_limit(request) == (0.5, "the rig's torque limit")
    clipped = resolve({"preset": "wheel-catch", "controller": {"u_max": 0.2}})
    assert torque_limit(clipped) == (0.2, "the controller's clip u_max")
    assert torque_limit(resolve({"preset": "wheel-catch", "rig": None})) is None
    chart = next(c for c in WHEEL_CHARTS if c.lines[0].column == "u_max")
    assert all("N·m" in line.label for line in chart.lines)
    recording = Recording.of(request)
    values = chart_values(recording, chart)
    assert (values[:, 0] >= values[:, 1]).all() and (values[:, 2] == 0.5).all()


def test_a_chart_set_sends_nothing_for_the_other_systems_charts():
    """Loaded with a wheel's run, the cart's charts are hidden and hold one row: their
    columns (x) are not the wheel's."""
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        charts = ChartSet(server.gui, CHARTS)
        # before a run: the cart–pole's charts but a swing-up's own, as for the default
        before = [h.visible for h in charts.handles]
        assert before == [c not in (MODES, ENERGY, *WHEEL_CHARTS) for c in CHARTS]
        wheel = Recording.of(resolve({"preset": "wheel-catch"}))
        charts.load(wheel, reference=Recording.of(resolve({"preset": "wheel-lqr"})))
        for chart, handle, values in zip(CHARTS, charts.handles, charts.values, strict=True):
            assert handle.visible == (chart in WHEEL_CHARTS), chart.title
            assert len(values) == (len(wheel.t) if chart in WHEEL_CHARTS else 1)
            assert values.shape[1] == len(handle.series) - 1  # never fewer columns than series
        assert charts.show(wheel, wheel.end) > 0
    finally:
        server.stop()
