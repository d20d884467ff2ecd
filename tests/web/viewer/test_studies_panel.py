"""Facts about the Studies panel: the curves it draws from a sweep's points and its chart."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc.analysis.studies import STUDIES
from cartpole_ftc.analysis.sweep import SweepAxis
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.settings import Settings
from cartpole_ftc.viewer.studies_panel import LINES, chart_series, curves, log_scale


@pytest.fixture(scope="module")
def ratios():
    """The decade-ratio study at ℓ = 1 and 2, 60 s runs."""
    spec = STUDIES["decade-ratio"].spec({"duration": 60.0})
    axis = SweepAxis.model_validate({"path": "controller.ell", "from": 1, "to": 2, "steps": 2})
    theory = spec.theory.model_copy(update={"values": spec.theory.values[:2]})
    executor = LocalExecutor(workers=2)
    try:
        short = spec.model_copy(update={"axis": axis, "theory": theory})
        yield short.prepare(Settings()).execute(executor)
    finally:
        executor.close()


def test_a_line_per_series_then_the_theory_where_it_predicts_the_quantity(ratios):
    x, lines = curves(ratios, "decade_ratio")
    assert x.tolist() == [1.0, 2.0]
    (name, measured), (theory_name, theory) = lines
    assert name == "base" and theory_name == "theory"
    assert measured.tolist() == [p.decade_ratio for p in ratios.points]
    assert theory == pytest.approx([10 ** (-2 / 13), 10 ** (-2 / 29)])
    _, others = curves(ratios, "metrics.peak_force")
    assert [name for name, _ in others] == ["base"]  # the theory predicts the ratio only


def test_a_quantity_a_run_lacks_is_a_gap(ratios):
    shipped = ratios.model_copy(deep=True)
    shipped.points[0].decade_ratio = None
    _, lines = curves(shipped, "decade_ratio")
    assert math.isnan(lines[0][1][0]) and not math.isnan(lines[0][1][1])


def test_the_chart_always_has_as_many_lines_the_unused_hidden_and_the_theory_dashed():
    series = chart_series(["tuned", "hand-tuned", "theory"])
    assert len(series) == LINES + 1
    assert [s["label"] for s in series[1:4]] == ["tuned", "hand-tuned", "theory"]
    assert "dash" in series[3] and "dash" not in series[1]
    assert all(s["show"] is False for s in series[4:])


def test_a_quantity_spanning_decades_is_drawn_on_a_log_axis():
    assert log_scale(np.array([1e-6, 1e-3, math.nan]))
    assert not log_scale(np.array([3.5, 4.9, 5.0]))
    assert not log_scale(np.array([0.0, 1e-3, 1.0]))  # a zero cannot be on a log axis
