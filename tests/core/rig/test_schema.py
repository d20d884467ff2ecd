"""Facts about the request's rig: what it accepts, and refusals that name the field."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from cartpole_ftc.results import resolve

MOTOR = {"kind": "dc_motor", "voltage_limit": 10.0, "force_per_volt": 1.72, "back_emf": 7.7}
FILTER = {"kind": "filtered_difference", "cutoff": 10.0, "damping": 0.9}


def refusal(data: dict) -> list[tuple[tuple, str]]:
    with pytest.raises(ValidationError) as caught:
        resolve(data)
    errors = caught.value.errors()
    assert all(e["msg"] for e in errors)
    return [(e["loc"], e["type"]) for e in errors]


def test_no_rig_and_no_friction_by_default_and_a_whole_rig_resolves():
    request = resolve({})
    assert request.rig is None and request.settling_tolerance == 1e-3
    p = request.plant
    assert (p.pole_inertia, p.cart_friction, p.cart_coulomb, p.pivot_friction) == (0, 0, 0, 0)
    rig = {
        "track": {"half_length": 0.35},
        "angle_limit": 0.35,
        "actuator": MOTOR,
        "sensors": {"cart_resolution": 2e-5, "noise": {"x": 1e-4}, "seed": 3, "velocity": FILTER},
        "delay": 2,
    }
    resolved = resolve({"rig": rig, "control_period": 0.002}).rig
    assert resolved.actuator.back_emf_damping == 7.7 and resolved.sensors.noise.theta == 0.0
    assert resolve({"rig": resolved.model_dump(), "control_period": 0.002}).rig == resolved


BAD_RIGS = [
    (
        {"sensors": {"cart_resolution": -1e-5}},
        ("rig", "sensors", "cart_resolution"),
        "greater_than_equal",
    ),
    (
        {"sensors": {"angle_resolution": 0}},
        ("rig", "sensors", "angle_resolution"),
        "greater_than_equal",
    ),
    (
        {"sensors": {"noise": {"theta": -1}}},
        ("rig", "sensors", "noise", "theta"),
        "greater_than_equal",
    ),
    ({"sensors": {"seed": True}}, ("rig", "sensors", "seed"), "bool_type"),
    (
        {"sensors": {"velocity": {"kind": "filtered_difference", "damping": 0.9}}},
        ("rig", "sensors", "velocity", "cutoff"),
        "missing_for_kind",
    ),
    (
        {"sensors": {"velocity": {"kind": "filtered_difference", "cutoff": 10}}},
        ("rig", "sensors", "velocity", "damping"),
        "missing_for_kind",
    ),
    (
        {"sensors": {"velocity": {**FILTER, "cutoff": 600.0}}},
        ("rig", "sensors", "velocity", "cutoff"),
        "above_nyquist",
    ),
    ({"actuator": {"kind": "force"}}, ("rig", "actuator", "limit"), "missing_for_kind"),
    (
        {"actuator": {**MOTOR, "voltage_limit": None}},
        ("rig", "actuator", "voltage_limit"),
        "missing_for_kind",
    ),
    ({"actuator": {"kind": "pneumatic"}}, ("rig", "actuator", "kind"), "literal_error"),
    (
        {"actuator": {**MOTOR, "force_per_volt": 0}},
        ("rig", "actuator", "force_per_volt"),
        "greater_than",
    ),
    ({"track": {"half_length": 0}}, ("rig", "track", "half_length"), "greater_than"),
    ({"track": {}}, ("rig", "track", "half_length"), "missing"),
    ({"angle_limit": 4.0}, ("rig", "angle_limit"), "less_than_equal"),
    ({"delay": -1}, ("rig", "delay"), "greater_than_equal"),
    ({"delay": 1.5}, ("rig", "delay"), "int_type"),
    ({"watchdog": 1}, ("rig", "watchdog"), "extra_forbidden"),
]


@pytest.mark.parametrize(("rig", "loc", "kind"), BAD_RIGS)
def test_a_bad_rig_is_refused_naming_the_field_and_rule(rig, loc, kind):
    assert (loc, kind) in refusal({"rig": rig})


def test_a_part_changes_its_kind_by_its_kind_alone():
    # Another kind's fields are ignored, as the controller's are: a preset's filter or motor
    # is switched off by naming the other kind.
    rig = resolve(
        {
            "preset": "ip02",
            "rig": {
                "sensors": {"velocity": {"kind": "exact"}},
                "actuator": {"kind": "force", "limit": 17.0},
            },
        }
    ).rig
    assert rig.sensors.velocity.kind == "exact" and rig.actuator.back_emf_damping == 0.0


@pytest.mark.parametrize(
    ("data", "loc"),
    [
        ({"plant": {"pole_inertia": -1e-3}}, ("plant", "pole_inertia")),
        ({"plant": {"cart_friction": -1}}, ("plant", "cart_friction")),
        ({"plant": {"cart_coulomb": -1}}, ("plant", "cart_coulomb")),
        ({"plant": {"pivot_friction": -1}}, ("plant", "pivot_friction")),
        ({"settling_tolerance": 0}, ("settling_tolerance",)),
    ],
)
def test_negative_inertia_friction_or_tolerance_is_refused(data, loc):
    assert loc in [where for where, _ in refusal(data)]


@pytest.mark.parametrize(
    ("data", "loc"),
    [
        ({"plant": {"cart_friction": 3000.0}}, ("plant", "cart_friction")),
        ({"plant": {"cart_coulomb": 3.0}}, ("plant", "cart_coulomb")),
        ({"plant": {"pivot_friction": 300.0}}, ("plant", "pivot_friction")),
        ({"rig": {"actuator": {**MOTOR, "back_emf": 3000.0}}}, ("rig", "actuator", "back_emf")),
    ],
)
def test_a_friction_stiffer_than_the_integrator_can_follow_is_refused(data, loc):
    # With M = 2 kg and Ts = 10 ms: b = 3000 N·s/m brakes in 0.7 ms; F_c = 3 N smoothed
    # over 0.01 m/s acts as 300 N·s/m, 6.7 ms.
    assert (loc, "too_stiff") in refusal({**data, "control_period": 0.01, "output_period": 0.01})
    assert resolve({**data, "control_period": 1e-4})  # a period short enough follows it


def test_the_cutoff_must_be_below_the_nyquist_frequency_of_the_control_period():
    below, at = ({"velocity": {**FILTER, "cutoff": hz}} for hz in (249.0, 250.0))
    assert resolve({"rig": {"sensors": below}, "control_period": 0.002})
    loc = ("rig", "sensors", "velocity", "cutoff")
    assert (loc, "above_nyquist") in refusal({"rig": {"sensors": at}, "control_period": 0.002})
