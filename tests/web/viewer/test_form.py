"""Facts about the inputs' table: built from the schema, and what request the inputs send."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from cartpole_ftc.presets import CARTPOLE_PRESETS, IP02_BETA, IP02_LQR, IP02_SWING_BETA
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import CATCH_ANGLE, CATCH_HYSTERESIS, Swing
from cartpole_ftc.viewer.form import (
    CHOICES,
    NUMBERS,
    SECTIONS,
    TOGGLES,
    WHEEL_FORM,
    Bounds,
    describe,
    form_values,
    full_request,
    inputs_of,
    number_text,
    overrides,
    preset_request,
    problems,
    schema_bounds,
    schema_description,
    shown,
)


def test_bounds_come_from_the_schemas_constraints():
    assert schema_bounds("plant.cart_mass").low == 1e-3
    assert schema_bounds("controller.beta[2]") == Bounds(0.0, 1e6, low_open=True)
    theta_max = schema_bounds("controller.theta_max")
    assert theta_max.high_open and theta_max.high == pytest.approx(1.5707963, abs=1e-6)
    assert schema_bounds("controller.ell").integer
    assert schema_bounds("disturbance.seed").integer
    assert not schema_bounds("controller.u_max").integer


@pytest.mark.parametrize("path", sorted(NUMBERS))
def test_every_number_shows_a_unit_the_schema_states_and_a_range(path):
    number = NUMBERS[path]
    bounds = number.bounds
    assert bounds.low is not None and bounds.high is not None, "every input has a range"
    assert bounds.text() in number.label
    if path.startswith(("controller.q[", "controller.catch.q[")):
        return  # see the next test
    if number.unit:
        assert number.unit in schema_description(path), "the unit drifted from the schema"
        assert f"[{number.unit}]" in number.label


def inverse_square(unit: str) -> str:
    """1/m² for m, s²/m² for m/s."""
    top, _, bottom = unit.partition("/")
    return f"{bottom}²/{top}²" if bottom else f"1/{top}²"


@pytest.mark.parametrize("index", range(4))
def test_lqr_weights_are_in_the_inverse_squares_of_the_states_units(index):
    state = ("x", "x_dot", "theta", "theta_dot")[index]
    state_unit = schema_description(f"initial_state.{state}").rpartition(", ")[2]
    for weights in ("controller.q", "controller.catch.q"):
        assert "inverse squares of their units" in schema_description(f"{weights}[0]")
        assert NUMBERS[f"{weights}[{index}]"].unit == inverse_square(state_unit)


def test_interval_notation_marks_open_and_closed_ends():
    assert Bounds(0.0, 1e6, low_open=True).text() == "(0, 1e6]"
    assert Bounds(1e-5, 0.05).text() == "[1e-5, 0.05]"
    assert number_text(4294967295) == "4294967295"
    assert number_text(-1e4) == "-1e4"


@pytest.mark.parametrize("name", sorted(CARTPOLE_PRESETS))
def test_an_untouched_preset_sends_its_name_alone(name):
    values = form_values(resolve({"preset": name}))
    assert preset_request(name, values) == {"preset": name}


@pytest.mark.parametrize("name", sorted(CARTPOLE_PRESETS))
def test_the_request_sent_resolves_to_what_the_inputs_show(name):
    values = form_values(resolve({"preset": name}))
    values["controller.beta[3]"] = 80.0
    values["initial_state.theta"] = 0.4
    values["ticked:model"] = False
    values["model.pole_length"] = 0.6
    values["ticked:controller.u_max"] = True
    values["controller.u_max"] = 150.0
    request = preset_request(name, values)
    resolved = resolve(request)
    assert resolved.controller.beta[3] == 80.0
    assert resolved.initial_state.theta == 0.4
    assert resolved.model is not None and resolved.model.pole_length == 0.6
    assert resolved.controller.u_max == 150.0
    if resolved.controller.kind != "swingup":  # a hidden catch mirrors the law's own gains
        values["controller.catch.beta[3]"] = 80.0
    assert form_values(resolved) == values


def test_only_what_changed_is_sent():
    base = resolve({"preset": "scenario-2"})
    values = form_values(base)
    values["controller.gamma"] = 2.0
    assert preset_request("scenario-2", values) == {
        "preset": "scenario-2",
        "controller": {"gamma": 2.0},
    }
    assert overrides({"a": {"b": 1, "c": [1, 2]}}, {"a": {"b": 1, "c": [1, 3]}}) == {
        "a": {"c": [1, 2]}
    }


def test_ticked_toggles_send_null():
    base = resolve({"preset": "scenario-2"})
    values = form_values(base)
    assert values["ticked:model"] and not values["ticked:controller.u_max"]
    values["ticked:disturbance.t_end"] = True
    tree = full_request(base, values)
    assert tree["model"] is None and tree["controller"]["u_max"] is None
    assert tree["disturbance"]["t_end"] is None


def test_refusals_name_the_input_the_field_and_the_rule():
    values = form_values(resolve({"preset": "scenario-1"}))
    values["plant.cart_mass"] = 0.0
    values["controller.beta[1]"] = 0.0
    with pytest.raises(ValidationError) as refused:
        resolve(preset_request("scenario-1", values))
    found = dict(problems(refused.value))
    assert set(found) == {"plant.cart_mass", "controller.beta[1]"}
    line = describe("controller.beta[1]", found["controller.beta[1]"])
    assert line == "β2 (controller.beta[1]): Input should be greater than 0"


def test_cross_field_refusals_are_named_too():
    values = form_values(resolve({"preset": "scenario-1"}))
    values["control_period"] = 0.003
    with pytest.raises(ValidationError) as refused:
        resolve(preset_request("scenario-1", values))
    assert describe(*problems(refused.value)[0]).startswith("sample every (output_period): ")


def test_a_refusal_of_a_whole_list_names_each_of_its_inputs():
    values = form_values(resolve({"preset": "lqr-baseline"}))
    values["plant.gravity"] = 0.0
    with pytest.raises(ValidationError) as refused:
        resolve(preset_request("lqr-baseline", values))
    path, message = problems(refused.value)[0]
    assert path == "controller.q"
    assert describe(path, message).startswith("Qx, Qẋ, Qθ, Qθ̇ (controller.q): no stabilising")
    assert inputs_of("controller.q") == [f"controller.q[{i}]" for i in range(4)]


def test_choices_map_what_is_shown_to_the_schemas_literals():
    assert set(CHOICES["controller.kind"].options.values()) == {"api", "lqr", "none", "swingup"}
    assert set(CHOICES["disturbance.kind"].options.values()) == {"none", "sine", "step", "noise"}
    assert {toggle.path for toggle in TOGGLES.values()} == {
        "model",
        "controller.u_max",
        "disturbance.t_end",
        "rig.track",
        "rig.angle_limit",
        "rig.actuator",
        "rig.sensors",
        "rig.sensors.cart_resolution",
        "rig.sensors.angle_resolution",
    }


def test_the_ideal_bench_shows_every_rig_part_unticked_and_sends_no_rig():
    values = form_values(resolve({"preset": "scenario-1"}))
    parts = ("rig.track", "rig.angle_limit", "rig.actuator", "rig.sensors")
    assert not any(values[f"ticked:{part}"] for part in parts)
    assert full_request(resolve({"preset": "scenario-1"}), values)["rig"] is None


def test_ticking_end_stops_sends_a_track_and_nothing_else_of_a_rig():
    values = form_values(resolve({"preset": "scenario-1"}))
    values["ticked:rig.track"] = True
    values["rig.track.half_length"] = 0.4
    rig = resolve(preset_request("scenario-1", values)).rig
    assert rig is not None and rig.track.half_length == 0.4
    assert (rig.angle_limit, rig.actuator, rig.sensors, rig.delay) == (None, None, None, 0)


def test_a_rig_preset_shows_its_bench_and_unticking_every_part_makes_it_ideal():
    values = form_values(resolve({"preset": "ip02"}))
    assert values["rig.track.half_length"] == 0.35
    assert values["rig.actuator.kind"] == "dc_motor" and values["rig.actuator.back_emf"] == 7.7
    assert values["rig.sensors.velocity.kind"] == "filtered_difference"
    assert values["ticked:rig.sensors.cart_resolution"]
    for part in ("rig.track", "rig.angle_limit", "rig.actuator", "rig.sensors"):
        values[f"ticked:{part}"] = False
    assert preset_request("ip02", values) == {"preset": "ip02", "rig": None}


def test_a_rig_part_of_another_kind_gets_its_own_fields():
    values = form_values(resolve({"preset": "ip02"}))
    values["rig.actuator.kind"] = "force"
    values["rig.actuator.limit"] = 12.0
    values["ticked:rig.sensors.cart_resolution"] = False  # the cart's position uncounted
    values["rig.sensors.noise.x"] = 1e-4
    values["rig.delay"] = 2
    rig = resolve(preset_request("ip02", values)).rig
    assert rig.actuator.kind == "force" and rig.actuator.limit == 12.0
    assert rig.sensors.cart_resolution is None and rig.sensors.noise.x == 1e-4
    assert rig.sensors.angle_resolution == pytest.approx(2 * 3.141592653589793 / 4096)
    assert rig.delay == 2


def test_refusals_of_rig_fields_name_the_input_and_the_field():
    values = form_values(resolve({"preset": "ip02"}))
    values["rig.track.half_length"] = 0.0
    with pytest.raises(ValidationError) as refused:
        resolve(preset_request("ip02", values))
    found = dict(problems(refused.value))
    assert describe("rig.track.half_length", found["rig.track.half_length"]) == (
        "track ± (rig.track.half_length): Input should be greater than 0"
    )
    values["rig.track.half_length"] = 0.35
    values["rig.sensors.velocity.cutoff"] = 300.0  # above the Nyquist frequency at 500 Hz
    with pytest.raises(ValidationError) as refused:
        resolve(preset_request("ip02", values))
    found = dict(problems(refused.value))
    assert "Nyquist" in found["rig.sensors.velocity.cutoff"]
    assert inputs_of("rig.sensors.velocity.cutoff") == ["rig.sensors.velocity.cutoff"]


WHEEL_PRESET_NAMES = ("wheel-catch", "wheel-kicked", "wheel-mismatch", "wheel-lqr")


@pytest.mark.parametrize("name", WHEEL_PRESET_NAMES)
def test_a_wheel_presets_inputs_send_just_the_preset(name):
    values = form_values(resolve({"preset": name}))
    assert set(values) == {*WHEEL_FORM.numbers, *WHEEL_FORM.choices, *WHEEL_FORM.toggles}
    assert preset_request(name, values) == {"preset": name}


def test_the_wheels_form_has_its_own_plant_state_and_rig_and_no_cart():
    paths = set(WHEEL_FORM.numbers)
    assert {
        "plant.pendulum_inertia",
        "plant.wheel_inertia",
        "plant.mass_moment",
        "initial_state.phi",
        "initial_state.phi_dot",
        "rig.torque_limit",
        "rig.wheel_speed_limit",
    } <= paths
    assert not any("cart" in path or path.startswith("initial_state.x") for path in paths)
    assert "controller.x_ref" not in paths
    assert "swingup" not in WHEEL_FORM.choices["controller.kind"].options.values()


@pytest.mark.parametrize("path", sorted(p for p in WHEEL_FORM.numbers if not p.startswith("c")))
def test_a_wheel_inputs_unit_is_its_schemas(path):
    number = WHEEL_FORM.numbers[path]
    assert number.unit in number.description, "the unit drifted from the schema"
    assert number.bounds == schema_bounds(path, "inertia_wheel")


def test_the_wheels_torques_are_in_newton_metres():
    for path in ("controller.g_hat0", "controller.u_max", "disturbance.amplitude"):
        number = WHEEL_FORM.numbers[path]
        assert number.unit == "N·m" and "N·m" in number.description
    assert "N·m" in WHEEL_FORM.numbers["controller.r"].unit


def test_a_wheels_refusal_is_named_by_its_input():
    values = form_values(resolve({"preset": "wheel-catch"}))
    values["plant.mass_moment"] = 0.0
    with pytest.raises(ValidationError) as raised:
        resolve(preset_request("wheel-catch", values))
    (path, message), *_ = problems(raised.value)
    assert path == "plant.mass_moment"
    assert describe(path, message, WHEEL_FORM).startswith("m̄ (plant.mass_moment): ")


def test_the_wheels_rig_unticked_is_no_rig_and_ticked_is_its_limits():
    values = form_values(resolve({"preset": "wheel-catch"}))
    assert values["ticked:rig.torque_limit"] and values["rig.wheel_speed_limit"] == 1500.0
    values["ticked:rig.torque_limit"] = values["ticked:rig.wheel_speed_limit"] = False
    assert resolve(preset_request("wheel-catch", values)).rig is None
    values["ticked:rig.wheel_speed_limit"] = True
    values["rig.wheel_speed_limit"] = 300.0
    rig = resolve(preset_request("wheel-catch", values)).rig
    assert rig.wheel_speed_limit == 300.0 and rig.torque_limit is None


# --- a swing-up's swing law and catch ------------------------------------------------------


def test_the_swing_up_folder_shows_for_swingup_alone_and_its_catch_inputs_follow_its_law():
    (folder,) = [section for section in SECTIONS if section.title.startswith("Swing-up")]
    swung = form_values(resolve({"preset": "ip02-swing-up"}))
    balanced = form_values(resolve({"preset": "ip02"}))
    assert shown(folder.when, swung) and not shown(folder.when, balanced)
    assert shown(NUMBERS["controller.catch.beta[0]"].when, swung)
    assert not shown(NUMBERS["controller.catch.q[0]"].when, swung)
    lqr = form_values(resolve({"preset": "ip02-swing-up-lqr"}))
    assert shown(NUMBERS["controller.catch.q[0]"].when, lqr)
    assert not shown(NUMBERS["controller.catch.beta[0]"].when, lqr)
    assert not shown(NUMBERS["controller.catch.beta[0]"].when, balanced)  # both must hold


def test_the_swing_law_and_catch_inputs_go_into_the_request():
    values = form_values(resolve({"preset": "ip02-swing-up"}))
    values["controller.swing.energy_step"] = 0.1
    values["controller.catch.beta[0]"] = 2.5
    values["controller.catch.angle"] = 0.3
    sent = preset_request("ip02-swing-up", values)
    assert sent == {
        "preset": "ip02-swing-up",
        "controller": {
            "swing": {"energy_step": 0.1},
            "catch": {"beta": [2.5, *IP02_SWING_BETA[1:]], "angle": 0.3},
        },
    }
    values["controller.catch.kind"] = "lqr"
    lqr = resolve(preset_request("ip02-swing-up", values)).controller.catch
    assert lqr.kind == "lqr" and lqr.angle == 0.3


@pytest.mark.parametrize(
    ("preset", "kind", "gains"),
    [("ip02", "api", {"beta": IP02_BETA}), ("ip02-lqr", "lqr", {"q": IP02_LQR["q"], "r": 1.0})],
)
def test_switching_a_balancing_preset_to_swingup_catches_with_its_own_law_and_gains(
    preset, kind, gains
):
    values = form_values(resolve({"preset": preset}))
    values["controller.kind"] = "swingup"
    controller = resolve(preset_request(preset, values)).controller
    assert controller.catch.kind == kind
    assert controller.catch.model_dump(include=set(gains)) == gains
    assert (controller.catch.angle, controller.catch.hysteresis) == (CATCH_ANGLE, CATCH_HYSTERESIS)
    assert controller.swing == Swing()
    untouched = form_values(resolve({"preset": preset}))
    assert preset_request(preset, untouched) == {"preset": preset}  # hidden: nothing sent


def test_a_map_cell_over_swing_fields_keeps_its_values_through_the_inputs():
    # Play this cell loads the cell's whole request into the inputs; the tab then sends what
    # the inputs hold, which must still be the cell's.
    cell = resolve(
        {
            "preset": "ip02-swing-up",
            "controller": {"swing": {"energy_gain": 7.5}, "catch": {"angle": 0.25}},
        }
    )
    sent = resolve(preset_request("ip02-swing-up", form_values(cell)))
    assert sent.controller.swing.energy_gain == 7.5 and sent.controller.catch.angle == 0.25
    assert sent == cell
