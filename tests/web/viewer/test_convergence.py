"""Facts about the convergence view: the errors it draws and the time per decade."""

from __future__ import annotations

import numpy as np
import pytest

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer.convergence import (
    MIN_MARK_GAP,
    ZOOM_MARGIN,
    decade_marks,
    decade_table,
    decade_times,
    normal_form_error,
    ratio_line,
    settling_end,
    settling_stroke,
    state_error,
)
from cartpole_ftc.viewer.recording import Recording
from cartpole_ftc.viewer.ticks import LOG_FLOOR, LOG_TOP


@pytest.fixture(scope="module")
def finite_time() -> Recording:
    return Recording.of(resolve({"preset": "hand-tuned", "controller": {"gamma": 0.0}}))


@pytest.fixture(scope="module")
def lqr() -> Recording:
    return Recording.of(resolve({"preset": "lqr-baseline"}))


def test_the_error_is_the_settling_error_and_never_below_the_floor(finite_time):
    x, theta = finite_time.column("x"), finite_time.column("theta")
    expected = np.maximum(np.maximum(np.abs(x), np.abs(theta)), LOG_FLOOR)
    assert np.array_equal(state_error(finite_time), expected)
    assert state_error(finite_time).min() >= LOG_FLOOR


def test_the_normal_form_error_is_measured_from_z_ref(finite_time):
    request = resolve({"preset": "hand-tuned", "controller": {"x_ref": 0.5}, "duration": 1.0})
    shifted = Recording.of(request)
    z = np.column_stack([shifted.column(f"z{i}") for i in range(1, 5)])
    z[:, 0] -= 0.5
    assert np.allclose(normal_form_error(shifted), np.maximum(np.linalg.norm(z, axis=1), LOG_FLOOR))


def test_the_settling_instant_is_a_stroke_from_floor_to_top(finite_time):
    stroke = settling_stroke(finite_time)
    marked = np.flatnonzero(~np.isnan(stroke))
    assert len(marked) == 2 and marked[1] == marked[0] + 1
    assert stroke[marked[0]] == LOG_FLOOR and stroke[marked[1]] == LOG_TOP
    assert abs(finite_time.t[marked[0]] - finite_time.run.settling_time) <= 0.011


def test_a_finite_time_law_takes_less_time_for_each_decade(finite_time):
    spans = [value for _, value in decade_times(finite_time.run)[1:7]]
    assert spans == pytest.approx([2.73, 2.83, 2.04, 1.50, 1.06, 0.76], abs=0.02)


def test_an_exponential_law_takes_the_same_time_for_each_decade(lqr):
    spans = [value for _, value in decade_times(lqr.run)[1:7]]
    assert max(spans) - min(spans) < 0.15 and all(1.8 < s < 2.0 for s in spans)


def test_the_table_has_a_reference_column_only_with_a_reference(finite_time, lqr):
    alone = decade_table(finite_time.run)
    assert "| 1e-1 → 1e-2 | 2.73 s |" in alone and "reference" not in alone
    both = decade_table(finite_time.run, lqr.run)
    assert "| error falls | this run | reference |" in both
    assert "| 1e-1 → 1e-2 | 2.73 s | 1.85 s |" in both


def test_the_ratio_of_decades_is_shown_beside_the_prediction_for_the_ell_in_use(finite_time, lqr):
    line = ratio_line(finite_time.run, finite_time.request)
    assert "**0.72**" in line and "predicts 0.70 for ℓ = 1 with γ = 0" in line
    ell_2 = Recording.of(resolve({"preset": "hand-tuned", "controller": {"gamma": 0.0, "ell": 2}}))
    assert "predicts 0.85 for ℓ = 2" in ratio_line(ell_2.run, ell_2.request)
    exponential = ratio_line(lqr.run, lqr.request)
    assert "**1.0" in exponential and "(1 for an exponential law)" in exponential


def test_the_settling_region_ends_a_quarter_past_the_last_decade_within_the_run():
    played = run(resolve({"preset": "scenario-1"}))
    last = max(t for _, t in played.error_decades if t is not None)
    assert settling_end(played) == pytest.approx(ZOOM_MARGIN * last)
    times, labels = decade_marks(played, settling_end(played))
    assert labels == ("1e-1", "1e-2", "1e-3", "1e-4")  # 1e-5, 0.26 s after 1e-4: unlabelled
    assert times == tuple(played.error_decades[i][1] for i in range(4))
    gaps = np.diff(times)
    assert (gaps >= MIN_MARK_GAP * settling_end(played)).all()
    diverged = run(resolve({"preset": "paper-gains"}))
    assert settling_end(diverged) == diverged.samples[-1, 0]  # nothing settles: all of it
    assert decade_marks(diverged, settling_end(diverged)) == ((), ())
