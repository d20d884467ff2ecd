"""Facts about the inertia-wheel pendulum on the page: a link to a wheel preset opens it,
its scene and charts replace the cart's, a run settles the pendulum and spins the wheel down,
the outcome line says so in the wheel's words; a cart–pole preset then brings the cart's
page back as it was."""

from __future__ import annotations

import re

from cartpole_ftc.results import resolve
from cartpole_ftc.systems import registry
from cartpole_ftc.viewer import outcome as words

from .conftest import keep_screenshot
from .support import (
    chart,
    choose,
    node,
    number_input,
    open_tab,
    outcome,
    play_fast,
    skip_to_end,
    time_slider_to_end,
    until,
)

WHEEL_SPEED, THETA, TORQUE = "Wheel speed φ̇", "Pendulum angle θ", "Motor torque τ"
CART = "Cart position x"
# The turn of a scene node, as the browser holds it.
WXYZ = "(name) => window.__viserMutable?.nodePoseData?.[name]?.wxyz ?? null"


def expected_line(preset: str) -> str:
    """The outcome line the core's run of ``preset`` gives, as the page's text shows it."""
    request = resolve({"preset": preset})
    return words.final_outcome(registry.run(request), request).replace("**", "")


def shown(page, title: str) -> bool:
    """Whether the chart whose title starts with ``title`` is on the page."""
    return page.get_by_text(title).first.is_visible()


def wheel_turn(page) -> list[float] | None:
    """The wheel's turn on the pendulum (w, x, y, z) as the browser has it."""
    return page.evaluate(WXYZ, "/wheel/pendulum/wheel")


def test_a_wheel_link_opens_the_wheel_which_settles_and_a_cart_preset_brings_the_cart_back(
    tab_at,
):
    watched = tab_at("/?preset=wheel-catch")
    page = watched.page
    assert until(lambda: node(page, "/wheel")["visible"] is True)
    assert node(page, "/track")["visible"] is False
    assert page.get_by_text("Inertia wheel: the finite-time law catches").first.is_visible()
    for label in ("J_p [kg·m²]", "I_w [kg·m²]", "φ̇(0) [rad/s]", "u_max [N·m]"):
        assert number_input(page, label).count() == 1, label  # in folders, folded
    assert number_input(page, "M [kg]").count() == 0  # the cart's inputs are gone
    assert page.get_by_label("kick torque (N·m)").input_value() == "0.3"
    assert page.locator("p").filter(has_text=re.compile("^Preview: converges")).count()
    play_fast(page)
    page.get_by_role("button", name="Run").click()
    turns = []
    assert until(lambda: turns.append(wheel_turn(page)) or len(set(map(tuple, turns))) > 3)
    time_slider_to_end(page)
    line = outcome(page)
    assert line == expected_line("wheel-catch")
    assert line.startswith("Outcome: converged — settled at t = 6.8")
    assert "max(|θ|, 0.01 s·|φ̇|) < 0.001" in line
    assert shown(page, WHEEL_SPEED) and shown(page, THETA) and shown(page, TORQUE)
    assert not shown(page, CART)
    speed = chart(page, WHEEL_SPEED)
    assert speed["labels"][1] == "φ̇ (rad/s)"
    assert speed["labels"][2] == "+limit 1500 rad/s (the rig's wheel-speed limit: the run trips)"
    phi_dot = speed["data"][1]
    assert max(abs(v) for v in phi_dot) > 800  # it spun up to throw the pendulum back
    assert abs(phi_dot[-1]) < 0.1  # and came to rest
    theta = chart(page, THETA)["data"][1]
    assert abs(theta[0] - 0.3) < 1e-9 and abs(theta[-1]) < 1e-3
    torque = chart(page, TORQUE)
    assert torque["labels"][1:4] == [
        "τ max (N·m)",
        "τ min (N·m)",
        "+limit 0.5 N·m (the rig's torque limit)",
    ]
    metrics = page.locator("p").filter(has_text="peak |τ|").first.inner_text()
    assert "N·m" in metrics and "max |φ̇|" in metrics and "max |x|" not in metrics
    keep_screenshot(page, "inertia-wheel.png")
    open_tab(page, "Convergence")
    errors = chart(page, "Convergence: error")
    assert errors["labels"][1] == "max(|θ|, 0.01 s·|φ̇|)"
    assert page.get_by_text("Ratio of consecutive decades").first.is_visible()
    open_tab(page, "Live plots")

    choose(page, "Preset", "scenario-1")
    assert until(lambda: node(page, "/track")["visible"] is True)
    assert node(page, "/wheel")["visible"] is False
    assert until(lambda: shown(page, CART) and not shown(page, WHEEL_SPEED))
    assert until(lambda: number_input(page, "M [kg]").count() == 1)
    assert page.get_by_label("kick force (N)").input_value() == "100"
    assert number_input(page, "J_p [kg·m²]").count() == 0
    page.get_by_role("button", name="Run").click()
    line = skip_to_end(page)
    assert line == expected_line("scenario-1")
    assert "max(|x − x_ref|, |θ|)" in line
    assert chart(page, CART)["labels"][1:3] == ["x (m)", "θ (rad)"]
    assert watched.errors == []


def test_the_wheels_analyses_say_they_are_not_offered_for_it(tab_at):
    tab = tab_at("/?preset=wheel-mismatch")
    page = tab.page
    assert until(lambda: node(page, "/wheel")["visible"] is True)
    page.get_by_role("tab", name="Map").click()
    note = page.get_by_text("The map is not on the page for the inertia-wheel pendulum yet")
    note.first.wait_for()
    assert page.get_by_role("button", name="Run map").is_disabled()
    choose(page, "Preset", "scenario-1")
    assert until(lambda: page.get_by_role("button", name="Run map").is_enabled())
    assert tab.errors == []
