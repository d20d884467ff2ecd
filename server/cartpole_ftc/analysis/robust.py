"""Robust scoring of a controller: the cases it must handle, and what one run of a case is worth.

A *case* is a variation of a base request: a true plant — by default the 8 corners of ±20 % on
the cart mass M, the pole mass m and the pole length l, while the controller's model stays
at the nominal values — and an initial state (by default the request's), always with the
request's disturbance, duration and control period. A controller is judged by its worst case.

A run is *feasible* when it settles (max(|x − x_ref|, |θ|) stays below the request's
settling tolerance, 1e-3 by default, from some time on), does not trip the rig (its track's
end or its watchdog), keeps its actuator at the limit in no more than a share of the control
periods (``saturation``, default 0.2), and its peak |u| stays within the force limit (N) and
its max |x| within the excursion limit (m). On a rig these two default to the rig's own
(:func:`limits_for`): the actuator's force at its limit and the track's half-length; without
one, to 300 N and 10 m. Its *value* under an objective is then

* ``settling_time`` — the settling time, s;
* ``itae`` — ∫ t·max(|x − x_ref|, |θ|) dt over the run, from the samples (trapezoid rule at
  the output period), m·s² with radians counted as metres;
* ``control_energy`` — ∫u² dt, N²·s.

An infeasible run has no value but a *shortfall*: why it failed (``diverged``; ``tripped``;
a swing-up's ``never_caught``, the swing never bringing the pole to the catch, or ``lost``,
caught and lost back to the swing for good; ``force_limit`` or ``excursion_limit``, the first
limit it broke; ``saturation``, at the actuator's limit too often; ``unsettled``, bounded and
within the limits but never settled), how long it *held* — the time before it diverged,
tripped, lost the pole for the last time or first broke a limit (from the samples, to the
output period; none for a pole never caught), the whole duration if it did none of these
(saturation is a share of the whole run, not an instant) — and how *far* it went past the
limits: (peak |u| /
limit − 1)⁺ + (max |x| / limit − 1)⁺ + (saturation / share − 1)⁺, plus the whole decades its
error ended short of the tolerance (:func:`decades_short`). Its *violation* is

    1 + LASTING · (1 − held / duration) + (1 − LASTING) · far / (1 + far),

in [1, 2): 1 for failing at all, plus a fraction that grows with how soon it failed and then
with how far. LASTING = 0.999 makes that order all but strict: how far only tells apart runs
that held about equally long (the same to a thousandth of the run), as runs that never
settle, or that break the force limit at once. A feasible run's violation is 0. So a search
can tell the less bad of two infeasible candidates apart, and follow the slope, without
ever choosing one.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from pydantic import Field

from cartpole_ftc.batch import Planned
from cartpole_ftc.results import metrics_of
from cartpole_ftc.schema import TRAJECTORY_COLUMNS, Metrics, SimulationRequest, Strict
from cartpole_ftc.simulator import Run
from cartpole_ftc.systems import cartpole
from cartpole_ftc.systems.registry import run, system_of

Objective = Literal["settling_time", "itae", "control_energy"]
Failure = Literal[
    "diverged",
    "tripped",
    "never_caught",
    "lost",
    "force_limit",
    "excursion_limit",
    "saturation",
    "unsettled",
]
# Of failures at the same instant, the one named: the run's own end before a limit it broke
# there (a trip at the track's end is also past an excursion limit set to the track).
FAILURE_RANK = {
    "diverged": 0,
    "tripped": 1,
    "never_caught": 2,
    "lost": 3,
    "force_limit": 4,
    "excursion_limit": 5,
}
IDEAL_LIMITS = (300.0, 10.0)  # N, m: the limits of a bench with no actuator or track
LASTING = 0.999  # of a violation's fraction: how soon it failed; the rest is how far
MAX_VIOLATION = 2.0 - 1e-6  # below 2 however far a run went, even added to 1e9 (candidates)
U_MIN, U_MAX = (TRAJECTORY_COLUMNS.index(c) for c in ("u_min", "u_max"))


# (status, reason, metrics, value, violation, failure, held_for) of one run: CaseResult's fields
Scored = tuple[str, str | None, Metrics, float | None, float, Failure | None, float | None]


@dataclass(frozen=True)
class Limits:
    """What a feasible run may not exceed: peak |u| in N, max |x| in m, and the share of its
    control periods at the actuator's limit (a fraction in [0, 1])."""

    peak_force: float = IDEAL_LIMITS[0]
    excursion: float = IDEAL_LIMITS[1]
    saturation: float = 0.2


