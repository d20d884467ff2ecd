"""Facts about region-of-attraction maps."""

from __future__ import annotations

import csv
import io

import pytest
from pydantic import ValidationError

from cartpole_ftc.analysis.map import MapSpec, run_map
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.results import simulate
from cartpole_ftc.settings import Settings
from tests.support.swing_ups import WEAK_CATCH, hanging

BASE = {"preset": "scenario-1", "duration": 3.0}


def small_spec(**changes) -> MapSpec:
    spec = {
        "base": BASE,
        "axes": [
            {"path": "initial_state.x", "from": -1.0, "to": 1.0, "steps": 3},
            {"path": "initial_state.theta", "from": -1.2, "to": 1.2, "steps": 4},
        ],
        **changes,
    }
    return MapSpec.model_validate(spec)


@pytest.fixture(scope="module")
def executor():
    pool = LocalExecutor(workers=2)
    yield pool
    pool.close()


def test_the_default_axes_are_cart_position_against_pole_angle():
    spec = MapSpec()
    assert [(a.path, a.start, a.stop) for a in spec.axes] == [
        ("initial_state.x", -3.0, 3.0),
        ("initial_state.theta", -1.4, 1.4),
    ]
    assert spec.color_by == "settling_time"


def test_cells_span_the_grid_with_the_first_axis_slowest(executor):
    result = run_map(small_spec(), executor, Settings())
    flat = [value for cell in result.cells[:5] for value in cell.values]
    expected = [-1.0, -1.2, -1.0, -0.4, -1.0, 0.4, -1.0, 1.2, 0.0, -1.2]
    assert flat == pytest.approx(expected)
    assert len(result.cells) == 12
    assert sum(result.counts.values()) == 12


def test_each_cell_is_the_run_of_its_own_request(executor):
    result = run_map(small_spec(), executor, Settings())
    for index in (0, 5, 11):
        request = result.cell_request(index)
        run = simulate(request)
        cell = result.cells[index]
        assert request["initial_state"]["x"] == cell.values[0]
        assert request["initial_state"]["theta"] == cell.values[1]
        assert (run.status, run.metrics.settling_time) == (cell.status, cell.settling_time)
        assert run.metrics.peak_force == cell.peak_force


def test_a_wide_map_finds_both_converging_and_diverging_starts(executor):
    axes = [
        {"path": "initial_state.x", "from": -3.0, "to": 3.0, "steps": 3},
        {"path": "initial_state.theta", "from": -1.4, "to": 1.4, "steps": 3},
    ]
    spec = small_spec(base={"preset": "scenario-1", "duration": 20.0}, axes=axes)
    counts = run_map(spec, executor, Settings()).counts
    assert counts["converged"] > 0 and counts["diverged"] > 0


def test_csv_has_one_row_per_cell_and_json_round_trips(executor):
    result = run_map(small_spec(), executor, Settings())
    rows = list(csv.reader(io.StringIO(result.to_csv())))
    assert rows[0] == [
        "initial_state.x",
        "initial_state.theta",
        "status",
        "settling_time",
        "peak_force",
    ]
    assert len(rows) == 13
    assert rows[1][2] == result.cells[0].status
    assert '"from":-1.0' in result.model_dump_json(by_alias=True)


@pytest.mark.parametrize(
    ("axes", "loc", "words"),
    [
        (
            [
                {"path": "initial_state.x", "from": 0, "to": 1},
                {"path": "initial_state.x", "from": 0, "to": 1},
            ],
            ("axes", 1, "path"),
            "different fields",
        ),
        (
            [
                {"path": "initial_state.y", "from": 0, "to": 1},
                {"path": "initial_state.x", "from": 0, "to": 1},
            ],
            ("axes", 0, "path"),
            "not a real-valued field",
        ),
        (
            [
                {"path": "controller.beta[7]", "from": 0, "to": 1},  # past the list's end
                {"path": "initial_state.x", "from": 0, "to": 1},
            ],
            ("axes", 0, "path"),
            "not a real-valued field",
        ),
        (
            [
                {"path": "initial_state.x", "from": 0, "to": 1},
                {"path": "kicks[0].force", "from": 0, "to": 1},  # a list the base lacks
            ],
            ("axes", 1, "path"),
            "not a real-valued field",
        ),
        (
            [
                {"path": "controller.kind", "from": 0, "to": 1},
                {"path": "initial_state.x", "from": 0, "to": 1},
            ],
            ("axes", 0, "path"),
            "not a real-valued field",
        ),
        (
            [
                {"path": "initial_state.x", "from": 0, "to": 1},
                {"path": "initial_state.theta", "from": 0, "to": 1.6},
            ],
            ("axes", 1, "to"),
            "normal form",
        ),
        (
            [
                {"path": "plant.cart_mass", "from": -1, "to": 1},
                {"path": "initial_state.x", "from": 0, "to": 1},
            ],
            ("axes", 0, "from"),
            "greater than or equal",
        ),
    ],
)
def test_a_bad_axis_is_refused_naming_it(axes, loc, words):
    with pytest.raises(ValidationError) as caught:
        MapSpec.model_validate({"base": BASE, "axes": axes}).prepare(Settings())
    error = caught.value.errors()[0]
    assert error["loc"] == loc
    assert words in error["msg"]


