"""Robustness Monte Carlo: how often the controller works when the plant or the disturbance
is uncertain.

A base request, a number of samples N, a seed, and a distribution for any numeric field
(uniform on [low, high] or normal with mean and std; *absolute*, the drawn value is the
field's value, or *relative*, the field's base value times 1 + the draw). All N × k draws
are made up front by numpy's PCG64 generator from the seed, field by field in the order
given, so the same spec gives the same runs and the same result wherever they execute. A
field of the plant drawn (``plant.*``) pins the controller's model to the base's nominal
plant unless a ``model.*`` field is drawn too (:mod:`~cartpole_ftc.analysis.pinning`).

The rig's fields are fields like any other, once the base has a rig: ``rig.track.half_length``,
``rig.sensors.angle_resolution``, ``rig.actuator.voltage_limit``, … An integer field —
``rig.sensors.seed`` for noise realisations, ``rig.delay`` — takes each draw rounded to the
nearest integer (so uniform on [0, 1e6] gives as many noise realisations as samples, bar a
rare repeat); a draw the field refuses (a negative seed or delay) is refused naming its
distribution. A run that trips the rig counts as ``tripped``, not as a success; a swing-up's as
``never_caught`` or ``lost`` when it was swinging at its end.

The result: the success rate (converged runs / N) with its 95 % Wilson score interval
p̂ ± … = (p̂ + z²/2N ± z·√(p̂(1−p̂)/N + z²/4N²)) / (1 + z²/N), z = 1.96; quantiles and a
histogram of the settling time (s, converged runs) and of the peak force (N, all runs);
and the worst case's full request, replayable as it is. The worst case is a diverged or
tripped run if there is one (the largest peak force among them), else a swing-up never caught
or lost (the same rule), else a run that never settled (the same rule), else the converged
run that took longest to settle.
"""

from __future__ import annotations

import math
import threading
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationError, model_validator

from cartpole_ftc import executors
from cartpole_ftc.analysis.pinning import NOTE_FIELD, PINNED_FIELD, Pinning, pin_model
from cartpole_ftc.batch import (
    MAX_BATCH_RUNS,
    BatchRequest,
    Overrides,
    Planned,
    PlannedWork,
    RunSummary,
)
from cartpole_ftc.merge import get_path, parse_path
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import STATUSES, Metrics, Strict, field_error
from cartpole_ftc.settings import Settings

Z_95 = 1.959963984540054  # two-sided 95 % quantile of the standard normal
QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
MAX_VARIED = 32
# Worst first: lost the run; a swing-up not balancing at its end; balancing, not settled.
RANK = {
    "diverged": 0,
    "tripped": 0,
    "never_caught": 1,
    "lost": 1,
    "completed": 2,
    "converged": 3,
}


class Distribution(Strict):
    """How one field is drawn."""

    dist: Literal["uniform", "normal"] = Field(description="uniform on [low, high], or normal")
    low: float | None = Field(None, description="uniform: lower end")
    high: float | None = Field(None, description="uniform: upper end")
    mean: float = Field(0.0, description="normal: mean")
    std: float | None = Field(None, ge=0, description="normal: standard deviation")
    relative: bool = Field(
        False, description="true: value = base × (1 + draw); false: value = draw"
    )

    @model_validator(mode="after")
    def _complete(self) -> Distribution:
        if self.dist == "uniform":
            if self.low is None or self.high is None:
                _refuse(
                    ("low" if self.low is None else "high",),
                    "missing",
                    "uniform needs low and high",
                )
            if self.high < self.low:  # type: ignore[operator]
                _refuse(("high",), "range_order", "high must not be below low")
            if not math.isfinite(self.high - self.low):  # type: ignore[operator]
                _refuse(
                    ("high",),
                    "range_too_wide",
                    f"high − low overflows ({self.low:g} to {self.high:g}): draws need a "
                    "range narrower than about 1.8e308",
                )
        elif self.std is None:
            _refuse(("std",), "missing", "normal needs std")
        return self

    def draw(self, rng: np.random.Generator, n: int, base: float) -> np.ndarray:
        """``n`` values of the field around its ``base`` value."""
        if self.dist == "uniform":
            values = rng.uniform(self.low, self.high, n)
        else:
            values = rng.normal(self.mean, self.std, n)
        return base * (1.0 + values) if self.relative else values


