"""Many runs at once: a base request, and overrides listed or spanned by a grid.

Overrides are either nested partial requests (``{"controller": {"gamma": 2}}``) or field
paths (``{"controller.beta[0]": 0.5}``); a grid maps field paths to lists of values and
spans their cartesian product, the last path varying fastest. The runs share the compiled
loop, which releases the GIL, so a pool of threads uses every core.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass
from functools import partial
from typing import Annotated, Any, NamedTuple

from pydantic import (
    BaseModel,
    Field,
    PrivateAttr,
    StringConstraints,
    ValidationError,
    model_validator,
)

from cartpole_ftc import executors
from cartpole_ftc.bounds import MAX_FIELD_PATH, at_most
from cartpole_ftc.field_paths import unknown_path_message
from cartpole_ftc.merge import deep_merge, with_path
from cartpole_ftc.results import metrics_of, resolve, trajectory_of
from cartpole_ftc.schema import (
    Metrics,
    SimulationRequest,
    Strict,
    Trajectory,
    WheelTrajectory,
    field_error,
    request_class,
)
from cartpole_ftc.settings import Settings, get_settings
from cartpole_ftc.systems.registry import run

MAX_BATCH_RUNS = get_settings().max_batch_runs

# Control periods per chunk: about 50 ms of one core, short enough for other work to
# interleave with a long batch and for a cancel to take hold, long enough that handing
# chunks over (to a thread or a cluster) costs nothing.
CHUNK_STEPS = 250_000
CHUNK_SAMPLES = 10_000  # returned samples per chunk: ~2 MB of JSON, ~20 ms to encode
# A request has about 40 settable numbers (beta and q count 4 each): a run's overrides, a
# base or a grid naming more keys than this is not a real variation of one request.
MAX_OVERRIDES = 64
MAX_GRID_AXES = 16

FieldPath = Annotated[str, StringConstraints(max_length=MAX_FIELD_PATH)]
Overrides = dict[str, Any]
BoundedOverrides = Annotated[
    dict[FieldPath, Any], at_most(MAX_OVERRIDES, "too_many_overrides", "fields overridden")
]
Planned = list[tuple[Overrides, SimulationRequest]]


class BatchRequest(Strict):
    """A base request and the runs that vary it: ``runs`` or ``grid``, or both (runs first)."""

    base: BoundedOverrides = Field(
        default_factory=dict, description="a simulation request (a preset name alone will do)"
    )
    runs: Annotated[
        list[BoundedOverrides] | None,
        at_most(MAX_BATCH_RUNS, "too_many_runs", "runs requested"),
    ] = Field(
        None,
        description="one partial request or {field path: value} per run (at most "
        f"{MAX_BATCH_RUNS}); a run's preset replaces the base's as its starting point",
    )
    grid: Annotated[
        # The values need no bound of their own: _bounded refuses a product of more than
        # MAX_BATCH_RUNS, and values of type Any cost nothing to validate.
        dict[FieldPath, list[Any]] | None,
        at_most(MAX_GRID_AXES, "too_many_axes", "grid axes"),
    ] = Field(
        None,
        description="field path → values, e.g. {'controller.beta[0]': [0.5, 0.65]}; "
        "the runs are the cartesian product",
    )
    include_trajectories: bool = Field(
        False,
        strict=True,  # true or false only: 0, 1 or "yes" is a mistake, not a boolean
        description="return each run's trajectory too",
    )
    stop_when_settled: bool = Field(
        False,
        strict=True,
        description="end each run once it has settled for good: its error below 1e-5 (a "
        "hundredth of the tolerance) for 1 s after every disturbance window and kick. Status, "
        "settling time and peak |u| are then the full run's, at a fraction of the cost; "
        "∫u² dt, the IAEs and the trajectory stop there. Maps use it.",
    )

    # The runs' resolved starts: the base, and the base with each preset a run names. Filled
    # by whichever thread gets there first; the values are equal anyway.
    _starts: dict[Any, dict[str, Any]] = PrivateAttr(default_factory=dict)

    @property
    def run_options(self) -> dict[str, bool]:
        """How :func:`evaluate_chunk` runs and summarises each run of this batch."""
        return {
            "include_trajectories": self.include_trajectories,
            "stop_when_settled": self.stop_when_settled,
        }

    @model_validator(mode="after")
    def _bounded(self) -> BatchRequest:
        if self.count == 0:
            raise ValueError("give at least one run in 'runs' or a non-empty 'grid'")
        if self.count > MAX_BATCH_RUNS:
            error = field_error(
                ("grid" if self.grid else "runs",),
                "too_many_runs",
                f"{self.count} runs requested; a batch holds at most {MAX_BATCH_RUNS}",
                self.count,
            )
            raise ValidationError.from_exception_data(type(self).__name__, [error])
        return self

    @property
    def count(self) -> int:
        """How many runs the batch holds, without expanding it."""
        spanned = math.prod(len(values) for values in self.grid.values()) if self.grid else 0
        return len(self.runs or ()) + spanned

    def overrides(self, start: int = 0, stop: int | None = None) -> Iterator[Overrides]:
        """Each run's overrides, in order (or those of index ``start`` to ``stop``)."""
        listed = self.runs or []
        for index in range(start, self.count if stop is None else min(stop, self.count)):
            yield listed[index] if index < len(listed) else self._grid_point(index - len(listed))

    def _grid_point(self, index: int) -> Overrides:
        """The grid's ``index``-th point of the cartesian product, the last path fastest."""
        point = {}
        for path, values in reversed((self.grid or {}).items()):
            index, position = divmod(index, len(values))
            point[path] = values[position]
        return dict(reversed(point.items()))

    def expand(self, start: int = 0, stop: int | None = None) -> Planned:
        """Validate every run (or those of index ``start`` to ``stop``, so that a long batch
        can be planned, or run, a slice at a time); errors are located as ``base…``,
        ``runs[i]…`` or ``grid…``.

        A run that names a ``preset`` starts from the base with that preset instead of the
        base's (the base's other fields, then the run's, over it)."""
        base = self._resolved_base()
        planned, errors = [], []
        for index, overrides in enumerate(self.overrides(start, stop), start):
            where = ("runs", index) if index < len(self.runs or ()) else ("grid", index)
            try:
                origin = self._preset_start(overrides["preset"]) if "preset" in overrides else base
                rest = {key: value for key, value in overrides.items() if key != "preset"}
                planned.append((overrides, resolve(apply_overrides(origin, rest))))
            except ValidationError as error:
                errors += [_relocated(e, where) for e in error.errors()]
            if len(errors) >= 20:  # enough to act on; the rest would only repeat
                break
        if errors:
            raise ValidationError.from_exception_data(type(self).__name__, errors)
        return planned

    def plan_within(self, limits: Settings) -> Planned:
        """Every run validated, and the batch's cost checked against ``limits`` (one
        ValidationError for either): what a job holds before it runs."""
        planned = self.expand()
        check_cost(self, costs_of(planned), limits)
        return planned

    def _resolved_base(self) -> dict[str, Any]:
        """The base, resolved (errors located under ``base``), kept: a batch run a slice at
        a time resolves it once, not once a slice (in each process it is sent to)."""
        if _BASE_PRESET not in self._starts:
            self._starts[_BASE_PRESET] = _validated(self.base, ("base",)).model_dump()
        return self._starts[_BASE_PRESET]

    def _preset_start(self, name: Any) -> dict[str, Any]:
        """The base with a run's preset in place of its own, resolved (and kept)."""
        if not isinstance(name, str | None):
            # not a preset name: validation says so, located at the run
            return resolve({**self.base, "preset": name}).model_dump()
        if name not in self._starts:
            self._starts[name] = resolve({**self.base, "preset": name}).model_dump()
        return self._starts[name]


