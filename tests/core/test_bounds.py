"""Size bounds checked before items: one error for an oversized list or object, at once."""

from __future__ import annotations

import time
from collections.abc import Callable

import pytest
from pydantic import ValidationError

from cartpole_ftc.batch import MAX_BATCH_RUNS, MAX_GRID_AXES, MAX_OVERRIDES, BatchRequest
from cartpole_ftc.bounds import MAX_ERRORS, capped, more_errors_message
from cartpole_ftc.schema import CHAIN_ORDER, SimulationRequest, Strict


def refusal(model: type, data: dict) -> tuple[list[dict], float]:
    """The errors of validating ``data``, and the seconds it took."""
    start = time.perf_counter()
    with pytest.raises(ValidationError) as refused:
        model.model_validate(data)
    return refused.value.errors(), time.perf_counter() - start


# Each oversized input is built by the test that sends it, not at import: every worker
# process collects this module, and most never run these tests.
@pytest.mark.parametrize(
    ("model", "build", "loc", "kind"),
    [
        (
            SimulationRequest,
            lambda: {"controller": {"beta": [0.0] * 4_000_000}},
            ("controller", "beta"),
            "wrong_gain_count",
        ),
        (
            SimulationRequest,
            lambda: {"controller": {"beta": [1.0] * 3}},
            ("controller", "beta"),
            "wrong_gain_count",
        ),
        (
            SimulationRequest,
            lambda: {"controller": {"q": [1.0] * 1_000_000}},
            ("controller", "q"),
            "too_long",
        ),
        (SimulationRequest, lambda: {f"x{i}": 0 for i in range(300_000)}, (), "too_many_fields"),
        (
            SimulationRequest,
            lambda: {"plant": {f"x{i}": 0 for i in range(300_000)}},
            ("plant",),
            "too_many_fields",
        ),
        (BatchRequest, lambda: {"runs": [{}] * 1_000_000}, ("runs",), "too_many_runs"),
        (BatchRequest, lambda: {"runs": ["x"] * 1_000_000}, ("runs",), "too_many_runs"),
        (
            BatchRequest,
            lambda: {"runs": [{f"k{i}": 0 for i in range(100_000)}]},
            ("runs", 0),
            "too_many_overrides",
        ),
        (
            BatchRequest,
            lambda: {"base": {f"k{i}": 0 for i in range(100_000)}},
            ("base",),
            "too_many_overrides",
        ),
        (
            BatchRequest,
            lambda: {"grid": {f"k{i}": [1] for i in range(100_000)}},
            ("grid",),
            "too_many_axes",
        ),
        (
            BatchRequest,
            lambda: {"grid": {"a" * 10_000: [1]}},
            ("grid", "a" * 10_000, "[key]"),
            "string_too_long",
        ),
    ],
    ids=[
        "4M gains",
        "3 gains",
        "1M q weights",
        "300k unknown fields",
        "300k unknown plant fields",
        "1M runs",
        "1M non-object runs",
        "100k overrides in a run",
        "100k base fields",
        "100k grid axes",
        "a 10k-character path",
    ],
)
def test_an_oversized_input_is_one_error_found_at_once(
    model: type, build: Callable[[], dict], loc: tuple, kind: str
) -> None:
    errors, seconds = refusal(model, build())
    assert [(e["loc"], e["type"]) for e in errors] == [(loc, kind)]
    assert seconds < 0.5  # one check of a length; validating each item would take seconds


def test_the_limits_follow_from_what_a_request_holds() -> None:
    assert CHAIN_ORDER == 4
    assert len(SimulationRequest.model_fields) + MAX_ERRORS < MAX_OVERRIDES  # a full base fits
    assert MAX_GRID_AXES >= 8
    assert MAX_BATCH_RUNS == 10_000


def test_a_few_unknown_fields_are_each_named() -> None:
    errors, _ = refusal(SimulationRequest, {"durtion": 1, "speed": 2})
    assert sorted((e["loc"], e["type"]) for e in errors) == [
        (("durtion",), "extra_forbidden"),
        (("speed",), "extra_forbidden"),
    ]


@pytest.mark.parametrize(
    ("data", "loc"),
    [
        ({"duration": True}, ("duration",)),
        ({"disturbance": {"seed": False}}, ("disturbance", "seed")),
        ({"controller": {"beta": [1, True, 1, 1]}}, ("controller", "beta", 1)),
    ],
)
def test_booleans_are_not_numbers(data: dict, loc: tuple) -> None:
    errors, _ = refusal(SimulationRequest, data)
    assert [(e["loc"], e["type"]) for e in errors] == [(loc, "bool_type")]


class Flagged(Strict):
    """Any request model with a boolean field."""

    on: bool = False


@pytest.mark.parametrize("value", [0, 1, "yes", None])
def test_a_boolean_field_takes_only_true_or_false(value) -> None:
    errors, _ = refusal(Flagged, {"on": value})
    assert [(e["loc"], e["type"]) for e in errors] == [(("on",), "bool_type")]
    assert Flagged(on=True).on


@pytest.mark.parametrize("value", [0, 1, "yes", None])
def test_numbers_are_not_booleans(value: object) -> None:
    errors, _ = refusal(BatchRequest, {"runs": [{}], "include_trajectories": value})
    assert [(e["loc"], e["type"]) for e in errors] == [(("include_trajectories",), "bool_type")]


def test_capped_keeps_the_first_errors_and_counts_the_rest() -> None:
    assert capped(list(range(25))) == (list(range(MAX_ERRORS)), 5)
    assert capped([1, 2]) == ([1, 2], 0)
    assert more_errors_message(1) == "1 more error not shown; fix these first"
    assert more_errors_message(5) == "5 more errors not shown; fix these first"