def test_a_map_larger_than_a_batch_is_refused():
    axes = [
        {"path": "initial_state.x", "from": 0, "to": 1, "steps": 500},
        {"path": "initial_state.theta", "from": 0, "to": 1, "steps": 500},
    ]
    with pytest.raises(ValidationError) as caught:
        MapSpec.model_validate({"axes": axes})
    assert caught.value.errors()[0]["loc"] == ("axes",)
    assert "250000 cells" in caught.value.errors()[0]["msg"]


def test_a_map_that_costs_too_much_is_refused_before_running():
    with pytest.raises(ValidationError) as caught:
        small_spec().prepare(Settings(max_batch_steps=10_000))
    assert caught.value.errors()[0]["loc"] == ("cells",)
    assert "control steps" in caught.value.errors()[0]["msg"]


def test_cells_of_runs_ended_once_settled_are_those_of_full_runs(executor):
    axes = [
        {"path": "initial_state.x", "from": -3.0, "to": 3.0, "steps": 5},
        {"path": "initial_state.theta", "from": -1.4, "to": 1.4, "steps": 5},
    ]
    base = {"preset": "scenario-1", "duration": 20.0}
    quick = run_map(small_spec(base=base, axes=axes), executor, Settings())
    full = run_map(small_spec(base=base, axes=axes, stop_when_settled=False), executor, Settings())
    assert quick.stop_when_settled and not full.stop_when_settled
    assert quick.cells == full.cells
    assert quick.counts["converged"] > 0 and quick.counts["diverged"] > 0


def test_a_map_on_a_rig_counts_the_starts_that_trip(executor):
    # On the IP02's ±0.35 m track, a start 0.3 m out trips; one at the centre settles.
    axes = [
        {"path": "initial_state.x", "from": 0.0, "to": 0.3, "steps": 2},
        {"path": "initial_state.theta", "from": 0.05, "to": 0.1, "steps": 2},
    ]
    spec = small_spec(base={"preset": "ip02", "duration": 5.0}, axes=axes)
    result = run_map(spec, executor, Settings())
    assert [cell.status for cell in result.cells] == ["converged"] * 2 + ["tripped"] * 2
    assert result.counts == {
        "converged": 2,
        "completed": 0,
        "diverged": 0,
        "tripped": 2,
        "never_caught": 0,
        "lost": 0,
    }


def test_a_swing_up_map_counts_the_cells_never_caught_and_lost_and_writes_them(executor):
    # Weak catch gains from exactly hanging: at rest nothing moves, a push of 1.5 rad/s is
    # caught and lost for good, one of 3 rad/s caught again and balancing, not settled.
    base = hanging(0.0, beta=WEAK_CATCH)
    axes = [
        {"path": "initial_state.theta_dot", "from": 0.0, "to": 3.0, "steps": 3},
        {"path": "initial_state.x", "from": 0.0, "to": 0.001, "steps": 2},
    ]
    result = run_map(small_spec(base=base, axes=axes), executor, Settings())
    statuses = [cell.status for cell in result.cells]
    assert statuses == ["never_caught"] * 2 + ["lost"] * 2 + ["completed"] * 2
    assert result.counts == {
        "converged": 0,
        "completed": 2,
        "diverged": 0,
        "tripped": 0,
        "never_caught": 2,
        "lost": 2,
    }
    rows = list(csv.reader(io.StringIO(result.to_csv())))
    assert [row[2] for row in rows[1:]] == statuses
    assert simulate(result.cell_request(2)).status == "lost"  # a cell replays as it ended


def test_an_axis_on_the_plant_keeps_the_controllers_model_at_the_bases_nominal(executor):
    """The normal form uses l̂: a controller told each cell's true l would measure nothing."""
    lengths = {"path": "plant.pole_length", "from": 0.4, "to": 0.7, "steps": 2}
    spec = small_spec(axes=[lengths, {"path": "initial_state.x", "from": 0, "to": 1, "steps": 2}])
    result = run_map(spec, executor, Settings())
    assert result.model_pinned and "l = 0.5 m" in result.model_note
    request = result.cell_request(3)  # l = 0.7 m, x0 = 1 m
    assert request["plant"]["pole_length"] == 0.7 and request["model"]["pole_length"] == 0.5
    pinned = simulate(request)
    knowing = simulate({**request, "model": None})
    assert result.cells[3].peak_force == pinned.metrics.peak_force
    assert pinned.metrics.peak_force != knowing.metrics.peak_force


def test_a_map_of_the_initial_state_pins_nothing(executor):
    result = run_map(small_spec(), executor, Settings())
    assert not result.model_pinned and result.base["model"] is None
