"""Facts about goals: thresholds on a run's metrics, one model for CLI, REST and the page."""

from __future__ import annotations

import re

import pytest
from pydantic import ValidationError

from cartpole_ftc.goals import METRICS, Goal, GoalError, assess, measure, parse_goal, verdict
from cartpole_ftc.results import resolve, simulate
from cartpole_ftc.schema import Metrics


def test_a_goal_is_read_from_its_text_with_every_operator():
    for op in ("<", "<=", ">", ">=", "=="):
        assert parse_goal(f"peak_force {op} 17") == {"metric": "peak_force", "op": op, "value": 17}
    assert parse_goal("final_g_hat>-0.5")["value"] == -0.5
    assert Goal.model_validate("steady_rms.theta<2e-3").text() == "steady_rms.theta < 0.002"


@pytest.mark.parametrize(
    ("text", "named"),
    [
        ("setling_time<5", "unknown metric 'setling_time'; did you mean 'settling_time'?"),
        ("speed<5", "unknown metric 'speed'; a goal names one of settling_time"),
        ("settling_time=<5", "unknown operator '=<'"),
        ("settling_time~5", "unknown operator '~'"),
        ("peak_force<=lots", "'lots' is not a number (the threshold of peak_force)"),
        ("peak_force", "'peak_force' is not a goal: expected METRIC OPERATOR NUMBER"),
    ],
)
def test_a_bad_goal_names_what_is_wrong(text, named):
    with pytest.raises(GoalError, match="^" + re.escape(named)):
        parse_goal(text)


def test_every_metric_a_goal_may_name_is_a_number_of_the_metrics():
    numbers = {
        name
        for name, field in Metrics.model_fields.items()
        if name not in ("error_decades", "steady_rms")
    }
    assert set(METRICS) == numbers | {"steady_rms.x", "steady_rms.theta"}
    metrics = simulate({"preset": "ip02", "duration": 4.0}).metrics
    swing = {"swing_up_time", "catches", "losses", "last_catch_time"}  # a swing-up's only
    for name in METRICS:
        assert isinstance(measure(metrics, name), float) != (name in swing)
    metrics = simulate({"preset": "ip02-swing-up", "duration": 16.0}).metrics
    for name in METRICS:
        assert isinstance(measure(metrics, name), float)


def test_a_request_carries_goals_as_text_or_objects_and_refuses_an_unknown_metric():
    as_object = {"metric": "saturation", "op": "<", "value": 0.1}
    request = resolve({"goals": ["peak_force<=200", as_object]})
    assert [g.text() for g in request.goals] == ["peak_force <= 200", "saturation < 0.1"]
    with pytest.raises(ValidationError) as raised:
        resolve({"goals": ["peak_force<=200", {"metric": "peak", "op": "<", "value": 1}]})
    (error,) = raised.value.errors()
    assert error["loc"][:2] == ("goals", 1) and "unknown metric 'peak'" in error["msg"]
    assert "goals" not in resolve({}).model_dump()  # a request without goals reads as before


def test_goals_are_judged_in_order_and_an_unmeasured_metric_fails():
    result = simulate(
        {"preset": "paper-gains", "goals": ["settling_time<5", "peak_force>1000", "chatter<1"]}
    )
    never, peak, chatter = result.goals
    assert (never.passed, never.measured) == (False, None)
    assert peak.passed and peak.measured == result.metrics.peak_force
    assert not chatter.passed and chatter.measured is None  # it diverged before the last quarter
    assert verdict(never) == "settling_time < 5: failed (not measured)"
    assert verdict(peak).startswith(f"peak_force > 1000: passed ({result.metrics.peak_force:.4g}")


def test_equality_and_the_edges_of_the_operators_are_exact():
    metrics = simulate({"preset": "ip02-lqr", "duration": 4.0}).metrics
    assert metrics.saturation == 0.0
    goals = [Goal.model_validate(t) for t in ("saturation==0", "saturation<0", "saturation<=0")]
    assert [r.passed for r in assess(goals, metrics)] == [True, False, True]


def test_a_result_without_goals_has_none_and_leaves_them_out_of_its_json():
    result = simulate({"duration": 1.0})
    assert result.goals is None and "goals" not in result.model_dump()
