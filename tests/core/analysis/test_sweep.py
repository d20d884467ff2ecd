"""Facts about sweeps: one field swept, each point's run and metrics."""

from __future__ import annotations

import csv
import io

import pytest
from pydantic import ValidationError

from cartpole_ftc import simulate
from cartpole_ftc.analysis.robust import corner_plants
from cartpole_ftc.analysis.sweep import SweepSpec, point_value
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.presets import HAND_TUNED_BETA
from cartpole_ftc.settings import Settings

BASE = {"preset": "scenario-1", "duration": 3.0}


def spec(axis: dict, **changes) -> SweepSpec:
    return SweepSpec.model_validate({"base": BASE, "axis": axis, **changes})


@pytest.fixture(scope="module")
def executor():
    pool = LocalExecutor(workers=2)
    yield pool
    pool.close()


def run(sweep: SweepSpec, executor, limits: Settings | None = None):
    return sweep.prepare(limits or Settings()).execute(executor)


def refusal(make) -> dict:
    with pytest.raises(ValidationError) as caught:
        make()
    return caught.value.errors()[0]


def test_a_linear_axis_steps_evenly_and_a_log_axis_by_equal_factors():
    linear = spec({"path": "initial_state.x", "from": 0, "to": 1, "steps": 5})
    assert linear.axis.values() == pytest.approx([0, 0.25, 0.5, 0.75, 1])
    log = spec({"path": "control_period", "from": 1e-4, "to": 1e-2, "steps": 3, "scale": "log"})
    assert log.axis.values() == pytest.approx([1e-4, 1e-3, 1e-2])


def test_each_point_is_the_run_of_its_value(executor):
    sweep = spec({"path": "initial_state.theta", "from": 0.2, "to": 1.0, "steps": 3})
    result = run(sweep, executor)
    assert [p.value for p in result.points] == pytest.approx([0.2, 0.6, 1.0])
    for point in result.points:
        alone = simulate({**BASE, "initial_state": {"theta": point.value}})
        assert point.status == alone.status and point.metrics == alone.metrics
    assert result.series == ["base"] and sum(result.counts.values()) == 3
    assert not result.model_pinned


def test_series_sweep_variants_of_the_base_along_the_same_axis(executor):
    axis = {"path": "initial_state.theta", "from": 0.3, "to": 0.6, "steps": 2}
    series = {"finite time": {}, "LQR": {"controller": {"kind": "lqr"}}}
    result = run(spec(axis, series=series), executor)
    assert [(p.series, p.value) for p in result.points] == [
        ("finite time", 0.3),
        ("finite time", 0.6),
        ("LQR", 0.3),
        ("LQR", 0.6),
    ]
    lqr = simulate({**BASE, "controller": {"kind": "lqr"}, "initial_state": {"theta": 0.6}})
    assert result.points[3].metrics == lqr.metrics
    assert result.points[1].metrics != result.points[3].metrics


def test_the_control_period_keeps_the_output_period_a_whole_multiple_of_it(executor):
    axis = {"path": "control_period", "from": 3e-4, "to": 3e-3, "steps": 2, "scale": "log"}
    planned = spec(axis).prepare(Settings()).planned
    for _, request in planned:
        ratio = request.output_period / request.control_period
        assert ratio == pytest.approx(round(ratio)) and ratio >= 1
    assert [r.control_period for _, r in planned] == pytest.approx([3e-4, 3e-3])


def test_an_integer_field_is_swept_by_whole_numbers(executor):
    axis = {"path": "controller.ell", "from": 1, "to": 3, "steps": 3}
    planned = spec(axis).prepare(Settings()).planned
    assert [request.controller.ell for _, request in planned] == [1, 2, 3]
    error = refusal(lambda: spec({**axis, "steps": 4}).prepare(Settings()))
    assert error["loc"] == ("axis", "steps") and "whole numbers" in error["msg"]


def test_a_plant_axis_pins_the_controllers_model(executor):
    axis = {"path": "plant.pole_length", "from": 0.4, "to": 0.6, "steps": 2}
    work = spec(axis).prepare(Settings())
    assert all(request.nominal.pole_length == 0.5 for _, request in work.planned)
    result = work.execute(executor)
    assert result.model_pinned and "l = 0.5 m" in result.model_note


