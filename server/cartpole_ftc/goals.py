"""Goals: thresholds on a run's metrics, as a teacher hands them out ("balance the IP02 with
less than 10 % saturation": ``saturation<0.1``).

A goal is a metric of :class:`~cartpole_ftc.schema.Metrics` (a dotted name for a nested one,
``steady_rms.theta``), an operator among ``<``, ``<=``, ``>``, ``>=``, ``==`` and a number
in the metric's own unit (s, N, m, rad, a share 0 … 1 …). It is written either as that text
or as ``{"metric", "op", "value"}``; both validate to the same :class:`Goal`. A request's
``goals`` (a preset may carry them), ``cartpole-ftc simulate --check`` and the page all read
goals through this one model and judge them with :func:`assess`. A metric the run did not
measure (no settling time: it never settled; no chatter: it ended before its last quarter)
fails every goal on it.
"""

from __future__ import annotations

import operator
import re
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, Literal

from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from cartpole_ftc.field_paths import closest
from cartpole_ftc.strict import Strict

if TYPE_CHECKING:
    from cartpole_ftc.schema import Metrics

MAX_GOALS = 20  # goals in one request

# Every number of Metrics a goal may name, with its unit (the list of error_decades is not
# one number: its levels are goals of their own, e.g. settling_time with a tolerance).
METRICS: dict[str, str] = {
    "settling_time": "s",
    "settling_tolerance": "m and rad",
    "peak_force": "N",
    "control_energy": "N²·s",
    "iae_x": "m·s",
    "iae_theta": "rad·s",
    "max_cart_excursion": "m",
    "final_g_hat": "N",
    "saturation": "share of the control periods, 0 … 1",
    "chatter": "N",
    "steady_rms.x": "m",
    "steady_rms.theta": "rad",
    "swing_up_time": "s",
    "catches": "count",
    "losses": "count",
    "last_catch_time": "s",
}

Operator = Literal["<", "<=", ">", ">=", "=="]
OPERATORS: dict[str, Callable[[float, float], bool]] = {
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
    "==": operator.eq,
}
# A metric's name, then every symbol up to the number as the operator, so that a mistyped
# one ("=<", "~") is named as such rather than read as a different goal.
_TEXT = re.compile(r"^\s*([A-Za-z_][\w.]*)\s*([^\w\s.+-]+)\s*(\S.*?)\s*$")


class GoalError(ValueError):
    """A goal that names no metric, no operator or no number; the message says which."""


def unknown_metric_message(name: str) -> str:
    """'unknown metric …; did you mean …?', or the list of the metrics a goal may name."""
    suggestion = closest(name, METRICS)
    if suggestion is not None:
        return f"unknown metric {name!r}; did you mean {suggestion!r}?"
    return f"unknown metric {name!r}; a goal names one of {', '.join(METRICS)}"


def parse_goal(text: str) -> dict[str, Any]:
    """``"settling_time<5"`` → ``{"metric": "settling_time", "op": "<", "value": 5.0}``;
    GoalError naming what is wrong (the metric, the operator or the number)."""
    found = _TEXT.match(text)
    if found is None:
        raise GoalError(
            f"{text!r} is not a goal: expected METRIC OPERATOR NUMBER, e.g. settling_time<5, "
            f"with an operator among {' '.join(OPERATORS)}"
        )
    metric, op, number = found.groups()
    if metric not in METRICS:
        raise GoalError(unknown_metric_message(metric))
    if op not in OPERATORS:
        raise GoalError(f"unknown operator {op!r}; use one of {' '.join(OPERATORS)}")
    try:
        value = float(number)
    except ValueError:
        raise GoalError(f"{number!r} is not a number (the threshold of {metric})") from None
    return {"metric": metric, "op": op, "value": value}


class Goal(Strict):
    """One threshold on a metric of the run: passed when ``metric op value`` holds."""

    metric: str = Field(
        description=f"a metric of the run's metrics: {', '.join(METRICS)} (dotted: nested)"
    )
    op: Operator = Field(description="the comparison: <, <=, >, >= or ==")
    value: float = Field(description="the threshold, in the metric's own unit")

    @model_validator(mode="before")
    @classmethod
    def _from_text(cls, data: Any) -> Any:
        """A goal may be written as its text, ``"saturation<0.1"``."""
        if not isinstance(data, str):
            return data
        try:
            return parse_goal(data)
        except GoalError as error:
            raise PydanticCustomError("invalid_goal", str(error)) from None

    @model_validator(mode="after")
    def _known_metric(self) -> Goal:
        if self.metric not in METRICS:
            raise PydanticCustomError("unknown_metric", unknown_metric_message(self.metric))
        return self

    def text(self) -> str:
        """``saturation < 0.1``."""
        return f"{self.metric} {self.op} {self.value:g}"


class GoalResult(Strict):
    """How one goal fared in a run."""

    goal: str = Field(description="the goal as text, e.g. saturation < 0.1")
    measured: float | None = Field(
        description="the metric's value in the run, in its unit; null if the run did not "
        "measure it (it never settled; it ended before the last quarter)"
    )
    passed: bool = Field(description="whether the goal holds; false when not measured")


def measure(metrics: Metrics, name: str) -> float | None:
    """The value of metric ``name`` (dotted for a nested one) in ``metrics``, or None."""
    value: Any = metrics
    for part in name.split("."):
        value = getattr(value, part) if value is not None else None
    return None if value is None else float(value)


def assess(goals: Sequence[Goal], metrics: Metrics) -> list[GoalResult]:
    """Each goal judged on a run's metrics, in order."""
    results = []
    for goal in goals:
        measured = measure(metrics, goal.metric)
        passed = measured is not None and OPERATORS[goal.op](measured, goal.value)
        results.append(GoalResult(goal=goal.text(), measured=measured, passed=passed))
    return results


def verdict(result: GoalResult) -> str:
    """``saturation < 0.1: passed (0.00125)`` or ``settling_time < 1: failed (never)``."""
    measured = "not measured" if result.measured is None else f"{result.measured:.4g}"
    return f"{result.goal}: {'passed' if result.passed else 'failed'} ({measured})"
