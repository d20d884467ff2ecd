"""A 1-D study: one field of a request swept, each point's metrics as curves (a job of kind
``sweep``).

A base request and an axis: a numeric field path swept from ``from`` to ``to`` in ``steps``
points, evenly (``linear``) or by equal factors (``log``, both ends > 0). Optional *series*
sweep named variants of the base along the same axis (e.g. the finite-time law and the LQR),
and an optional *theory* is a reference curve, one value per point, drawn beside them.

Two axes are more than a field. ``control_period`` keeps each point's ``output_period`` a
whole multiple of it (the nearest, at least one period). The pseudo-path ``mismatch``
sweeps the size of the plant's uncertainty: each point runs the 8 corners of ±value (a
fraction, above 0 and at most 0.9) on M, m and l with the controller's model nominal, as the
tuner's cases (:func:`~cartpole_ftc.analysis.robust.case_overrides`), and reports the worst corner
(:func:`~cartpole_ftc.analysis.montecarlo.badness`). An axis on ``plant.*`` pins the
controller's model to the base's nominal plant (:mod:`~cartpole_ftc.analysis.pinning`).

Each point is ``{"value", "series", "status", "metrics"}``, with the measured ratio of
consecutive decade times (:mod:`~cartpole_ftc.analysis.decades`) and, for ``mismatch``, how
many corners it is the worst of. All runs form one batch, so a sweep is validated, costed
(the summed-steps limit of a batch) and chunked exactly like one.
"""

from __future__ import annotations

import csv
import io
from collections import Counter
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, ValidationError, model_validator

from cartpole_ftc.analysis.decades import measured_ratio
from cartpole_ftc.analysis.map import MapAxis, check_axis, resolved_base
from cartpole_ftc.analysis.montecarlo import badness
from cartpole_ftc.analysis.pinning import NOTE_FIELD, PINNED_FIELD, pin_model
from cartpole_ftc.analysis.robust import case_overrides
from cartpole_ftc.batch import (
    MAX_BATCH_RUNS,
    BatchRequest,
    BoundedOverrides,
    Overrides,
    PlannedWork,
    RunSummary,
    apply_overrides,
)
from cartpole_ftc.bounds import at_most
from cartpole_ftc.merge import get_path
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import STATUSES, Metrics, Status, Strict, field_error
from cartpole_ftc.settings import Settings

MAX_SWEEP_STEPS = 200
MAX_SERIES = 4
MISMATCH = "mismatch"  # the pseudo-path of the plant's uncertainty size
MAX_MISMATCH = 0.9
BASE_SERIES = "base"  # the one series' name when none are given
TITLE = "SweepSpec"


class SweepAxis(MapAxis):
    """The swept field: ``steps`` values from ``from`` to ``to``, linear or logarithmic."""

    steps: int = Field(11, ge=2, le=MAX_SWEEP_STEPS, description="points along the axis")
    scale: Literal["linear", "log"] = Field(
        "linear", description="linear: equal steps; log: equal factors (both ends > 0)"
    )

    @model_validator(mode="after")
    def _positive_for_log(self) -> SweepAxis:
        if self.scale == "log":
            for end, value in (("from", self.start), ("to", self.stop)):
                if value <= 0:
                    _refuse((end,), "not_positive", f"a log axis needs {end} > 0, not {value:g}")
        return self

    def values(self) -> list[float]:
        """The points, both ends included."""
        if self.scale == "log":
            return np.geomspace(self.start, self.stop, self.steps).tolist()
        return super().values()


class Theory(Strict):
    """A reference curve: what a theory predicts at each point of the axis."""

    label: str = Field(max_length=200, description="what the curve is, e.g. its formula")
    metric: str = Field(max_length=64, description="the point quantity it predicts")
    values: list[float | None] = Field(
        max_length=MAX_SWEEP_STEPS, description="one per point of the axis; null: no prediction"
    )


