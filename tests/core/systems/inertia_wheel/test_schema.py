"""Facts about an inertia-wheel request: its class, its fields and the errors that name them."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from cartpole_ftc import simulate
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest, WheelRequest


def locations(body: dict) -> list[tuple]:
    with pytest.raises(ValidationError) as error:
        resolve(body)
    return [tuple(item["loc"]) for item in error.value.errors()]


def test_a_cartpole_request_is_what_it_was_and_its_json_does_not_name_the_system():
    request = resolve({})
    assert type(request) is SimulationRequest and request.system == "cartpole"
    assert "system" not in request.model_dump()
    assert "system" not in simulate({"duration": 0.1}).model_dump()["request"]


def test_an_inertia_wheel_request_has_its_own_plant_model_state_and_rig():
    request = resolve({"system": "inertia_wheel"})
    assert isinstance(request, WheelRequest)
    assert request.model_dump()["system"] == "inertia_wheel"
    assert request.nominal.wheel_inertia == request.plant.wheel_inertia
    assert resolve(request.model_dump()) == request  # its JSON resolves to itself


def test_cart_pole_fields_on_a_wheel_request_are_refused_by_name():
    body = {
        "system": "inertia_wheel",
        "plant": {"cart_mass": 2.0},
        "initial_state": {"x": 1.0},
        "model": {"pole_length": 0.5},
    }
    assert set(locations(body)) == {
        ("plant", "cart_mass"),
        ("initial_state", "x"),
        ("model", "pole_length"),
    }


def test_wheel_fields_on_a_cart_pole_request_are_refused_by_name():
    assert locations({"plant": {"wheel_inertia": 1e-5}}) == [("plant", "wheel_inertia")]


@pytest.mark.parametrize(
    ("controller", "where"),
    [
        ({"kind": "swingup"}, ("controller", "kind")),
        ({"x_ref": 0.5}, ("controller", "x_ref")),
        ({"kind": "lqr", "q": [1, 1, 0, 0]}, ("controller", "q")),
    ],
)
def test_what_the_wheel_cannot_do_is_refused_naming_the_field(controller, where):
    assert locations({"system": "inertia_wheel", "controller": controller}) == [where]


def test_an_unknown_system_is_refused_naming_the_field():
    assert locations({"system": "furuta"}) == [("system",)]


def test_the_wheels_start_outside_the_normal_forms_domain_is_refused():
    body = {"system": "inertia_wheel", "initial_state": {"theta": 1.6}}
    assert locations(body) == [("initial_state", "theta")]
