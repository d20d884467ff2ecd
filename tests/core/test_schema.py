"""Facts about the request schema: defaults, presets, and refusals that name the field."""

from __future__ import annotations

import math

import pytest
from pydantic import ValidationError

from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest


def refusal(data: dict) -> list[dict]:
    with pytest.raises(ValidationError) as caught:
        resolve(data)
    return caught.value.errors()


def test_defaults_are_the_chapters_example_with_converging_gains():
    request = SimulationRequest()
    assert (request.plant.cart_mass, request.plant.pole_mass, request.plant.pole_length) == (
        2.0,
        1.0,
        0.5,
    )
    s = request.initial_state
    assert (s.x, s.x_dot, s.theta, s.theta_dot) == (1.0, 0.0, math.pi / 3, 0.0)
    assert request.controller.kind == "api" and request.controller.ell == 1
    assert request.nominal.pole_length == request.plant.pole_length


def test_a_preset_alone_is_a_request_and_given_fields_override_it():
    request = resolve({"preset": "scenario-2", "disturbance": {"amplitude": 2.0}})
    assert request.disturbance.kind == "sine"
    assert request.disturbance.amplitude == 2.0
    assert request.disturbance.t_start == 20.0


def test_the_resolved_request_round_trips():
    request = resolve({"preset": "paper-gains"})
    assert resolve(request.model_dump()) == request
    assert resolve(request.model_dump(mode="json")) == request


BAD_REQUESTS = [
    ({"plant": {"cart_mass": -1.0}}, ("plant", "cart_mass"), "greater_than_equal"),
    ({"plant": {"pole_length": 0.0}}, ("plant", "pole_length"), "greater_than_equal"),
    ({"model": {"pole_mass": 0}}, ("model", "pole_mass"), "greater_than_equal"),
    ({"control_period": 0.0}, ("control_period",), "greater_than_equal"),
    ({"control_period": 5.0}, ("control_period",), "less_than_equal"),
    ({"duration": 601.0}, ("duration",), "less_than_equal"),
    ({"duration": -1.0}, ("duration",), "greater_than"),
    ({"duration": 300.0, "control_period": 1e-4}, ("control_period",), "too_many_steps"),
    ({"initial_state": {"x": float("nan")}}, ("initial_state", "x"), "finite_number"),
    ({"plant": {"gravity": float("inf")}}, ("plant", "gravity"), "finite_number"),
    ({"initial_state": {"theta": math.pi / 2}}, ("initial_state", "theta"), "outside_normal_form"),
    ({"initial_state": {"theta": -2.0}}, ("initial_state", "theta"), "outside_normal_form"),
    ({"controller": {"beta": [1.0, 2.0, 3.0]}}, ("controller", "beta"), "wrong_gain_count"),
    ({"controller": {"beta": [1.0, 2.0, -3.0, 4.0]}}, ("controller", "beta", 2), "greater_than"),
    ({"controller": {"ell": 0}}, ("controller", "ell"), "greater_than_equal"),
    ({"controller": {"ell": 1.5}}, ("controller", "ell"), "int_from_float"),
    ({"controller": {"kind": "pid"}}, ("controller", "kind"), "literal_error"),
    ({"controller": {"q": [1.0, 2.0]}}, ("controller", "q"), "too_short"),
    ({"output_period": 0.0015}, ("output_period",), "not_a_multiple"),
    ({"disturbance": {"t_start": 5.0, "t_end": 2.0}}, ("disturbance", "t_end"), "window_order"),
    ({"preset": "scenario-9"}, ("preset",), "unknown_preset"),
    ({"preset": 3}, ("preset",), "unknown_preset"),
    (
        {"controller": {"kind": "lqr"}, "plant": {"gravity": 0.0}},
        ("controller", "q"),
        "no_lqr_solution",
    ),
    ({"colour": "red"}, ("colour",), "extra_forbidden"),
    ({"plant": {"mass": 1.0}}, ("plant", "mass"), "extra_forbidden"),
    ({"duration": "long"}, ("duration",), "float_parsing"),
    (
        {"duration": 5.0, "kicks": [{"time": 5.0, "force": 20.0, "duration": 0.1}]},
        ("kicks", 0, "time"),
        "kick_after_end",
    ),
    (
        {"kicks": [{"time": -1.0, "force": 20.0, "duration": 0.1}]},
        ("kicks", 0, "time"),
        "greater_than_equal",
    ),
    (
        {"kicks": [{"time": 1.0, "force": 20.0, "duration": 0.0}]},
        ("kicks", 0, "duration"),
        "greater_than",
    ),
    (
        {"kicks": [{"time": 1.0, "force": 20.0, "duration": 11.0}]},
        ("kicks", 0, "duration"),
        "less_than_equal",
    ),
    (
        {"kicks": [{"time": 1.0, "force": 2e4, "duration": 0.1}]},
        ("kicks", 0, "force"),
        "less_than_equal",
    ),
    ({"kicks": [{"time": 1.0, "duration": 0.1}]}, ("kicks", 0, "force"), "missing"),
    (
        {"kicks": [{"time": 1.0, "force": False, "duration": 0.1}]},
        ("kicks", 0, "force"),
        "bool_type",
    ),
    (
        {"kicks": [{"time": "soon", "force": 1.0, "duration": 0.1}]},
        ("kicks", 0, "time"),
        "float_parsing",
    ),
    (
        {"kicks": [{"time": 1.0, "force": 1.0, "duration": 0.1, "x": 1}]},
        ("kicks", 0, "x"),
        "extra_forbidden",
    ),
    ({"kicks": [{"time": 1.0, "force": 1.0, "duration": 0.1}] * 101}, ("kicks",), "too_long"),
]