class SweepSpec(Strict):
    """What to sweep: a base request, one axis, optional series and a theory."""

    kind: Literal["sweep"] = Field("sweep", description="a 1-D study: one field swept")
    base: BoundedOverrides = Field(
        default_factory=dict, description="a simulation request (a preset name alone will do)"
    )
    axis: SweepAxis = Field(description="the swept field, or 'mismatch' (±fraction on M, m, l)")
    series: Annotated[
        dict[Annotated[str, Field(min_length=1, max_length=40)], BoundedOverrides] | None,
        at_most(MAX_SERIES, "too_many_series", "series"),
    ] = Field(
        None,
        description="name → overrides of the base, each swept along the axis, e.g. "
        "{'finite time': {}, 'LQR': {'controller': {'kind': 'lqr'}}}; null: the base alone",
    )
    stop_when_settled: bool = Field(
        False,
        strict=True,
        description="end each run once settled for good (cheaper; chatter and steady_rms, "
        "measured over the last quarter, are then lost)",
    )
    study: str | None = Field(None, max_length=64, description="the named study it is, if any")
    theory: Theory | None = Field(None, description="a reference curve beside the points")

    @model_validator(mode="after")
    def _bounded(self) -> SweepSpec:
        if self.theory is not None and len(self.theory.values) != self.axis.steps:
            _refuse(
                ("theory", "values"),
                "wrong_length",
                f"{len(self.theory.values)} values for an axis of {self.axis.steps} points",
            )
        if self.axis.path == MISMATCH:
            for end, value in (("from", self.axis.start), ("to", self.axis.stop)):
                if not 0 < value <= MAX_MISMATCH:
                    _refuse(
                        ("axis", end),
                        "out_of_range",
                        f"a mismatch is a fraction above 0 and at most {MAX_MISMATCH:g}, "
                        f"not {value:g}",
                    )
        runs = self.axis.steps * len(self.series or {BASE_SERIES: {}}) * self.cases
        if runs > MAX_BATCH_RUNS:
            _refuse(
                ("axis", "steps"),
                "too_many_runs",
                f"{runs} runs; a sweep holds at most {MAX_BATCH_RUNS} "
                "(CARTPOLE_FTC_MAX_BATCH_RUNS)",
            )
        return self

    @property
    def cases(self) -> int:
        """Runs per point of one series: the 8 corners of a mismatch, else 1."""
        return 8 if self.axis.path == MISMATCH else 1

    def prepare(self, limits: Settings) -> SweepWork:
        """Every run validated and the sweep's cost checked (ValidationError naming the field);
        the controller's model pinned when the axis is the plant's."""
        base = resolved_base(self.base, TITLE)
        whole = self._checked_axis(base)
        series = self.series or {BASE_SERIES: {}}
        runs, notes = [], set()
        for name, overrides in series.items():
            start = _series_start(base, name, overrides)
            pinning = pin_model(start, [_varied(self.axis.path)])
            notes.add((pinning.pinned, pinning.note))
            runs += self._runs(start, pinning.base, overrides, whole)
        batch = BatchRequest(base=base, runs=runs, stop_when_settled=self.stop_when_settled)
        try:
            planned = batch.plan_within(limits)
        except ValidationError as error:
            raise self._relocated(error) from None
        pinned, note = sorted(notes)[-1]  # pinned if any series is
        shown = pin_model(base, [_varied(self.axis.path)]).base  # the base as the runs see it
        return SweepWork(planned, batch, spec=self, base=shown, pinned=pinned, note=note)

    def _checked_axis(self, base: dict[str, Any]) -> bool:
        """Refuse an axis that is not a number of the request; True if it is an integer one
        (as controller.ell), whose points must then be whole numbers."""
        if self.axis.path == MISMATCH:
            return False
        try:
            current = get_path(base, self.axis.path)
        except (ValueError, KeyError, IndexError, TypeError):
            current = None
        if not isinstance(current, int) or isinstance(current, bool):
            # a control period's ends are valid only with their own output period (_point)
            ends = self.axis.path != "control_period"
            check_axis(base, self.axis, ("axis",), TITLE, ends=ends)
            return False
        if any(abs(value - round(value)) > 1e-9 for value in self.axis.values()):
            _refuse(
                ("axis", "steps"),
                "not_whole",
                f"{self.axis.path} is an integer: from, to and steps must give whole numbers "
                "(e.g. 1 to 5 in 5 steps)",
            )
        return True

    def _runs(
        self, start: dict[str, Any], pinned: dict[str, Any], overrides: Overrides, whole: bool
    ) -> list[Overrides]:
        """Each run of one series, as overrides of the base: per point, the point's value (or
        its corners) over the series' own overrides, with the pinned model when pinned."""
        model = {"model": pinned["model"]} if pinned is not start else {}
        runs = []
        for value in self.axis.values():
            if self.axis.path == MISMATCH:
                cases = case_overrides(resolve(pinned), value)
                runs += [{**overrides, **case} for case in cases]
            else:
                point = round(value) if whole else value
                runs.append({**overrides, **model, **self._point(start, point)})
        return runs

    def _point(self, start: dict[str, Any], value: float | int) -> Overrides:
        """The overrides that set the axis to ``value``."""
        if self.axis.path != "control_period" or value <= 0:  # validation refuses a period ≤ 0
            return {self.axis.path: value}
        periods = max(1, round(start["output_period"] / value))
        return {"control_period": value, "output_period": periods * value}

    def _relocated(self, error: ValidationError) -> ValidationError:
        """A run's errors located at the axis, saying which point and series failed."""
        errors = []
        per_series = self.axis.steps * self.cases
        names = list(self.series or {BASE_SERIES: {}})
        values = self.axis.values()
        for e in error.errors():
            loc = tuple(e["loc"])
            if loc[:1] != ("runs",) or len(loc) < 2:  # the cost of all the runs together
                errors.append(field_error(("axis",), e["type"], e["msg"], e.get("input")))
                continue
            index = int(loc[1])
            name, point = names[index // per_series], values[(index % per_series) // self.cases]
            field = ".".join(str(part) for part in loc[2:])
            where = ("axis",) if len(names) == 1 else ("series", name)
            message = f"at {self.axis.path} = {point:g} ({name}): {field}: {e['msg']}"
            errors.append(field_error(where, e["type"], message, e.get("input")))
        return ValidationError.from_exception_data(TITLE, errors)


class SweepPoint(Strict):
    """One point of one series: the axis value and how its run (or its worst corner) ended."""

    value: float = Field(description="the axis value, in the field's unit")
    series: str = Field(description="the series' name ('base' when none were given)")
    status: Status
    reason: str | None = Field(None, description="why it diverged or tripped, in words")
    metrics: Metrics
    decade_ratio: float | None = Field(
        None,
        description="the measured ratio of consecutive decade times of the error (1e-2 to "
        "1e-7; < 1: shrinking, finite time; 1: exponential); null with fewer than two decades",
    )
    cases: int = Field(1, description="runs it is the worst of (8 corners for a mismatch)")


class SweepResult(Strict):
    """The sweep: its axis, the resolved base, the series and one point per value and series
    (series by series, the axis in order within each)."""

    kind: Literal["sweep"] = "sweep"
    study: str | None = None
    base: dict[str, Any] = Field(
        description="the fully resolved base request, its model pinned when the runs' is"
    )
    axis: SweepAxis
    series: list[str] = Field(description="the series' names, in order")
    series_overrides: dict[str, Overrides] = Field(description="each series' overrides")
    model_pinned: bool = Field(False, description=PINNED_FIELD)
    model_note: str | None = Field(None, description=NOTE_FIELD)
    theory: Theory | None = None
    counts: dict[str, int] = Field(description="points per status")
    points: list[SweepPoint]

    def to_csv(self) -> str:
        """One row per point: value, series, status and the main metrics (s, N, m, rad)."""
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow([self.axis.path, *CSV_COLUMNS])
        for point in self.points:
            writer.writerow([repr(point.value), *(_text(v) for v in _row(point))])
        return out.getvalue()


CSV_COLUMNS = (
    "series",
    "status",
    "settling_time",
    "peak_force",
    "max_cart_excursion",
    "final_g_hat",
    "chatter",
    "steady_rms_x",
    "steady_rms_theta",
    "decade_ratio",
)


def _row(point: SweepPoint) -> list[Any]:
    m = point.metrics
    rms = m.steady_rms
    return [
        point.series,
        point.status,
        m.settling_time,
        m.peak_force,
        m.max_cart_excursion,
        m.final_g_hat,
        m.chatter,
        None if rms is None else rms.x,
        None if rms is None else rms.theta,
        point.decade_ratio,
    ]


def _text(value: Any) -> str:
    if value is None:
        return ""
    return repr(value) if isinstance(value, float) else str(value)


@dataclass
class SweepWork(PlannedWork):
    """A validated sweep, ready to run."""

    spec: SweepSpec
    base: dict[str, Any]
    pinned: bool
    note: str

    def result(self, runs: list[RunSummary]) -> SweepResult:
        """The points: each value's run, or the worst of its corners."""
        spec, cases = self.spec, self.spec.cases
        series = spec.series or {BASE_SERIES: {}}
        values = spec.axis.values()
        points = []
        for k, name in enumerate(series):
            for i, value in enumerate(values):
                first = (k * len(values) + i) * cases
                group = runs[first : first + cases]
                worst = min(group, key=badness)
                points.append(
                    SweepPoint.model_construct(
                        value=value,
                        series=name,
                        status=worst.status,
                        reason=worst.reason,
                        metrics=worst.metrics,
                        decade_ratio=measured_ratio(worst.metrics),
                        cases=cases,
                    )
                )
        counts = Counter(point.status for point in points)
        return SweepResult.model_construct(
            kind="sweep",
            study=spec.study,
            base=self.base,
            axis=spec.axis,
            series=list(series),
            series_overrides=dict(series),
            model_pinned=self.pinned,
            model_note=self.note,
            theory=spec.theory,
            counts={s: counts.get(s, 0) for s in STATUSES},
            points=points,
        )


def _varied(path: str) -> str:
    """The request field an axis varies: the plant, for a mismatch."""
    return "plant" if path == MISMATCH else path


def _series_start(base: dict[str, Any], name: str, overrides: Overrides) -> dict[str, Any]:
    """A series' resolved request: the base with its overrides (errors located at it)."""
    try:
        return resolve(apply_overrides(base, overrides)).model_dump()
    except ValidationError as error:
        errors = [
            field_error(("series", name, *e["loc"]), e["type"], e["msg"], e.get("input"))
            for e in error.errors()
        ]
        raise ValidationError.from_exception_data(TITLE, errors) from None


def _refuse(loc: tuple[str | int, ...], kind: str, message: str) -> None:
    raise ValidationError.from_exception_data(TITLE, [field_error(loc, kind, message, None)])


def point_value(point: SweepPoint, quantity: str) -> float | None:
    """A point's quantity by name: ``decade_ratio``, or ``metrics.<field>`` with a part of
    it after a dot (``metrics.steady_rms.theta``); None where the run gives none. KeyError
    for a name that is no such quantity."""
    value: Any = point
    for part in quantity.split("."):
        if value is None:
            return None
        if not isinstance(value, Strict) or part not in type(value).model_fields:
            raise KeyError(f"{quantity!r} is not a quantity of a sweep's point")
        value = getattr(value, part)
    if value is not None and not isinstance(value, int | float):
        raise KeyError(f"{quantity!r} is not a number")
    return None if value is None else float(value)