_BASE_PRESET = object()  # the key of a run that keeps the base's preset


class RunSummary(Strict):
    """One run of a batch: what it changed, how it ended, its metrics."""

    overrides: Overrides = Field(description="the run's overrides of the base, as given")
    status: str = Field(
        description="converged, completed, diverged, tripped, never_caught or lost, as for one run"
    )
    reason: str | None = Field(
        description="why the run diverged, tripped, was never caught or lost, in words; null "
        "otherwise"
    )
    metrics: Metrics = Field(description="summary numbers of the run")
    trajectory: Trajectory | WheelTrajectory | None = Field(
        None, description="the samples, with include_trajectories; null otherwise"
    )


class BatchResult(Strict):
    """The runs of a batch, in the order they were given."""

    count: int = Field(description="number of runs")
    runs: list[RunSummary] = Field(description="one summary per run, in the order given")


def apply_overrides(base: dict[str, Any], overrides: Overrides) -> dict[str, Any]:
    """``base`` with the overrides laid over it (paths set, nested parts merged), for
    validation: ``base`` is left alone, but the result shares with it what the overrides do
    not change (a batch's runs would otherwise copy the whole base each)."""
    nested = {k: v for k, v in overrides.items() if not _is_path(k)}
    merged = deep_merge(base, nested) if nested else base
    for path, value in overrides.items():
        if _is_path(path):
            try:
                unknown = unknown_path_message(path, request_class(base.get("system", "")))
            except ValueError as error:  # not a path at all, e.g. "["
                raise _path_error(path, value, str(error)) from None
            if unknown is not None:
                raise _path_error(path, value, unknown)
            try:
                merged = with_path(merged, path, value)
            except ValueError as error:
                raise _path_error(path, value, str(error)) from None
    return merged