def limits_for(
    request: SimulationRequest,
    peak_force: float | None = None,
    excursion: float | None = None,
    saturation: float = 0.2,
) -> Limits:
    """The limits a run of ``request`` is judged by: those given, else its rig's (the
    actuator's force at its limit, N; the track's half-length, m), else 300 N and 10 m. An
    inertia wheel's are its rig's torque limit (N·m) and wheel-speed limit (rad/s), else
    300 N·m and none."""
    if request.system == "inertia_wheel":
        return _wheel_limits(request, peak_force, excursion, saturation)
    rig = request.rig
    actuator = None if rig is None else rig.actuator
    track = None if rig is None else rig.track
    if peak_force is None:
        peak_force = IDEAL_LIMITS[0] if actuator is None else actuator.force_limit
    if excursion is None:
        excursion = IDEAL_LIMITS[1] if track is None else track.half_length
    return Limits(peak_force, excursion, saturation)


def _wheel_limits(
    request: SimulationRequest, peak_torque: float | None, speed: float | None, saturation: float
) -> Limits:
    rig = request.rig
    if peak_torque is None:
        given = None if rig is None else rig.torque_limit
        peak_torque = IDEAL_LIMITS[0] if given is None else given
    if speed is None:
        given = None if rig is None else rig.wheel_speed_limit
        speed = math.inf if given is None else given
    return Limits(peak_torque, speed, saturation)


class CaseResult(Strict):
    """One case run with one controller: what the case changed, how it ended, its score."""

    overrides: dict[str, Any] = Field(description="the case's changes to the base request")
    status: str
    reason: str | None
    metrics: Metrics
    value: float | None = Field(description="the objective's value; null when infeasible")
    violation: float = Field(
        description="0 when feasible; in [1, 2) when not, growing with how soon and how far "
        "it failed (see held_for and failure)"
    )
    failure: Failure | None = Field(
        None,
        description="why it is infeasible: diverged, tripped (the rig's track end or "
        "watchdog), a swing-up's never_caught (the swing never brought the pole to the catch) "
        "or lost (caught, then lost for good), force_limit or excursion_limit (the first limit "
        "it broke), saturation (at the actuator's limit in more than the allowed share of the "
        "periods) or unsettled (never settled); null when feasible",
    )
    held_for: float | None = Field(
        None,
        description="s it held before it diverged, tripped, lost the pole for the last time "
        "or first broke a limit (0 for a pole never caught; the whole duration if it did none "
        "of these); null when feasible",
    )


@dataclass(frozen=True)
class Shortfall:
    """How a run fell short of feasible: why, for how long it held (s) and by how much."""

    failure: Failure
    held_for: float
    excess: float
    duration: float

    @property
    def violation(self) -> float:
        """In [1, 2): see the module docstring."""
        soon = 1.0 - min(self.held_for / self.duration, 1.0)
        far = self.excess / (1.0 + self.excess)
        return min(1.0 + LASTING * soon + (1.0 - LASTING) * far, MAX_VIOLATION)


def corner_plants(
    plant: dict[str, float], mismatch: float, fields: Sequence[str] = cartpole.UNCERTAIN
) -> list[dict[str, float]]:
    """The 2³ corners of ±``mismatch`` (a fraction) on the ``fields`` (M, m and l of the
    cart–pole) around ``plant``; the last varies fastest. One plant, unchanged, when the
    mismatch is 0."""
    if mismatch == 0:
        return [dict(plant)]
    factors = (1.0 - mismatch, 1.0 + mismatch)
    return [
        {**plant, **{name: plant[name] * f for name, f in zip(fields, corner, strict=True)}}
        for corner in itertools.product(factors, repeat=len(fields))
    ]


def case_overrides(
    request: SimulationRequest,
    mismatch: float,
    initial_states: Sequence[dict[str, float]] | None = None,
) -> list[dict[str, Any]]:
    """Every case as overrides of ``request``: each corner plant × each initial state, the
    model pinned to the request's nominal model."""
    states = list(initial_states or [request.initial_state.model_dump()])
    plants = corner_plants(request.plant.model_dump(), mismatch, system_of(request).UNCERTAIN)
    model = request.nominal.model_dump()
    return [
        {"plant": plant, "model": model, "initial_state": dict(state)}
        for plant, state in itertools.product(plants, states)
    ]


def score(outcome: Run, request: SimulationRequest, objective: Objective, limits: Limits):
    """(value or None, violation) of one finished run; see the module docstring."""
    value, short = judge(outcome, request, objective, limits)
    return value, 0.0 if short is None else short.violation


