"""Region-of-attraction map: where in a plane of two request fields the controller works.

A base request and two axes, each a numeric field path with a range and a number of steps
(by default the initial cart position x ∈ [−3, 3] m against the initial pole angle
θ ∈ [−1.4, 1.4] rad). Every grid point is one run; its cell records the run's status
(converged, completed without settling, diverged), its settling time (s) and its peak force
(N). An axis on the plant (``plant.*``) pins the controller's model to the base's nominal
plant (:mod:`~cartpole_ftc.analysis.pinning`). The grid is a batch
(:mod:`cartpole_ftc.batch`) with a two-path grid, so it is planned, validated, costed and
chunked exactly like one; the first axis varies slowest.
"""

from __future__ import annotations

import csv
import io
import threading
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from pydantic import ConfigDict, Field, ValidationError, model_validator

from cartpole_ftc import executors
from cartpole_ftc.analysis.pinning import NOTE_FIELD, PINNED_FIELD, Pinning, pin_model
from cartpole_ftc.batch import (
    MAX_BATCH_RUNS,
    BatchRequest,
    PlannedWork,
    RunSummary,
    apply_overrides,
)
from cartpole_ftc.merge import get_path
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import STATUSES, Status, Strict, field_error
from cartpole_ftc.settings import Settings

MAX_AXIS_STEPS = 500


class MapAxis(Strict):
    """One axis of the map: a numeric request field swept from ``from`` to ``to``."""

    model_config = ConfigDict(populate_by_name=True)

    path: str = Field(description="field path of the request, e.g. initial_state.theta")
    start: float = Field(alias="from", description="first value, in the field's unit")
    stop: float = Field(alias="to", description="last value, in the field's unit")
    steps: int = Field(41, ge=2, le=MAX_AXIS_STEPS, description="grid points along the axis")

    def values(self) -> list[float]:
        """The grid points, evenly spaced, both ends included."""
        return np.linspace(self.start, self.stop, self.steps).tolist()


def _default_axes() -> list[MapAxis]:
    return [
        MapAxis(path="initial_state.x", start=-3.0, stop=3.0),
        MapAxis(path="initial_state.theta", start=-1.4, stop=1.4),
    ]


class MapSpec(Strict):
    """What to map: a base request, two axes, and what the cells are coloured by."""

    kind: Literal["map"] = Field("map", description="a region-of-attraction map job")
    base: dict[str, Any] = Field(
        default_factory=dict, description="a simulation request (a preset name alone will do)"
    )
    axes: list[MapAxis] = Field(
        default_factory=_default_axes,
        min_length=2,
        max_length=2,
        description="the two fields swept; the first varies slowest",
    )
    stop_when_settled: bool = Field(
        True,
        strict=True,
        description="end each cell's run once it has settled for good (see the batch's "
        "field of that name): the cells are the full runs', a settled cell costs a fraction "
        "of one; false runs every cell to its end",
    )
    color_by: Literal["settling_time", "peak_force", "status"] = Field(
        "settling_time",
        description="what a converged cell's colour shows; diverged and completed-without-"
        "settling cells always have colours of their own",
    )

    @model_validator(mode="after")
    def _bounded(self) -> MapSpec:
        if self.axes[0].path == self.axes[1].path:
            _refuse(("axes", 1, "path"), "same_path", "the two axes must be different fields")
        if self.cells > MAX_BATCH_RUNS:
            _refuse(
                ("axes",),
                "too_many_cells",
                f"{self.axes[0].steps} × {self.axes[1].steps} = {self.cells} cells; a map holds "
                f"at most {MAX_BATCH_RUNS} (CARTPOLE_FTC_MAX_BATCH_RUNS)",
            )
        return self

    @property
    def cells(self) -> int:
        """How many grid points (runs) the map has."""
        return self.axes[0].steps * self.axes[1].steps

    def batch(self, base: dict[str, Any] | None = None) -> BatchRequest:
        """The map as a batch over the two axes' grid, from ``base`` (default: the spec's)."""
        grid = {axis.path: axis.values() for axis in self.axes}
        return BatchRequest(
            base=self.base if base is None else base,
            grid=grid,
            stop_when_settled=self.stop_when_settled,
        )

    def prepare(self, limits: Settings) -> MapWork:
        """Every cell validated and the map's cost checked (ValidationError naming the field);
        the controller's model pinned when an axis is a field of the plant."""
        pinning = pin_model(_checked_axes(self), [axis.path for axis in self.axes])
        batch = self.batch(pinning.base)
        try:
            planned = batch.plan_within(limits)
        except ValidationError as error:  # located under grid: say cells instead
            raise _relocated(error, ("cells",), drop=1) from None
        return MapWork(planned=planned, batch=batch, spec=self, pinning=pinning)


class MapCell(Strict):
    """One grid point: the two fields' values and how the run from there ended."""

    values: list[float] = Field(description="the two axes' values at this cell")
    status: Status
    settling_time: float | None = Field(description="s; null when the run did not settle")
    peak_force: float = Field(description="max |u|, N")