def evaluate(
    batch: BatchRequest, workers: int | None = None, executor: Executor | None = None
) -> BatchResult:
    """Run every run of a batch on a pool of threads (``workers`` defaults to the setting)."""
    planned = batch.expand()
    return BatchResult(count=len(planned), runs=evaluate_planned(planned, batch, workers, executor))


def evaluate_planned(
    planned: Sequence[tuple[Overrides, SimulationRequest]],
    batch: BatchRequest,
    workers: int | None = None,
    executor: Executor | None = None,
) -> list[RunSummary]:
    """Run already-validated runs; used when validation happened elsewhere."""
    one = partial(summarise, **batch.run_options)
    if executor is not None:
        return list(executor.map(one, planned))
    with ThreadPoolExecutor(workers or get_settings().workers) as pool:
        return list(pool.map(one, planned))


def summarise(
    item: tuple[Overrides, SimulationRequest],
    include_trajectories: bool = False,
    stop_when_settled: bool = False,
) -> RunSummary:
    """Run one planned run and summarise it."""
    overrides, request = item
    outcome = run(request, stop_when_settled=stop_when_settled)
    return RunSummary.model_construct(
        overrides=overrides,
        status=outcome.status,
        reason=outcome.reason,
        metrics=metrics_of(outcome),
        trajectory=trajectory_of(outcome.samples, outcome.columns)
        if include_trajectories
        else None,
    )


class RunCost(NamedTuple):
    """What one run costs: its control periods, and its trajectory's output samples."""

    steps: int
    samples: int


def cost_of(request: SimulationRequest) -> RunCost:
    """One validated run's cost."""
    samples = math.ceil(request.control_steps / request.steps_per_output) + 1
    return RunCost(request.control_steps, samples)


def costs_of(planned: Planned) -> list[RunCost]:
    """The cost of each planned run."""
    return [cost_of(request) for _, request in planned]


def span_costs(batch: BatchRequest, start: int, stop: int) -> list[RunCost]:
    """The costs of the batch's runs of index ``start`` to ``stop``, validated (a slice of
    the planning of a batch too long to plan in one call)."""
    return costs_of(batch.expand(start, stop))


def encode_span(batch: BatchRequest, span: range) -> str:
    """Run the batch's runs of index ``span`` (validated again: a planned batch keeps only
    their costs) and encode their summaries as the JSON items of BatchResult's ``runs``
    (NaN cannot occur: the core's numbers are finite)."""
    chunk = batch.expand(span.start, span.stop)
    summaries = evaluate_chunk(chunk, **batch.run_options)
    return ",".join(summary.model_dump_json() for summary in summaries)


def check_cost(batch: BatchRequest, costs: Sequence[RunCost], limits: Settings) -> None:
    """Raise ValidationError if the runs, together, are more work than a batch may be."""
    steps = sum(cost.steps for cost in costs)
    if steps > limits.max_batch_steps:
        _refuse(
            "grid" if batch.grid else "runs",
            "too_many_steps",
            f"the runs add up to {steps} control steps; a batch may have at most "
            f"{limits.max_batch_steps} (fewer runs, shorter durations or a longer control_period)",
            steps,
        )
    if batch.include_trajectories:
        samples = sum(cost.samples for cost in costs)
        if samples > limits.max_batch_samples:
            _refuse(
                "include_trajectories",
                "too_many_samples",
                f"the trajectories would hold {samples} samples; a batch may return at most "
                f"{limits.max_batch_samples} (fewer runs or a longer output_period)",
                samples,
            )