@pytest.mark.parametrize(("data", "loc", "kind"), BAD_REQUESTS)
def test_bad_requests_are_refused_naming_the_field_and_rule(data, loc, kind):
    errors = refusal(data)
    assert (loc, kind) in [(e["loc"], e["type"]) for e in errors], errors
    assert all(e["msg"] for e in errors)


def test_a_pole_beyond_the_domain_is_fine_without_the_api_controller():
    assert resolve({"controller": {"kind": "none"}, "initial_state": {"theta": 3.0}})


def test_the_limits_are_in_the_json_schema():
    schema = SimulationRequest.model_json_schema()
    duration = schema["properties"]["duration"]
    assert duration["maximum"] == 600.0 and "s" in duration["description"]


def test_kicks_default_to_none_and_round_trip():
    assert SimulationRequest().kicks == []
    kicks = [{"time": 39.9, "force": -20.0, "duration": 5.0}]  # may end after the run does
    request = resolve({"kicks": kicks})
    assert request.model_dump(mode="json")["kicks"] == kicks
    assert resolve(request.model_dump(mode="json")) == request


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"controler": {}}, "unknown field 'controler'; did you mean 'controller'?"),
        (
            {"plant": {"pole_lenght": 1.0}},
            "unknown field 'pole_lenght'; did you mean 'pole_length'?",
        ),
        ({"disturbance": {"ampl": 1}}, "unknown field 'ampl'; did you mean 'amplitude'?"),
    ],
)
def test_an_unknown_field_is_refused_with_the_closest_name(data, message):
    errors = [e for e in refusal(data) if e["type"] == "extra_forbidden"]
    assert [e["msg"] for e in errors] == [message]


def test_an_unknown_field_with_no_close_name_lists_the_fields():
    (error,) = refusal({"initial_state": {"colour": "red"}})
    assert error["msg"] == "unknown field 'colour'; the fields here are x, x_dot, theta, theta_dot"


def test_other_errors_beside_an_unknown_field_keep_their_rule_and_context():
    errors = {e["loc"]: e for e in refusal({"colour": "red", "duration": -1.0})}
    assert errors[("duration",)]["type"] == "greater_than"
    assert errors[("duration",)]["ctx"] == {"gt": 0.0}
    assert errors[("duration",)]["msg"] == "Input should be greater than 0"
