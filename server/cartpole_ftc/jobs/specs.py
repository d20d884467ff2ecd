"""What a job can be: one pydantic model per kind, told apart by its ``kind`` field.

Every kind has the same two steps. ``spec.prepare(limits)`` validates all of the job's runs
and checks their cost (raising ValidationError naming the field, so the service answers 422
before the job is accepted) and returns its :class:`Work`; ``work.execute(executor,
on_runs, cancel)`` runs it through an executor of :mod:`cartpole_ftc.executors` and returns
the result model. A kind that searches (the tuner) also calls ``on_best(model)`` with a
small model of its best answer so far each time it changes, which the job's progress shows;
the other kinds never call it. A new kind is a model with a ``kind`` literal and those two
methods, added to :data:`JobSpec`; whatever its kind, :func:`check_work` refuses a job whose
runs add up to more control periods than ``max_batch_steps`` (each kind refuses it first,
naming its own field).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Literal, Protocol

from pydantic import BaseModel, Field, TypeAdapter, ValidationError

from cartpole_ftc import executors
from cartpole_ftc.analysis.map import MapSpec
from cartpole_ftc.analysis.montecarlo import MonteCarloSpec
from cartpole_ftc.analysis.sweep import SweepSpec
from cartpole_ftc.analysis.tune import TuneSpec
from cartpole_ftc.batch import (
    BatchRequest,
    BatchResult,
    PlannedWork,
    RunSummary,
)
from cartpole_ftc.settings import Settings
from cartpole_ftc.strict import field_error


class Work(Protocol):
    """A validated job: how many runs it holds, what they cost, and how to run them."""

    @property
    def total(self) -> int: ...

    @property
    def steps(self) -> int:
        """Control periods summed over every run the job may make (a search: its budget
        times its costliest run)."""
        ...

    @property
    def result_samples(self) -> int:
        """Trajectory samples its result will hold (0 for a result of summaries)."""
        ...

    def execute(
        self,
        executor: executors.Executor,
        on_runs: Callable[[int], None] | None = None,
        cancel: threading.Event | None = None,
        *,
        on_best: Callable[[BaseModel], None] | None = None,
    ) -> BaseModel: ...


class BatchJob(BatchRequest):
    """``POST /api/batch``'s body as a background job."""

    kind: Literal["batch"] = Field("batch", description="a batch job")

    def prepare(self, limits: Settings) -> BatchWork:
        """Every run validated and the batch's cost checked."""
        return BatchWork(planned=self.plan_within(limits), batch=self)


@dataclass
class BatchWork(PlannedWork):
    """A validated batch, ready to run."""

    def result(self, runs: list[RunSummary]) -> BatchResult:
        """The batch's answer, as ``POST /api/batch`` gives it."""
        return BatchResult.model_construct(count=len(runs), runs=runs)


JobSpec = Annotated[
    BatchJob | MapSpec | MonteCarloSpec | TuneSpec | SweepSpec, Field(discriminator="kind")
]

job_spec = TypeAdapter(JobSpec)  # validates a spec of any kind from a dictionary


# The least a trajectory sample takes in a result's JSON: a dozen columns of a few digits.
# Less than any real one, so a job refused for its size up front would surely be too large.
SAMPLE_BYTES = 100


class ResultTooLargeError(Exception):
    """A job's result is, or would be, more than one client may keep: refused 413 up front
    when its size is sure, failed at its end otherwise."""


def check_work(kind: str, work: Work, limits: Settings) -> None:
    """Raise ValidationError if a prepared job of any kind costs more control periods than
    ``max_batch_steps``, ResultTooLargeError if its result would surely be larger than one
    client may keep (``job_client_store_mb``)."""
    least = work.result_samples * SAMPLE_BYTES
    if least > limits.job_client_store_mb * 1e6:
        raise ResultTooLargeError(
            f"the {kind} job's result would hold {work.result_samples} trajectory samples, at "
            f"least {least / 1e6:.1f} MB, more than the {limits.job_client_store_mb:g} MB one "
            "client may keep (CARTPOLE_FTC_JOB_CLIENT_STORE_MB): fewer runs, a longer "
            "output_period or no trajectories"
        )
    if work.steps > limits.max_batch_steps:
        error = field_error(
            (),
            "too_many_steps",
            f"the {kind} job's runs add up to {work.steps} control steps; a job may have at "
            f"most {limits.max_batch_steps} (CARTPOLE_FTC_MAX_BATCH_STEPS)",
            work.steps,
        )
        raise ValidationError.from_exception_data(kind, [error])
