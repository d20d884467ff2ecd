"""Facts about an inertia-wheel request: its fields, its errors, its result's columns."""

from __future__ import annotations

import math

import pytest
from pydantic import ValidationError

from cartpole_ftc import simulate
from cartpole_ftc.cli import main
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest, WheelRequest

# The contract of the issue, as it reads.
COLUMNS = "t, theta, theta_dot, phi, phi_dot, z1, z2, z3, z4, u, g_hat, u_min, u_max".split(", ")  # noqa: SIM905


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


def test_a_wheel_run_has_the_wheels_columns_and_z_of_its_own_normal_form():
    result = simulate({"preset": "wheel-catch", "duration": 1.0})
    trajectory = result.model_dump()["trajectory"]
    assert list(trajectory) == COLUMNS
    assert trajectory["z3"][0] == pytest.approx(
        result.request.plant.pendulum_inertia * 0.29552020666, rel=1e-9
    )  # J_p sin 0.3


def test_the_wheel_speed_limit_trips_the_run_and_says_why():
    result = simulate({"preset": "wheel-catch", "rig": {"wheel_speed_limit": 100.0}})
    assert result.status == "tripped"
    assert "wheel_speed_limit (100 rad/s)" in result.reason


def test_the_torque_limit_bounds_the_torque():
    result = simulate({"preset": "wheel-catch", "rig": {"torque_limit": 0.2}, "duration": 2})
    assert max(map(abs, result.trajectory.u)) == pytest.approx(0.2)
    assert result.metrics.saturation > 0


def test_the_command_line_runs_a_wheel_preset(capsys):
    assert main(["simulate", "--preset", "wheel-catch"]) == 0
    out = capsys.readouterr().out
    m = simulate({"preset": "wheel-catch"}).metrics
    assert out.startswith("status: converged")
    assert f"peak_force: {m.peak_force:.4g} N m\n" in out  # a torque
    assert f"max_cart_excursion: {m.max_cart_excursion:.4g} rad/s (the wheel's peak speed)" in out
    assert main(["simulate", "--preset", "wheel-catch", "--set", "plant.cart_mass=2"]) == 2
    assert "plant.cart_mass" in capsys.readouterr().err


def test_the_disturbance_is_a_torque_on_the_motors_channel():
    body = {
        "system": "inertia_wheel",
        "controller": {"kind": "none"},
        "initial_state": {"theta": 0.0},
        "disturbance": {"kind": "step", "amplitude": 0.01},
        "duration": 0.1,
        "output_period": 0.1,
    }
    result = simulate(body)
    p, t, torque = result.request.plant, result.trajectory.t[-1], 0.01
    # linearised upright: J_p θ̈ = m̄ g θ − τ, so θ = −(τ/(m̄ g))(cosh ωt − 1), ω² = m̄ g/J_p
    pull = p.mass_moment * p.gravity
    omega = math.sqrt(pull / p.pendulum_inertia)
    theta_dot = -(torque / pull) * omega * math.sinh(omega * t)
    assert result.trajectory.theta[-1] == pytest.approx(
        -(torque / pull) * (math.cosh(omega * t) - 1.0), rel=1e-4
    )
    # and I_w(θ̈ + φ̈) = τ: the wheel's absolute speed grows as τ t/I_w
    absolute = result.trajectory.theta_dot[-1] + result.trajectory.phi_dot[-1]
    assert absolute == pytest.approx(torque * t / p.wheel_inertia, rel=1e-9)
    assert result.trajectory.theta_dot[-1] == pytest.approx(theta_dot, rel=1e-4)