def judge(
    outcome: Run, request: SimulationRequest, objective: Objective, limits: Limits
) -> tuple[float | None, Shortfall | None]:
    """(value, None) of a feasible run, (None, its shortfall) of an infeasible one."""
    short = shortfall(outcome, request, limits)
    if short is not None:
        return None, short
    return objective_value(outcome, request, objective), None


def shortfall(outcome: Run, request: SimulationRequest, limits: Limits) -> Shortfall | None:
    """How the run fell short of feasible; None when it did not."""
    excess = (
        max(0.0, outcome.peak_force / limits.peak_force - 1.0)
        + max(0.0, outcome.max_cart_excursion / limits.excursion - 1.0)
        + _oversaturation(outcome.saturation, limits.saturation)
    )
    failures = _breaches(outcome, limits)
    if outcome.status in ("diverged", "tripped"):
        failures.append((outcome.stop_time, outcome.status))
    if outcome.status == "never_caught":  # it never held the pole at all
        failures.append((0.0, "never_caught"))
    if outcome.status == "lost":
        failures.append((outcome.loss_time or request.duration, "lost"))
    if outcome.saturation > limits.saturation:
        failures.append((request.duration, "saturation"))
    if not failures and outcome.status == "converged":
        return None
    held, failure = min(  # the first wrong, the run's own end first at the same instant
        failures,
        key=lambda f: (f[0], FAILURE_RANK.get(f[1], len(FAILURE_RANK))),
        default=(request.duration, "unsettled"),
    )
    return Shortfall(failure, held, excess + decades_short(outcome), request.duration)


def _oversaturation(share: float, allowed: float) -> float:
    """(share / allowed − 1)⁺, or the share itself when none is allowed."""
    if share <= allowed:
        return 0.0
    return share / allowed - 1.0 if allowed > 0 else share


def _breaches(outcome: Run, limits: Limits) -> list[tuple[float, Failure]]:
    """(first sample time over the limit, which limit) of each limit the run broke."""
    samples, found = outcome.samples, []
    if outcome.peak_force > limits.peak_force:
        force = np.maximum(np.abs(samples[:, U_MIN]), np.abs(samples[:, U_MAX]))
        found.append((_first_time(samples, force > limits.peak_force), "force_limit"))
    if outcome.max_cart_excursion > limits.excursion:
        column = outcome.columns.index(outcome.excursion_column)
        over = np.abs(samples[:, column]) > limits.excursion
        found.append((_first_time(samples, over), "excursion_limit"))
    return found


def _first_time(samples: np.ndarray, over: np.ndarray) -> float:
    """The time of the first sample where ``over`` holds (the last sample's if none does: the
    metrics saw the breach between samples)."""
    index = int(np.argmax(over)) if over.any() else len(over) - 1
    return float(samples[index, 0])


def decades_short(outcome: Run) -> int:
    """Whole decades between the tolerance and the smallest decade level (1e-1, 1e-2, …) the
    error ended below for good (``error_decades``); one more than the levels above the
    tolerance when it did not end below any, as a run that diverged. 0 for a run that
    settled: it ended below the tolerance, on the decades' grid or not."""
    if outcome.settling_time is not None:
        return 0
    above = [level for level, _ in outcome.error_decades if level > outcome.settling_tolerance]
    held = [level for level, time in outcome.error_decades if time is not None]
    low = min(held, default=math.inf)
    if low <= outcome.settling_tolerance:
        return 0
    return len(above) + 1 if low == math.inf else sum(level <= low for level in above)


def objective_value(outcome: Run, request: SimulationRequest, objective: Objective) -> float:
    """The objective of a feasible run (s, m·s² or N²·s)."""
    if objective == "settling_time":
        return float(outcome.settling_time)
    if objective == "control_energy":
        return outcome.control_energy
    return itae(outcome, request.controller.x_ref)


def itae(outcome: Run, x_ref: float) -> float:
    """∫ t·e dt by the trapezoid rule over the samples, e the run's error (max(|x − x_ref|,
    |θ|) for the cart–pole, :meth:`~cartpole_ftc.simulator.Run.errors`)."""
    t = outcome.samples[:, 0]
    return float(np.trapezoid(t * outcome.errors(x_ref), t))


def evaluate(chunk: Planned, objective: Objective, limits: Limits) -> list[Scored]:
    """Run each planned (overrides, request); (status, reason, metrics, value, violation,
    failure, held_for) per run. Module-level, so any executor can run a chunk of it."""
    scored = []
    for _, request in chunk:
        outcome = run(request)
        value, short = judge(outcome, request, objective, limits)
        judged = (
            (0.0, None, None) if short is None else (short.violation, short.failure, short.held_for)
        )
        scored.append((outcome.status, outcome.reason, metrics_of(outcome), value, *judged))
    return scored
