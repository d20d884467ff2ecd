"""Facts about the verdict line: the linear limit in one line, for the api law only."""

from __future__ import annotations

from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.verdict import verdict_line


def test_the_default_gains_read_stable_with_the_slowest_mode_and_its_time_constant():
    line = verdict_line(resolve({"preset": "hand-tuned"}))
    assert line == (
        "<small>Gain check — linear limit: stable, slowest mode −0.12 ± 1.63j (τ = 8.3 s)</small>"
    )


def test_the_printed_gains_read_unstable_with_the_unstable_pair():
    line = verdict_line(resolve({"preset": "paper-gains"}))
    assert "linear limit: unstable, 11.87 ± 25.99j" in line


def test_a_model_unlike_the_plant_adds_the_true_plants_verdict():
    model = {"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.5}
    request = resolve({"preset": "hand-tuned", "plant": {"pole_length": 0.7}, "model": model})
    assert "; true plant: stable, slowest mode" in verdict_line(request)