class MonteCarloSpec(Strict):
    """What to sample: a base request, N samples, a seed and the fields' distributions."""

    kind: Literal["montecarlo"] = Field("montecarlo", description="a Monte Carlo job")
    base: dict[str, Any] = Field(
        default_factory=dict, description="a simulation request (a preset name alone will do)"
    )
    samples: int = Field(1000, ge=1, le=MAX_BATCH_RUNS, description="number of runs N")
    seed: int = Field(0, ge=0, le=2**63 - 1, description="seed of the draws")
    vary: dict[str, Distribution] = Field(
        min_length=1,
        max_length=MAX_VARIED,
        description="field path → distribution, e.g. {'plant.cart_mass': {'dist': 'uniform', "
        "'low': -0.2, 'high': 0.2, 'relative': true}}",
    )
    bins: int = Field(20, ge=1, le=200, description="bars of each histogram")

    def draws(self, base: dict[str, Any]) -> list[Overrides]:
        """Each sample's field values, all drawn up front from the seed."""
        rng = np.random.default_rng(self.seed)
        columns = {}
        for path, dist in self.vary.items():
            current = get_path(base, path)
            values = dist.draw(rng, self.samples, float(current))
            kind = int if isinstance(current, int) else float
            columns[path] = [kind(round(v) if kind is int else v) for v in values]
        return [{path: values[i] for path, values in columns.items()} for i in range(self.samples)]

    def prepare(self, limits: Settings) -> MonteCarloWork:
        """Every sample drawn and validated, the cost checked (ValidationError naming the field)."""
        pinning = pin_model(self._checked_base(), self.vary)
        batch = BatchRequest(base=pinning.base, runs=self.draws(pinning.base))
        try:
            planned = batch.plan_within(limits)
        except ValidationError as error:
            raise self._relocated(error) from None
        return MonteCarloWork(planned=planned, batch=batch, spec=self, pinning=pinning)

    def _checked_base(self) -> dict[str, Any]:
        try:
            base = resolve(self.base).model_dump()
        except ValidationError as error:
            errors = [
                field_error(("base", *e["loc"]), e["type"], e["msg"], e.get("input"))
                for e in error.errors()
            ]
            raise ValidationError.from_exception_data("MonteCarloSpec", errors) from None
        for path in self.vary:
            try:
                current = get_path(base, path)
            except (ValueError, KeyError, IndexError, TypeError):
                current = None
            if isinstance(current, bool) or not isinstance(current, float | int):
                _refuse(
                    ("vary", path),
                    "not_a_number_field",
                    f"{path!r} is not a numeric field of the request (for example "
                    "plant.cart_mass, disturbance.amplitude, controller.beta[3], "
                    "rig.sensors.seed when the base has a rig with sensors)",
                )
        return base

    def _relocated(self, error: ValidationError) -> ValidationError:
        """Errors of drawn samples located at the distribution that drew the bad value."""
        errors = []
        for e in error.errors():
            loc = tuple(e["loc"])
            if len(loc) < 2:  # the batch as a whole (its cost), not one sample: the samples
                errors.append(field_error(("samples",), e["type"], e["msg"], e.get("input")))
                continue
            field = ".".join(str(part) for part in loc[2:])
            path = next((p for p in self.vary if _same_path(p, loc[2:])), None)
            where = ("vary", path) if path else ("samples",)
            message = f"sample {loc[1]} draws {field} = {e.get('input')}: {e['msg']}"
            errors.append(field_error(where, e["type"], message, e.get("input")))
        return ValidationError.from_exception_data("MonteCarloSpec", errors)


class Summary(Strict):
    """Quantiles (5, 25, 50, 75, 95 %) and extremes of one quantity, and its histogram."""

    count: int = Field(description="how many runs the numbers summarise")
    quantiles: dict[str, float] = Field(description="'p5', 'p25', 'p50', 'p75', 'p95'")
    min: float | None
    max: float | None
    edges: list[float] = Field(description="histogram bin edges (bins + 1)")
    counts: list[int] = Field(description="runs per bin")


class WorstCase(Strict):
    """The sample that did worst, with the full request that replays it."""

    index: int = Field(description="sample number, from 0")
    values: Overrides = Field(description="the drawn field values")
    status: str
    reason: str | None
    metrics: Metrics
    request: dict[str, Any] = Field(description="the full request of this run")


