"""Facts about field paths and the closest name to a typo."""

from __future__ import annotations

from cartpole_ftc.field_paths import (
    closest,
    schema_paths,
    unknown_field_message,
    unknown_path_message,
)
from cartpole_ftc.schema import SimulationRequest


def test_schema_paths_span_every_nested_field():
    paths = schema_paths(SimulationRequest)
    assert {"preset", "controller.beta", "model.pole_length", "disturbance.t_end"} <= set(paths)
    assert "controller" in paths and len(paths) == len(set(paths))


def test_valid_paths_pass():
    for path in ("controller.beta[0]", "model.cart_mass", "duration", "controller.q[3]"):
        assert unknown_path_message(path, SimulationRequest) is None


def test_an_unknown_name_is_reported_with_the_closest_path_and_its_indices():
    message = unknown_path_message("controller.betta[0]", SimulationRequest)
    assert message == "unknown field 'betta'; did you mean controller.beta[0]?"
    assert unknown_path_message("xyzzy.abc", SimulationRequest) == "unknown field 'xyzzy'"


def test_a_name_too_far_from_any_has_no_suggestion():
    assert closest("colour", ["x", "theta"]) is None
    assert unknown_field_message("colour", ["x", "theta"]).endswith("are x, theta")
