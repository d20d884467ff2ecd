"""Robust scoring of a controller: the cases it must handle, and what one run of a case is worth.

A *case* is a variation of a base request: a true plant — by default the 8 corners of ±20 % on
the cart mass M, the pole mass m and the pole length l, while the controller's model stays
at the nominal values — and an initial state (by default the request's), always with the
request's disturbance, duration and control period. A controller is judged by its worst case.

A run is *feasible* when it settles (max(|x − x_ref|, |θ|) stays below 1e-3 from some time
on), its peak |u| stays within the force limit (N) and its max |x| within the excursion
limit (m). Its *value* under an objective is then

* ``settling_time`` — the settling time, s;
* ``itae`` — ∫ t·max(|x − x_ref|, |θ|) dt over the run, from the samples (trapezoid rule at
  the output period), m·s² with radians counted as metres;
* ``control_energy`` — ∫u² dt, N²·s.

An infeasible run has no value but a *violation* > 0 that grows with how badly it fails
(earlier divergence, larger excess over a limit), so a search can still tell the less bad of
two infeasible candidates apart without ever choosing one.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from pydantic import Field

from cartpole_ftc.batch import Planned
from cartpole_ftc.results import metrics_of
from cartpole_ftc.schema import Metrics, SimulationRequest, Strict
from cartpole_ftc.simulator import Run, run

Objective = Literal["settling_time", "itae", "control_energy"]
UNSETTLED = 0.5  # violation of a bounded run that never settles
DIVERGED = 1.0  # violation of a diverged run, plus the share of the run it did not last


@dataclass(frozen=True)
class Limits:
    """What a feasible run may not exceed: peak |u| in N and max |x| in m."""

    peak_force: float = 300.0
    excursion: float = 10.0


class CaseResult(Strict):
    """One case run with one controller: what the case changed, how it ended, its score."""

    overrides: dict[str, Any] = Field(description="the case's changes to the base request")
    status: str
    reason: str | None
    metrics: Metrics
    value: float | None = Field(description="the objective's value; null when infeasible")
    violation: float = Field(description="0 when feasible; > 0 grows with the failure")


def corner_plants(plant: dict[str, float], mismatch: float) -> list[dict[str, float]]:
    """The 2³ corners of ±``mismatch`` (a fraction) on M, m and l around ``plant``; l varies
    fastest. One plant, unchanged, when the mismatch is 0."""
    if mismatch == 0:
        return [dict(plant)]
    factors = (1.0 - mismatch, 1.0 + mismatch)
    return [
        {
            **plant,
            "cart_mass": plant["cart_mass"] * fm,
            "pole_mass": plant["pole_mass"] * fp,
            "pole_length": plant["pole_length"] * fl,
        }
        for fm, fp, fl in itertools.product(factors, repeat=3)
    ]


def case_overrides(
    request: SimulationRequest,
    mismatch: float,
    initial_states: Sequence[dict[str, float]] | None = None,
) -> list[dict[str, Any]]:
    """Every case as overrides of ``request``: each corner plant × each initial state, the
    model pinned to the request's nominal model."""
    states = list(initial_states or [request.initial_state.model_dump()])
    plants = corner_plants(request.plant.model_dump(), mismatch)
    model = request.nominal.model_dump()
    return [
        {"plant": plant, "model": model, "initial_state": dict(state)}
        for plant, state in itertools.product(plants, states)
    ]


def score(outcome: Run, request: SimulationRequest, objective: Objective, limits: Limits):
    """(value or None, violation) of one finished run; see the module docstring."""
    violation = max(0.0, outcome.peak_force / limits.peak_force - 1.0) + max(
        0.0, outcome.max_cart_excursion / limits.excursion - 1.0
    )
    if outcome.status == "diverged":
        violation += DIVERGED + 1.0 - outcome.stop_time / request.duration
    elif outcome.status != "converged":
        violation += UNSETTLED
    if violation > 0:
        return None, violation
    return objective_value(outcome, request, objective), 0.0


def objective_value(outcome: Run, request: SimulationRequest, objective: Objective) -> float:
    """The objective of a feasible run (s, m·s² or N²·s)."""
    if objective == "settling_time":
        return float(outcome.settling_time)
    if objective == "control_energy":
        return outcome.control_energy
    return itae(outcome.samples, request.controller.x_ref)


def itae(samples: np.ndarray, x_ref: float) -> float:
    """∫ t·max(|x − x_ref|, |θ|) dt by the trapezoid rule over the samples (columns t, x, ẋ,
    θ, …)."""
    t = samples[:, 0]
    error = np.maximum(np.abs(samples[:, 1] - x_ref), np.abs(samples[:, 3]))
    return float(np.trapezoid(t * error, t))


def evaluate(
    chunk: Planned, objective: Objective, limits: Limits
) -> list[tuple[str, str | None, Metrics, float | None, float]]:
    """Run each planned (overrides, request); (status, reason, metrics, value, violation)
    per run. Module-level, so any executor can run a chunk of it."""
    scored = []
    for _, request in chunk:
        outcome = run(request)
        value, violation = score(outcome, request, objective, limits)
        scored.append((outcome.status, outcome.reason, metrics_of(outcome), value, violation))
    return scored
