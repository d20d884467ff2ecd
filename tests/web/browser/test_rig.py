"""Facts about a rig on the page: its end stops, its trip in words, its actuator's band, its
measured states and its folder of inputs."""

from __future__ import annotations

import pytest

from .support import (
    chart,
    chart_parts,
    choose,
    node,
    number_input,
    open_folder,
    present,
    set_number,
    skip_to_end,
    until,
)

GREY, RED = (70, 70, 80), (230, 20, 20)


def colour(page, name: str) -> tuple | None:
    """The colour of the scene node at ``name``, if it has one yet."""
    props = node(page, name)["props"]
    return tuple(props["color"]) if props else None


def test_ip02_has_end_stops_and_a_motor_band_and_the_ideal_bench_has_neither(tab_at):
    tab = tab_at("/?preset=ip02")
    page = tab.page
    assert until(lambda: node(page, "/track/stop+")["visible"] is True)
    for name in ("/track/stop-", "/track/stop+"):
        assert node(page, name)["visible"] is True and colour(page, name) == GREY
    assert until(lambda: node(page, "/track/stop+")["position"][0] == pytest.approx(0.575))
    assert node(page, "/track/stop-")["position"][0] == pytest.approx(-(0.35 + 0.2 + 0.025))
    # the u chart shows the motor's limit as a band named in its legend
    page.get_by_role("button", name="Run").click()
    skip_to_end(page, timeout=90_000)
    u = chart(page, "Control force u")
    assert u["labels"][3:5] == ["+limit 17.2 N (the motor at rest, 10 V)", "−limit 17.2 N"]
    assert u["dashed"][3] and u["dashed"][4]
    high = [v for v in u["data"][3] if present(v)]
    assert high and all(v == pytest.approx(17.2) for v in high)
    assert u["scales"]["N"]["max"] >= 17.2  # the axis shows the band
    # the stop the cart hits turns red
    open_folder(page, "Initial state")
    set_number(page, "x(0)", "0.3")
    set_number(page, "θ(0)", "0.15")
    page.get_by_role("button", name="Run").click()
    line = skip_to_end(page)
    assert line.startswith("Outcome: tripped — the cart reached the end of the track")
    assert "|x| = 0.3511 m, at t = 0.098 s" in line
    assert until(lambda: colour(page, "/track/stop+") == RED)
    assert colour(page, "/track/stop-") == GREY
    assert node(page, "/track/failure")["visible"] is False  # the stop says it, not the pole
    choose(page, "Preset", "scenario-1")  # the ideal bench: an endless rail, any force
    assert until(lambda: node(page, "/track/stop+")["visible"] is False)
    page.get_by_role("button", name="Run").click()
    skip_to_end(page)
    assert until(lambda: chart(page, "Control force u")["labels"][3] == "+limit: none")
    u = chart(page, "Control force u")
    assert u["labels"][3] == "+limit: none"
    assert not any(present(v) for v in u["data"][3])
    assert tab.errors == []


def test_a_switch_draws_what_the_sensors_measured_over_the_true_states(tab):
    page = tab.page
    switch = page.get_by_label("Draw what the sensors measured")
    assert switch.is_disabled()  # the ideal bench measures nothing
    choose(page, "Preset", "ip02")
    page.get_by_role("button", name="Run").click()
    skip_to_end(page, timeout=90_000)
    assert until(switch.is_enabled)
    assert chart_parts(page, "Cart position x", "series", "show")[3:5] == [False, False]
    switch.check()
    assert until(lambda: chart_parts(page, "Cart position x", "series", "show")[3] is True)
    assert chart_parts(page, "Cart position x", "series", "show")[3:5] == [True, True]
    xt = chart(page, "Cart position x")
    assert xt["labels"][3:5] == ["x measured (m)", "θ measured (rad)"]
    counts = [v / 22.75e-6 for v in xt["data"][3] if present(v)]
    assert counts and all(abs(c - round(c)) < 1e-6 for c in counts)
    assert tab.errors == []


def test_the_rig_folder_puts_a_track_under_the_chapters_run_and_names_a_bad_field(tab, app):
    page = tab.page
    open_folder(page, "Rig: the lab bench")
    half_length = number_input(page, "track ±")
    assert half_length.is_disabled()  # the ideal bench: no end stops
    page.get_by_label("End stops").check()
    set_number(page, "track ±", "0")
    notice = page.locator("p").filter(has_text="rig.track.half_length")
    notice.wait_for(timeout=5000)
    assert "track ± (rig.track.half_length): Input should be greater than 0" in (
        notice.inner_text()
    )
    set_number(page, "track ±", "2")
    page.get_by_role("button", name="Run").click()
    line = skip_to_end(page)
    assert line.startswith("Outcome: tripped — the cart reached the end of the track")
    session = next(iter(app.state.viewer_sessions.open.values()))
    assert session.resolved.rig.track.half_length == 2.0
    assert session.resolved.rig.actuator is None and session.resolved.rig.sensors is None
    assert tab.errors == []
