"""Facts about pinning the controller's model while an analysis varies the plant."""

from __future__ import annotations

from cartpole_ftc.analysis.pinning import pin_model
from cartpole_ftc.results import resolve

BASE = resolve({"preset": "scenario-1", "plant": {"cart_mass": 2.5}}).model_dump()


def test_a_varied_plant_pins_a_null_model_to_the_bases_plant():
    pinning = pin_model(BASE, ["plant.pole_length", "initial_state.x"])
    assert pinning.pinned and BASE["model"] is None  # the base itself is left alone
    assert pinning.base["model"] == {"cart_mass": 2.5, "pole_mass": 1.0, "pole_length": 0.5}
    assert "M = 2.5 kg, m = 1 kg, l = 0.5 m" in pinning.note
    assert resolve(pinning.base).nominal == resolve(BASE).nominal


def test_a_path_into_the_plant_by_index_or_whole_counts_as_varying_it():
    assert pin_model(BASE, ["plant"]).pinned
    assert not pin_model(BASE, ["plants.x", "initial_state.x"]).pinned


def test_a_given_model_is_kept_and_said_to_be_pinned():
    given = {**BASE, "model": {"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.6}}
    pinning = pin_model(given, ["plant.cart_mass"])
    assert pinning.pinned and pinning.base["model"]["pole_length"] == 0.6
    assert "base's own" in pinning.note


def test_varying_the_model_itself_or_not_the_plant_pins_nothing():
    given = {**BASE, "model": {"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.6}}
    varied = pin_model(given, ["plant.cart_mass", "model.cart_mass"])
    assert not varied.pinned and varied.base is given and "varied by the analysis" in varied.note
    untouched = pin_model(BASE, ["initial_state.theta"])
    assert not untouched.pinned and untouched.base["model"] is None
    assert "not varied" in untouched.note