def spans(
    costs: Sequence[RunCost], steps: int = CHUNK_STEPS, samples: int | None = None
) -> Iterator[range]:
    """The indices of consecutive runs grouped into chunks of at least ``steps`` control
    periods, or of ``samples`` output samples when given (the last may hold fewer)."""
    start, total, returned = 0, 0, 0
    for index, cost in enumerate(costs):
        total += cost.steps
        returned += cost.samples
        if total >= steps or (samples is not None and returned >= samples):
            yield range(start, index + 1)
            start, total, returned = index + 1, 0, 0
    if start < len(costs):
        yield range(start, len(costs))


def chunks(
    planned: Planned, steps: int = CHUNK_STEPS, samples: int | None = None
) -> Iterator[Planned]:
    """Consecutive planned runs grouped as :func:`spans` groups them."""
    for span in spans(costs_of(planned), steps, samples):
        yield planned[span.start : span.stop]


def evaluate_chunk(
    chunk: Planned, include_trajectories: bool = False, stop_when_settled: bool = False
) -> list[RunSummary]:
    """Run one chunk on the calling thread (module-level and given only the chunk and the
    batch's run options, so it is cheap to send to a cluster)."""
    return [summarise(item, include_trajectories, stop_when_settled) for item in chunk]


def evaluate_on(
    executor: executors.Executor,
    planned: Planned,
    batch: BatchRequest,
    *,
    on_runs: Callable[[int], None] | None = None,
    cancel: threading.Event | None = None,
) -> list[RunSummary]:
    """Run planned runs in chunks on an executor of :mod:`cartpole_ftc.executors`;
    ``on_runs(n)`` is told each time n more runs have finished. Raises CancelledError."""

    def finished(_: int, part: object) -> None:
        if on_runs is not None:
            on_runs(len(part))  # type: ignore[arg-type]

    evaluate = partial(evaluate_chunk, **batch.run_options)
    parts = executor.map(evaluate, list(chunks(planned)), on_done=finished, cancel=cancel)
    return [summary for part in parts for summary in part]


@dataclass
class PlannedWork:
    """Validated runs of a batch, ready for an executor: what every multi-run job shares."""

    planned: Planned
    batch: BatchRequest

    @property
    def total(self) -> int:
        """Runs to do."""
        return len(self.planned)

    @property
    def steps(self) -> int:
        """Control periods summed over the runs."""
        return sum(cost.steps for cost in costs_of(self.planned))

    @property
    def result_samples(self) -> int:
        """Trajectory samples the result will hold (0 unless it returns trajectories)."""
        if not self.batch.include_trajectories:
            return 0
        return sum(cost.samples for cost in costs_of(self.planned))

    def execute(
        self,
        executor: executors.Executor,
        on_runs: Callable[[int], None] | None = None,
        cancel: threading.Event | None = None,
        *,
        on_best: Callable[[BaseModel], None] | None = None,
    ) -> BaseModel:
        """Every planned run on ``executor``, then the job's :meth:`result` of them; raises
        CancelledError when cancelled. Nothing is searched, so ``on_best`` is never called."""
        runs = evaluate_on(executor, self.planned, self.batch, on_runs=on_runs, cancel=cancel)
        return self.result(runs)

    def result(self, runs: list[RunSummary]) -> BaseModel:
        """The job's result from its runs' summaries, in planned order."""
        raise NotImplementedError


def _is_path(key: str) -> bool:
    return "." in key or "[" in key


def _validated(data: dict[str, Any], where: tuple[str | int, ...]) -> SimulationRequest:
    try:
        return resolve(data)
    except ValidationError as error:
        raise ValidationError.from_exception_data(
            "BatchRequest", [_relocated(e, where) for e in error.errors()]
        ) from None


def _relocated(error: Any, prefix: tuple[str | int, ...]) -> Any:
    return field_error(prefix + tuple(error["loc"]), error["type"], error["msg"], error["input"])


def _refuse(field: str, kind: str, message: str, value: Any) -> None:
    raise ValidationError.from_exception_data(
        "BatchRequest", [field_error((field,), kind, message, value)]
    )


def _path_error(path: str, value: Any, message: str) -> ValidationError:
    return ValidationError.from_exception_data(
        "SimulationRequest", [field_error((path,), "bad_path", message, value)]
    )
