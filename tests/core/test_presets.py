"""Facts about the presets."""

from __future__ import annotations

import pytest

from cartpole_ftc import simulate
from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve


def test_the_four_presets_exist():
    assert set(PRESETS) == {"scenario-1", "scenario-2", "paper-gains", "lqr-baseline"}


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_each_preset_reads_well_and_resolves(name):
    preset = PRESETS[name]
    assert preset.name == name and len(preset.title) > 10 and len(preset.description) > 100
    assert resolve({"preset": name}).preset == name


def test_paper_gains_are_the_printed_ones_and_the_description_says_why_they_fail():
    request = resolve({"preset": "paper-gains"})
    assert request.controller.beta == [13.0, 12.0, 11.0, 20.0]
    assert "diverge" in PRESETS["paper-gains"].description
    assert "Routh" in PRESETS["paper-gains"].description


def test_scenarios_differ_only_by_the_disturbance():
    one, two = resolve({"preset": "scenario-1"}), resolve({"preset": "scenario-2"})
    assert one.model_dump(exclude={"preset", "disturbance"}) == two.model_dump(
        exclude={"preset", "disturbance"}
    )


def test_lqr_baseline_converges_from_the_chapters_initial_state():
    assert simulate({"preset": "lqr-baseline"}).status == "converged"