class MonteCarloResult(Strict):
    """Success rate with its Wilson interval, summaries of settling time and peak force, and
    the worst case."""

    kind: Literal["montecarlo"] = "montecarlo"
    samples: int
    seed: int
    model_pinned: bool = Field(False, description=PINNED_FIELD)
    model_note: str | None = Field(None, description=NOTE_FIELD)
    counts: dict[str, int] = Field(description="runs per status")
    success_rate: float = Field(description="converged runs / samples")
    success_interval: list[float] = Field(description="95 % Wilson score interval [low, high]")
    settling_time: Summary = Field(description="of the converged runs, s")
    peak_force: Summary = Field(description="of all runs, N")
    worst_case: WorstCase
    values: list[Overrides] = Field(description="every sample's drawn values, in order")
    statuses: list[str] = Field(description="every sample's status, in order")


@dataclass
class MonteCarloWork(PlannedWork):
    """A drawn and validated Monte Carlo, ready to run."""

    spec: MonteCarloSpec
    pinning: Pinning

    def result(self, runs: list[RunSummary]) -> MonteCarloResult:
        """The statistics of the samples' runs."""
        return summarise(self.spec, self.planned, runs, self.pinning)


def summarise(
    spec: MonteCarloSpec, planned: Planned, runs: list[RunSummary], pinning: Pinning
) -> MonteCarloResult:
    """The statistics of finished runs."""
    counts = Counter(run.status for run in runs)
    successes = counts.get("converged", 0)
    settling = [r.metrics.settling_time for r in runs if r.metrics.settling_time is not None]
    worst = min(range(len(runs)), key=lambda i: (badness(runs[i]), i))
    return MonteCarloResult.model_construct(
        kind="montecarlo",
        samples=len(runs),
        seed=spec.seed,
        model_pinned=pinning.pinned,
        model_note=pinning.note,
        counts={s: counts.get(s, 0) for s in STATUSES},
        success_rate=successes / len(runs),
        success_interval=list(wilson_interval(successes, len(runs))),
        settling_time=summary_of(settling, spec.bins),
        peak_force=summary_of([r.metrics.peak_force for r in runs], spec.bins),
        worst_case=WorstCase.model_construct(
            index=worst,
            values=runs[worst].overrides,
            status=runs[worst].status,
            reason=runs[worst].reason,
            metrics=runs[worst].metrics,
            request=planned[worst][1].model_dump(),
        ),
        values=[run.overrides for run in runs],
        statuses=[run.status for run in runs],
    )


def wilson_interval(successes: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (95 % for the default z)."""
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    # At p̂ = 0 or 1 the bound is exactly 0 or 1; say so rather than leave a rounding error.
    low = 0.0 if successes == 0 else centre - half
    high = 1.0 if successes == n else centre + half
    return low, high


def summary_of(values: list[float], bins: int) -> Summary:
    """Quantiles, extremes and a histogram of ``values`` (all None/empty when there are none)."""
    if not values:
        return Summary(count=0, quantiles={}, min=None, max=None, edges=[], counts=[])
    data = np.asarray(values)
    counts, edges = np.histogram(data, bins=bins)
    quantiles = np.quantile(data, QUANTILES)
    return Summary.model_construct(
        count=len(values),
        quantiles={
            f"p{round(q * 100)}": float(v) for q, v in zip(QUANTILES, quantiles, strict=True)
        },
        min=float(data.min()),
        max=float(data.max()),
        edges=edges.tolist(),
        counts=counts.tolist(),
    )


def run_montecarlo(
    spec: MonteCarloSpec,
    executor: executors.Executor,
    limits: Settings,
    on_runs: Callable[[int], None] | None = None,
    cancel: threading.Event | None = None,
) -> MonteCarloResult:
    """Draw, validate and run a Monte Carlo (the Python entry point)."""
    return spec.prepare(limits).execute(executor, on_runs, cancel)


def badness(run: RunSummary) -> tuple[int, float]:
    """A run's sort key, worst first: diverged or tripped (the largest peak force first), then
    a swing-up never caught or lost (the same), then never settled (the same), then converged
    (the slowest first)."""
    if run.status == "converged":
        return RANK["converged"], -(run.metrics.settling_time or 0.0)
    return RANK[run.status], -run.metrics.peak_force


def _same_path(path: str, loc: tuple[Any, ...]) -> bool:
    try:
        return tuple(parse_path(path)) == tuple(loc)
    except ValueError:
        return False


def _refuse(loc: tuple[str | int, ...], kind: str, message: str) -> None:
    raise ValidationError.from_exception_data(
        "MonteCarloSpec", [field_error(loc, kind, message, None)]
    )