class MapResult(Strict):
    """The map: its axes, the resolved base request and one cell per grid point (first axis
    slowest, so cell ``i`` is at ``(i // steps1, i % steps1)``)."""

    kind: Literal["map"] = "map"
    base: dict[str, Any] = Field(description="the fully resolved base request")
    axes: list[MapAxis]
    color_by: str
    stop_when_settled: bool = Field(description="whether a cell's run ended once settled")
    model_pinned: bool = Field(False, description=PINNED_FIELD)
    model_note: str | None = Field(None, description=NOTE_FIELD)
    counts: dict[str, int] = Field(description="cells per status")
    cells: list[MapCell]

    def cell_request(self, index: int) -> dict[str, Any]:
        """The full request of cell ``index``: the base with the two fields set."""
        cell = self.cells[index]
        overrides = {axis.path: value for axis, value in zip(self.axes, cell.values, strict=True)}
        return resolve(apply_overrides(self.base, overrides)).model_dump()

    def to_csv(self) -> str:
        """One row per cell: the two fields, status, settling_time (s), peak_force (N)."""
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(
            [*(axis.path for axis in self.axes), "status", "settling_time", "peak_force"]
        )
        for cell in self.cells:
            settling = "" if cell.settling_time is None else repr(cell.settling_time)
            writer.writerow([*map(repr, cell.values), cell.status, settling, repr(cell.peak_force)])
        return out.getvalue()


@dataclass
class MapWork(PlannedWork):
    """A validated map, ready to run."""

    spec: MapSpec
    pinning: Pinning

    def result(self, runs: list[RunSummary]) -> MapResult:
        """The cells, one per run."""
        paths = [axis.path for axis in self.spec.axes]
        cells = [
            MapCell.model_construct(
                values=[float(run.overrides[path]) for path in paths],
                status=run.status,
                settling_time=run.metrics.settling_time,
                peak_force=run.metrics.peak_force,
            )
            for run in runs
        ]
        counts = Counter(cell.status for cell in cells)
        return MapResult.model_construct(
            kind="map",
            base=self.pinning.base,
            axes=self.spec.axes,
            color_by=self.spec.color_by,
            stop_when_settled=self.spec.stop_when_settled,
            model_pinned=self.pinning.pinned,
            model_note=self.pinning.note,
            counts={s: counts.get(s, 0) for s in STATUSES},
            cells=cells,
        )


def run_map(
    spec: MapSpec,
    executor: executors.Executor,
    limits: Settings,
    on_runs: Callable[[int], None] | None = None,
    cancel: threading.Event | None = None,
) -> MapResult:
    """Validate and run a map (the Python entry point)."""
    return spec.prepare(limits).execute(executor, on_runs, cancel)


def _checked_axes(spec: MapSpec) -> dict[str, Any]:
    """The resolved base; each axis's field must be numeric and both its ends valid."""
    base = resolved_base(spec.base)
    for k, axis in enumerate(spec.axes):
        check_axis(base, axis, ("axes", k))
    return base


def resolved_base(data: dict[str, Any], title: str = "MapSpec") -> dict[str, Any]:
    """A spec's base request resolved, its errors located under ``base``."""
    try:
        return resolve(data).model_dump()
    except ValidationError as error:
        raise _relocated(error, ("base",), title=title) from None


def check_axis(
    base: dict[str, Any],
    axis: MapAxis,
    where: tuple[str | int, ...],
    title: str = "MapSpec",
    ends: bool = True,
) -> None:
    """Refuse, located at ``where``, an axis whose field is not a real number of the request
    or (with ``ends``) whose either end is not a valid value of it set alone."""
    current = get_path(base, axis.path) if _is_valid_path(axis.path) else None
    if isinstance(current, bool) or not isinstance(current, float):
        _refuse(
            (*where, "path"),
            "not_a_number_field",
            f"{axis.path!r} is not a real-valued field of the request "
            "(for example initial_state.x, plant.pole_length, controller.beta[3])",
            title,
        )
    for end, value in (("from", axis.start), ("to", axis.stop)) if ends else ():
        try:
            resolve(apply_overrides(base, {axis.path: value}))
        except ValidationError as error:
            message = "; ".join(e["msg"] for e in error.errors())
            _refuse((*where, end), "invalid_value", f"{axis.path} = {value}: {message}", title)


def _is_valid_path(path: str) -> bool:
    try:
        get_path({}, path)
    except (ValueError, KeyError, IndexError, TypeError):
        return False
    return True


def _relocated(
    error: ValidationError, prefix: tuple[str | int, ...], drop: int = 0, title: str = "MapSpec"
) -> ValidationError:
    errors = [
        field_error(prefix + tuple(e["loc"])[drop:], e["type"], e["msg"], e.get("input"))
        for e in error.errors()
    ]
    return ValidationError.from_exception_data(title, errors)


def _refuse(loc: tuple[str | int, ...], kind: str, message: str, title: str = "MapSpec") -> None:
    raise ValidationError.from_exception_data(title, [field_error(loc, kind, message, None)])