def test_a_mismatch_point_is_the_worst_of_the_eight_corners(executor):
    axis = {"path": "mismatch", "from": 0.2, "to": 0.3, "steps": 2}
    sweep = spec(axis, base={"preset": "scenario-1", "duration": 20.0})
    work = sweep.prepare(Settings())
    assert work.total == 16 and work.planned[8][1].plant.cart_mass == pytest.approx(1.4)
    assert all(request.nominal.cart_mass == 2.0 for _, request in work.planned)
    result = work.execute(executor)
    worst = max(
        simulate(
            {"preset": "scenario-1", "duration": 20.0, "plant": plant, "model": nominal}
        ).metrics.settling_time
        for plant in corner_plants({"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.5}, 0.2)
        for nominal in [{"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.5}]
    )
    assert result.points[0].status == "converged" and result.points[0].cases == 8
    assert result.points[0].metrics.settling_time == worst
    assert result.points[1].status == "diverged"  # the tuned gains' cliff: ±30 %
    assert result.model_pinned


@pytest.mark.parametrize(
    ("axis", "loc", "words"),
    [
        ({"path": "control_period", "from": 0, "to": 1e-2, "scale": "log"}, "from", "> 0"),
        ({"path": "mismatch", "from": 0.1, "to": 0.95}, "to", "at most 0.9"),
        ({"path": "initial_state.x", "from": 0, "to": 1, "steps": 201}, "steps", "200"),
    ],
)
def test_a_bad_axis_is_refused_naming_its_field(axis, loc, words):
    error = refusal(lambda: spec(axis))
    assert error["loc"][-1] == loc and words in error["msg"]


def test_a_field_that_is_no_number_or_an_invalid_end_is_refused_at_the_axis():
    error = refusal(
        lambda: spec({"path": "controller.kind", "from": 0, "to": 1}).prepare(Settings())
    )
    assert error["loc"] == ("axis", "path") and "not a real-valued field" in error["msg"]
    error = refusal(
        lambda: spec({"path": "plant.cart_mass", "from": -1, "to": 1}).prepare(Settings())
    )
    assert error["loc"] == ("axis", "from")


def test_a_sweep_costlier_than_a_batch_may_be_is_refused():
    sweep = spec({"path": "initial_state.x", "from": 0, "to": 1, "steps": 10})
    error = refusal(lambda: sweep.prepare(Settings(max_batch_steps=20_000)))
    assert error["type"] == "too_many_steps" and "control steps" in error["msg"]


def test_a_series_with_a_bad_override_is_refused_at_it():
    series = {"soft": {"controller": {"beta": HAND_TUNED_BETA}}, "bad": {"plant": {"mass": 1}}}
    axis = {"path": "initial_state.x", "from": 0, "to": 1, "steps": 2}
    error = refusal(lambda: spec(axis, series=series).prepare(Settings()))
    assert error["loc"][:3] == ("series", "bad", "plant")


def test_a_theory_has_one_value_per_point():
    axis = {"path": "initial_state.x", "from": 0, "to": 1, "steps": 3}
    error = refusal(lambda: spec(axis, theory={"label": "t", "metric": "m", "values": [1, 2]}))
    assert error["loc"] == ("theory", "values")


def test_point_values_and_the_csv_read_the_points(executor):
    result = run(spec({"path": "initial_state.x", "from": 0.5, "to": 1.0, "steps": 2}), executor)
    point = result.points[1]
    assert point_value(point, "metrics.peak_force") == point.metrics.peak_force
    assert point_value(point, "metrics.steady_rms.theta") == point.metrics.steady_rms.theta
    with pytest.raises(KeyError):
        point_value(point, "metrics.nothing")
    rows = list(csv.DictReader(io.StringIO(result.to_csv())))
    assert [float(row["initial_state.x"]) for row in rows] == [0.5, 1.0]
    assert float(rows[1]["peak_force"]) == point.metrics.peak_force


def test_a_control_period_of_zero_is_refused_at_the_axis_not_divided_by():
    error = refusal(
        lambda: spec({"path": "control_period", "from": 0, "to": 1e-3}).prepare(Settings())
    )
    assert error["loc"] == ("axis",) and "control_period = 0" in error["msg"]
