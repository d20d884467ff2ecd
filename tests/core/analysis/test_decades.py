"""Facts about the time per decade of the error: measured and predicted ratios."""

from __future__ import annotations

import pytest

from cartpole_ftc import simulate
from cartpole_ftc.analysis.decades import decade_times, measured_ratio, predicted_ratio
from cartpole_ftc.schema import ErrorDecade, Metrics

from .test_candidates import METRICS


def metrics_with(times: list[float | None]) -> Metrics:
    """Metrics whose error last exceeded 1e-1, 1e-2, … at ``times``."""
    decades = [ErrorDecade(level=10.0 ** -(k + 1), time=t) for k, t in enumerate(times)]
    return METRICS.model_copy(update={"error_decades": decades})


def test_the_prediction_is_ten_to_minus_two_over_4_ell_n_minus_3():
    assert predicted_ratio(1) == pytest.approx(10 ** (-2 / 13))
    assert [round(predicted_ratio(ell), 2) for ell in (1, 2, 5)] == [0.70, 0.85, 0.94]
    assert predicted_ratio(1) < predicted_ratio(2) < predicted_ratio(50) < 1


def test_equal_decades_give_one_and_halving_decades_give_one_half():
    assert measured_ratio(metrics_with([1, 3, 5, 7, 9, 11, 13, 15])) == pytest.approx(1.0)
    halving = [0.0, 8.0, 12.0, 14.0, 15.0, 15.5, 15.75, 15.875]
    assert decade_times(metrics_with(halving)) == [4.0, 2.0, 1.0, 0.5, 0.25]  # 1e-2 to 1e-7
    assert measured_ratio(metrics_with(halving)) == pytest.approx(0.5)


def test_decades_stop_at_the_first_that_did_not_complete():
    metrics = metrics_with([0.0, 8.0, 12.0, None, 15.0, 15.5, 15.75, 15.875])
    assert decade_times(metrics) == [4.0]
    assert measured_ratio(metrics) is None


def test_the_pure_law_follows_the_prediction_and_the_sign_term_makes_the_decades_grow():
    pure = simulate({"preset": "hand-tuned", "controller": {"gamma": 0.0}}).metrics
    assert measured_ratio(pure) == pytest.approx(predicted_ratio(1), abs=0.03)
    shipped = simulate({"preset": "hand-tuned"}).metrics
    assert measured_ratio(shipped) > 1
    lqr = simulate({"preset": "lqr-baseline"}).metrics
    assert measured_ratio(lqr) == pytest.approx(1.0, abs=0.03)  # exponential: equal decades
