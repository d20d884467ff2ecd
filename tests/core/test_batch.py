"""Facts about batch runs."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from cartpole_ftc import simulate
from cartpole_ftc.batch import BatchRequest, RunCost, apply_overrides, cost_of, evaluate, spans
from cartpole_ftc.merge import get_path, set_path
from cartpole_ftc.presets import TUNED_BETA
from cartpole_ftc.results import resolve


def test_grid_spans_the_cartesian_product_last_path_fastest():
    batch = BatchRequest(
        base={"preset": "scenario-1"},
        grid={"controller.beta[0]": [0.5, 0.65], "initial_state.theta": [0.2, 0.4, 0.6]},
    )
    overrides = list(batch.overrides())
    assert batch.count == len(overrides) == 6
    assert overrides[0] == {"controller.beta[0]": 0.5, "initial_state.theta": 0.2}
    assert overrides[1] == {"controller.beta[0]": 0.5, "initial_state.theta": 0.4}
    assert overrides[-1] == {"controller.beta[0]": 0.65, "initial_state.theta": 0.6}


def test_overrides_accept_paths_and_nested_parts():
    base = {"controller": {"beta": [1.0, 2.0, 3.0, 4.0], "gamma": 1.0}}
    merged = apply_overrides(base, {"controller.beta[2]": 9.0, "controller": {"gamma": 2.0}})
    assert merged == {"controller": {"beta": [1.0, 2.0, 9.0, 4.0], "gamma": 2.0}}
    assert base["controller"]["beta"][2] == 3.0  # the base is left alone


def test_each_run_matches_a_single_simulation():
    batch = BatchRequest(
        base={"preset": "scenario-1", "duration": 10.0},
        runs=[{"controller": {"gamma": 2.0}}, {"initial_state.theta": 0.5}],
    )
    result = evaluate(batch, workers=2)
    single = simulate({"preset": "scenario-1", "duration": 10.0, "initial_state": {"theta": 0.5}})
    assert result.count == 2
    assert result.runs[1].metrics == single.metrics
    assert result.runs[1].status == single.status
    assert result.runs[0].trajectory is None


def test_trajectories_on_request():
    batch = BatchRequest(base={"duration": 1.0}, runs=[{}], include_trajectories=True)
    assert len(evaluate(batch).runs[0].trajectory.t) == 101


def test_bad_runs_are_located():
    batch = BatchRequest(
        base={"preset": "scenario-1"},
        runs=[{}, {"controller.beta[7]": 1.0}, {"plant": {"cart_mass": -2.0}}],
        grid={"controller.ell": [1, 0]},
    )
    with pytest.raises(ValidationError) as caught:
        batch.expand()
    locs = [e["loc"] for e in caught.value.errors()]
    assert ("runs", 1, "controller.beta[7]") in locs
    assert ("runs", 2, "plant", "cart_mass") in locs
    assert ("grid", 4, "controller", "ell") in locs


def test_a_bad_base_is_located():
    with pytest.raises(ValidationError) as caught:
        BatchRequest(base={"duration": 0}, runs=[{}]).expand()
    assert caught.value.errors()[0]["loc"] == ("base", "duration")


def test_batches_are_bounded():
    with pytest.raises(ValidationError) as caught:
        BatchRequest(grid={"controller.gamma": list(range(101)), "controller.x_ref": [0.0] * 100})
    assert caught.value.errors()[0]["type"] == "too_many_runs"
    with pytest.raises(ValidationError):
        BatchRequest(runs=[])


def test_get_path_reads_what_set_path_writes():
    tree = {"controller": {"beta": [1.0, 2.0]}}
    set_path(tree, "controller.beta[1]", 5.0)
    assert get_path(tree, "controller.beta[1]") == 5.0
    assert get_path(tree, "plant.cart_mass") is None


def test_a_runs_preset_is_its_starting_point_with_its_other_fields_over_it():
    batch = BatchRequest(
        base={"preset": "scenario-1", "duration": 5.0},
        runs=[{}, {"preset": "paper-gains"}, {"preset": "lqr-baseline", "controller.r": 0.1}],
    )
    same, paper, lqr = (request for _, request in batch.expand())
    assert same.controller.beta == TUNED_BETA
    assert paper.preset == "paper-gains" and paper.controller.beta == [13.0, 12.0, 11.0, 20.0]
    assert paper.duration == 5.0  # the base's own fields still lie over the run's preset
    assert (lqr.controller.kind, lqr.controller.r) == ("lqr", 0.1)
    result = evaluate(batch)
    assert [run.status for run in result.runs] == ["converged", "diverged", "completed"]
    assert result.runs[1].metrics == simulate({"preset": "paper-gains", "duration": 5.0}).metrics


def test_a_grid_over_presets_runs_each_preset():
    batch = BatchRequest(base={"duration": 1.0}, grid={"preset": ["scenario-2", "lqr-baseline"]})
    disturbed, lqr = (request for _, request in batch.expand())
    assert disturbed.disturbance.kind == "sine" and lqr.controller.kind == "lqr"
    assert disturbed.duration == lqr.duration == 1.0


def test_an_unknown_preset_in_a_run_is_located():
    batch = BatchRequest(base={}, runs=[{}, {"preset": "scenario-9"}])
    with pytest.raises(ValidationError) as caught:
        batch.expand()
    (error,) = caught.value.errors()
    assert (error["loc"], error["type"]) == (("runs", 1, "preset"), "unknown_preset")


@pytest.mark.parametrize(
    ("path", "suggestion"),
    [
        ("controller.betta[0]", "controller.beta[0]"),
        ("controler.gamma", "controller.gamma"),
        ("initial_state.tehta", "initial_state.theta"),
    ],
)
def test_a_mistyped_grid_path_names_the_closest_field(path, suggestion):
    batch = BatchRequest(base={}, grid={path: [1.0]})
    with pytest.raises(ValidationError) as caught:
        batch.expand()
    (error,) = caught.value.errors()
    assert error["type"] == "bad_path"
    assert error["msg"].endswith(f"did you mean {suggestion}?")
    assert "out of range" not in error["msg"]


@pytest.mark.parametrize("value", [0, 1, "yes"])
def test_include_trajectories_takes_only_true_or_false(value):
    with pytest.raises(ValidationError) as caught:
        BatchRequest(runs=[{}], include_trajectories=value)
    assert caught.value.errors()[0]["loc"] == ("include_trajectories",)
    assert BatchRequest(runs=[{}], include_trajectories=True).include_trajectories


@pytest.mark.parametrize("path", ["[", "a..b", "controller.beta[x]"])
def test_a_malformed_field_path_is_refused_naming_it(path):
    with pytest.raises(ValidationError) as caught:
        BatchRequest(runs=[{path: 1}]).expand()
    (error,) = caught.value.errors()
    assert error["loc"] == ("runs", 0, path) and path in error["msg"]


SLICED = BatchRequest(
    base={"preset": "scenario-1", "duration": 1.0},
    runs=[{"controller.gamma": 2.0}, {"preset": "lqr-baseline"}],
    grid={
        "controller.beta[0]": [0.9, 1.0],
        "initial_state.theta": [0.1, 0.2, 0.3],
        "plant.pole_mass": [0.1, 0.2],
    },
)


@pytest.mark.parametrize(("start", "stop"), [(0, 14), (0, 1), (1, 3), (2, 9), (7, 14), (13, 99)])
def test_a_slice_of_a_batch_is_that_slice_of_the_whole(start: int, stop: int) -> None:
    overrides = list(SLICED.overrides())
    assert len(overrides) == SLICED.count == 14
    assert list(SLICED.overrides(start, stop)) == overrides[start:stop]
    assert SLICED.expand(start, stop) == SLICED.expand()[start:stop]


def test_a_bad_base_is_located_in_a_slice_too() -> None:
    batch = BatchRequest(base={"duration": -1.0}, grid={"controller.gamma": [1.0, 2.0, 3.0]})
    with pytest.raises(ValidationError) as caught:
        batch.expand(1, 2)
    assert caught.value.errors()[0]["loc"] == ("base", "duration")


def test_a_bad_run_in_a_slice_keeps_its_index_in_the_whole() -> None:
    batch = BatchRequest(grid={"initial_state.theta": [0.1, 0.2, "up"]})
    with pytest.raises(ValidationError) as caught:
        batch.expand(2, 3)
    assert caught.value.errors()[0]["loc"][:2] == ("grid", 2)


def test_spans_cover_the_runs_in_order_in_chunks_of_enough_steps_or_samples() -> None:
    costs = [RunCost(steps=1_000 * (1 + i % 3), samples=10 * (1 + i % 4)) for i in range(40)]
    for steps, samples in [(4_000, None), (2_500, 35), (10**9, None), (1, None)]:
        grouped = list(spans(costs, steps=steps, samples=samples))
        assert [i for span in grouped for i in span] == list(range(40))
        for span in grouped[:-1]:
            chunk = [costs[i] for i in span]
            enough = sum(c.steps for c in chunk) >= steps or (
                samples is not None and sum(c.samples for c in chunk) >= samples
            )
            assert enough
            assert sum(c.steps for c in chunk[:-1]) < steps  # and no more than enough


def test_a_runs_cost_is_its_control_periods_and_samples() -> None:
    request = resolve({"duration": 2.0, "control_period": 0.001, "output_period": 0.01})
    assert cost_of(request) == RunCost(steps=2_000, samples=201)
