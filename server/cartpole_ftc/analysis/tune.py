"""Robust gain tuning by CMA-ES: the gains β (optionally ℓ and γ) whose worst case is best.

The search minimises the worst case, over the cases of :mod:`~cartpole_ftc.analysis.robust`
(by default the 8 corners of ±20 % on M, m, l with the controller's model nominal, from
the request's initial state, under its disturbance), of an objective: the settling time by
default, ITAE or ∫u² dt on request. A candidate is *infeasible* when any case diverges,
never settles, or exceeds the peak-force or excursion limit; infeasible candidates rank
after every feasible one (by how badly they fail, so the search can climb out of them) and
are never returned as the answer. If no candidate is feasible the result says so.

It searches in log space, y = ln β (and ln γ), so that one step multiplies a gain by the same
factor whatever its size and every gain stays positive; ℓ is an integer coordinate, rounded.
It starts from the request's gains, whose worst case is measured first.

Why ``cma`` and not optuna: ``cma`` is the reference CMA-ES (by the method's author), a small
numpy-only package with an ask/tell interface, so a whole generation's candidates × cases go
through our :class:`~cartpole_ftc.executors.Executor` at once, with box bounds and integer
coordinates built in; its random numbers come from a generator we pass, so the same seed and
budget give the same gains even with other tunes running in the process. optuna's CMA
sampler drives one trial at a time through a study with its own storage and parallelism,
which would duplicate our executor and job store for no gain here.

The budget counts runs (evaluations of one case); the search stops when the next generation
would exceed it, when the best worst case has not improved by 0.1 % for ``stall_generations``
generations, or when CMA-ES itself converges. Runs go through the executor in chunks of about
50 ms of one core; progress is reported after each chunk, and setting ``cancel`` stops the
work within a chunk (:class:`~cartpole_ftc.executors.CancelledError`).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any, Literal

import cma
import numpy as np
from pydantic import Field, StrictBool, ValidationError

import cartpole_ftc
from cartpole_ftc.analysis.gains import require_api
from cartpole_ftc.analysis.robust import (
    CaseResult,
    Limits,
    Objective,
    case_overrides,
    evaluate,
)
from cartpole_ftc.batch import Planned, apply_overrides, chunks
from cartpole_ftc.executors import Executor, LocalExecutor, Progress
from cartpole_ftc.schema import (
    Controller,
    InitialState,
    SimulationRequest,
    Strict,
    field_error,
)
from cartpole_ftc.settings import Settings, get_settings

MAX_TUNE_RUNS = get_settings().max_tune_runs
INFEASIBLE = 1e9  # above any feasible worst case (settling ≤ 600 s, ∫u² ≤ 300²·600 N²s)
STALL_IMPROVEMENT = 1e-3  # relative: less than this is no progress
BETA_BOUNDS = (1e-3, 1e5)
GAMMA_BOUNDS = (1e-3, 1e3)
ELL_BOUNDS = (1, 10)
OBJECTIVE_UNITS = {"settling_time": "s", "itae": "m·s²", "control_energy": "N²·s"}


class TuneSpec(Strict):
    """What to tune, against what, and how long to search (a job of kind ``tune``)."""

    kind: Literal["tune"] = Field("tune", description="a tuning job")
    base: dict[str, Any] = Field(
        default_factory=lambda: {"preset": "scenario-1"},
        description="the base simulation request (api controller); its gains are the start",
    )
    objective: Objective = Field(
        "settling_time",
        description="settling_time (s), itae (∫t·max(|x−x_ref|,|θ|)dt) or control_energy "
        "(∫u²dt, N²s): its worst case over the cases is minimised",
    )
    budget: int = Field(
        3000, ge=1, le=MAX_TUNE_RUNS, description="runs (one case each) the search may spend"
    )
    seed: int = Field(0, ge=0, le=2**32 - 1, description="the same seed and budget, same gains")
    tune_ell: StrictBool = Field(False, description="search ℓ too (an integer in [1, 10])")
    tune_gamma: StrictBool = Field(False, description="search γ too (log scale, [1e-3, 1e3])")
    mismatch: float = Field(
        0.2, ge=0, le=0.9, description="cases: the plant's M, m, l at ±this fraction (corners)"
    )
    initial_states: list[InitialState] | None = Field(
        None, min_length=1, max_length=8, description="cases: initial states; null: the request's"
    )
    peak_force_limit: float = Field(300.0, gt=0, le=1e6, description="feasible: peak |u| ≤ this, N")
    excursion_limit: float = Field(10.0, gt=0, le=1e4, description="feasible: max |x| ≤ this, m")
    sigma0: float = Field(0.5, gt=0, le=3, description="initial step of CMA-ES in ln(gain)")
    popsize: int | None = Field(None, ge=2, le=64, description="candidates per generation")
    stall_generations: int = Field(
        15, ge=1, le=1000, description="stop after this many generations without improvement"
    )

    def request(self) -> SimulationRequest:
        """The validated base request; errors are located under ``base``."""
        try:
            request = SimulationRequest.model_validate(self.base)
            require_api(request)
        except ValidationError as error:
            raise _located(error, ("base",)) from None
        return request

    def prepare(self, _: Settings | None = None) -> TuneWork:
        """Everything validated — the base, every case, the budget — before any run."""
        return TuneWork(self)


@dataclass(frozen=True)
class TuneProgress:
    """How a search is going: runs done of the budget, time (s), the best so far."""

    progress: Progress
    generation: int
    best_objective: float | None
    best_controller: dict[str, Any] | None


class TuneBest(Strict):
    """The best feasible controller a running search has found so far, and its worst case."""

    objective: float = Field(
        description="its worst case over the cases, in the objective's unit: s for "
        "settling_time, m·s² for itae, N²·s for control_energy"
    )
    objective_kind: Objective = Field(
        description="what is minimised: settling_time, itae or control_energy"
    )
    beta: list[float] = Field(min_length=4, max_length=4, description="its gains β1…β4")
    ell: int = Field(description="its ℓ (the base request's unless ℓ is searched)")
    gamma: float = Field(description="its adaptation gain γ (the base request's unless searched)")


class TuneResult(Strict):
    """The tuned controller, its worst case, and every case it was judged on."""

    controller: Controller = Field(description="the request's controller with the tuned gains")
    objective: float | None = Field(description="worst case of the tuned gains; null: none found")
    objective_kind: Objective
    feasible: bool = Field(description="some candidate met every limit on every case")
    start_objective: float | None = Field(
        description="worst case of the request's own gains; null if they are infeasible"
    )
    cases: list[CaseResult] = Field(description="the returned controller on every case")
    evaluations: int = Field(description="runs spent")
    generations: int
    budget: int
    seed: int
    stopped: str = Field(description="why the search stopped, in words")
    seconds: float = Field(description="wall time of the search, s")
    version: str


@dataclass
class Candidate:
    """One controller scored on every case."""

    controller: dict[str, Any]
    cases: list[CaseResult]

    @property
    def feasible(self) -> bool:
        return all(case.violation == 0 for case in self.cases)

    @property
    def objective(self) -> float | None:
        """The worst case's value, or None when infeasible."""
        return max(c.value for c in self.cases) if self.feasible else None

    @property
    def fitness(self) -> float:
        """What CMA-ES minimises: the worst case, or beyond every feasible one."""
        if self.feasible:
            return float(self.objective)
        return INFEASIBLE + sum(case.violation for case in self.cases)


class SearchSpace:
    """Between CMA-ES's vectors and controller fields: ln β, then ℓ, then ln γ."""

    def __init__(self, spec: TuneSpec, start: Controller) -> None:
        self.tune_ell, self.tune_gamma = spec.tune_ell, spec.tune_gamma
        low, high = [math.log(BETA_BOUNDS[0])] * 4, [math.log(BETA_BOUNDS[1])] * 4
        self.start = [math.log(min(max(b, BETA_BOUNDS[0]), BETA_BOUNDS[1])) for b in start.beta]
        self.scales = [1.0] * 4
        if self.tune_ell:
            low.append(ELL_BOUNDS[0])
            high.append(ELL_BOUNDS[1])
            self.start.append(float(min(max(start.ell, ELL_BOUNDS[0]), ELL_BOUNDS[1])))
            self.scales.append(1.0 / spec.sigma0)  # a step of about one in ℓ
        if self.tune_gamma:
            low.append(math.log(GAMMA_BOUNDS[0]))
            high.append(math.log(GAMMA_BOUNDS[1]))
            gamma = min(max(start.gamma, GAMMA_BOUNDS[0]), GAMMA_BOUNDS[1])
            self.start.append(math.log(gamma))
            self.scales.append(1.0)
        self.bounds = [low, high]

    def options(self, spec: TuneSpec) -> dict[str, Any]:
        """CMA-ES options: bounds, integer ℓ, our own random numbers, no output."""
        rng = np.random.default_rng(spec.seed)
        options: dict[str, Any] = {
            "bounds": self.bounds,
            "CMA_stds": self.scales,
            "randn": lambda *shape: rng.standard_normal(shape),
            "seed": math.nan,  # the random numbers come from rng above
            "verbose": -9,
            "verb_disp": 0,
            "verb_log": 0,
            "maxiter": math.inf,
        }
        if self.tune_ell:
            options["integer_variables"] = [4]
        if spec.popsize is not None:
            options["popsize"] = spec.popsize
        return options

    def controller(self, y: Sequence[float]) -> dict[str, Any]:
        """The controller fields of a search vector."""
        fields: dict[str, Any] = {"beta": [float(math.exp(v)) for v in y[:4]]}
        index = 4
        if self.tune_ell:
            fields["ell"] = round(float(y[index]))
            index += 1
        if self.tune_gamma:
            fields["gamma"] = float(math.exp(y[index]))
        return fields


ProgressCallback = Callable[[TuneProgress], None]


class Search:
    """One run of the tuner: its cases, its executor, its counts and its best so far."""

    def __init__(
        self,
        spec: TuneSpec,
        executor: Executor,
        on_progress: ProgressCallback | None = None,
        cancel: threading.Event | None = None,
        on_runs: Callable[[int], None] | None = None,
        on_best: Callable[[TuneBest], None] | None = None,
    ) -> None:
        self.spec = spec
        self.request = spec.request()
        self.base = self.request.model_dump(exclude={"preset"})
        states = [s.model_dump() for s in spec.initial_states] if spec.initial_states else None
        self.cases = case_overrides(self.request, spec.mismatch, states)
        self.limits = Limits(spec.peak_force_limit, spec.excursion_limit)
        self.executor = executor
        self.on_progress = on_progress
        self.on_runs = on_runs
        self.on_best = on_best
        self.cancel = cancel
        self.progress = Progress(total=spec.budget)
        self.lock = threading.Lock()
        self.generation = 0
        self.best: Candidate | None = None
        self.start: Candidate | None = None

    def planned(self, controller: dict[str, Any]) -> Planned:
        """(case overrides, validated request) per case for a controller."""
        return [(o, _validated(self.base, {**o, "controller": controller})) for o in self.cases]

    def score(self, controllers: list[dict[str, Any]]) -> list[Candidate]:
        """Every controller on every case, through the executor in chunks."""
        planned = [item for c in controllers for item in self.planned(c)]
        parts = list(chunks(planned))
        work = partial(evaluate, objective=self.spec.objective, limits=self.limits)
        scored = self.executor.map(work, parts, on_done=self._chunk_done, cancel=self.cancel)
        flat = [item for part in scored for item in part]
        n = len(self.cases)
        return [
            Candidate(controller, self._case_results(flat[i * n : (i + 1) * n]))
            for i, controller in enumerate(controllers)
        ]

    def _case_results(self, scored: list) -> list[CaseResult]:
        return [
            CaseResult(
                overrides=overrides,
                status=status,
                reason=reason,
                metrics=metrics,
                value=value,
                violation=violation,
            )
            for overrides, (status, reason, metrics, value, violation) in zip(
                self.cases, scored, strict=True
            )
        ]

    def _chunk_done(self, _: int, part: list) -> None:
        with self.lock:
            self.progress.done += len(part)
        if self.on_runs is not None:
            self.on_runs(len(part))
        self.report()

    def report(self) -> None:
        """Tell the callback how far the search is."""
        if self.on_progress is None:
            return
        best = self.best
        self.on_progress(
            TuneProgress(
                progress=self.progress,
                generation=self.generation,
                best_objective=None if best is None else best.objective,
                best_controller=None if best is None else best.controller,
            )
        )

    def offer(self, candidates: list[Candidate]) -> bool:
        """Keep the best feasible candidate (telling ``on_best`` when it changes); True if
        the best improved by 0.1 % or more."""
        improved, previous = False, self.best
        for candidate in candidates:
            if not candidate.feasible:
                continue
            if self.best is None:
                self.best, improved = candidate, True
            elif candidate.objective < self.best.objective:
                gain = (self.best.objective - candidate.objective) / abs(self.best.objective)
                improved = improved or gain >= STALL_IMPROVEMENT
                self.best = candidate
        if self.best is not previous and self.on_best is not None:
            self.on_best(self.best_so_far())
        return improved

    def best_so_far(self) -> TuneBest | None:
        """The best feasible candidate's worst case and controller fields, or None."""
        if self.best is None:
            return None
        controller = {**self.request.controller.model_dump(), **self.best.controller}
        return TuneBest(
            objective=self.best.objective,
            objective_kind=self.spec.objective,
            beta=controller["beta"],
            ell=controller["ell"],
            gamma=controller["gamma"],
        )


class TuneWork:
    """A validated tuning job: ``total`` is its budget of runs."""

    def __init__(self, spec: TuneSpec) -> None:
        self.spec = spec
        request = spec.request()
        states = [s.model_dump() for s in spec.initial_states] if spec.initial_states else None
        self.cases = case_overrides(request, spec.mismatch, states)
        base = request.model_dump(exclude={"preset"})
        for overrides in self.cases:  # a case the schema refuses is refused now, not mid-way
            _validated(base, overrides)
        space = SearchSpace(spec, request.controller)
        popsize = cma.CMAEvolutionStrategy(space.start, spec.sigma0, space.options(spec)).popsize
        _check_budget(spec, (popsize + 1) * len(self.cases))

    @property
    def total(self) -> int:
        """The budget, in runs (a search that stalls ends with fewer)."""
        return self.spec.budget

    def execute(
        self,
        executor: Executor,
        on_runs: Callable[[int], None] | None = None,
        cancel: threading.Event | None = None,
        on_progress: ProgressCallback | None = None,
        *,
        on_best: Callable[[TuneBest], None] | None = None,
    ) -> TuneResult:
        """Search on ``executor``; ``on_runs(n)`` as n more runs finish, ``on_best(best)``
        each time the best so far changes. CancelledError if ``cancel`` is set."""
        return _search(Search(self.spec, executor, on_progress, cancel, on_runs, on_best))


def tune(
    spec: TuneSpec,
    executor: Executor | None = None,
    on_progress: ProgressCallback | None = None,
    cancel: threading.Event | None = None,
) -> TuneResult:
    """Search for robust gains; see the module docstring. ``executor`` defaults to a local
    pool of the configured number of workers; CancelledError if ``cancel`` is set."""
    work = spec.prepare()
    owned = executor is None
    pool = LocalExecutor(get_settings().workers) if owned else executor
    try:
        return work.execute(pool, cancel=cancel, on_progress=on_progress)
    finally:
        if owned:
            pool.close()


def _search(search: Search) -> TuneResult:
    spec = search.spec
    space = SearchSpace(spec, search.request.controller)
    strategy = cma.CMAEvolutionStrategy(space.start, spec.sigma0, space.options(spec))
    per_generation = strategy.popsize * len(search.cases)
    start = search.score([space.controller(space.start)])[0]
    search.start = start
    search.offer([start])
    search.report()
    stall, stopped = 0, ""
    while not stopped:
        if search.progress.done + per_generation > spec.budget:
            stopped = f"the budget of {spec.budget} runs is spent"
            break
        ys = strategy.ask()
        candidates = search.score([space.controller(y) for y in ys])
        strategy.tell(ys, [c.fitness for c in candidates])
        search.generation += 1
        stall = 0 if search.offer(candidates) else stall + 1
        search.report()
        if stall >= spec.stall_generations:
            stopped = f"no improvement of 0.1 % in {stall} generations"
        elif strategy.stop():
            stopped = "CMA-ES converged (" + ", ".join(sorted(strategy.stop())) + ")"
    return _result(search, start, stopped)


def _result(search: Search, start: Candidate, stopped: str) -> TuneResult:
    best = search.best or start
    controller = search.request.controller.model_copy(update=best.controller)
    if search.best is None:
        stopped += "; no candidate met every limit on every case, so the gains are unchanged"
    return TuneResult(
        controller=Controller.model_validate(controller.model_dump()),
        objective=best.objective,
        objective_kind=search.spec.objective,
        feasible=search.best is not None,
        start_objective=start.objective,
        cases=best.cases,
        evaluations=search.progress.done,
        generations=search.generation,
        budget=search.spec.budget,
        seed=search.spec.seed,
        stopped=stopped,
        seconds=search.progress.elapsed,
        version=cartpole_ftc.__version__,
    )


def _check_budget(spec: TuneSpec, needed: int) -> None:
    if spec.budget < needed:
        error = field_error(
            ("budget",),
            "budget_too_small",
            f"the start and one generation take {needed} runs; the budget is {spec.budget}",
            spec.budget,
        )
        raise ValidationError.from_exception_data("TuneSpec", [error])


def _validated(base: dict[str, Any], overrides: dict[str, Any]) -> SimulationRequest:
    """The base request with a case's overrides; errors are located under ``base``."""
    merged = apply_overrides(base, overrides)
    try:
        return SimulationRequest.model_validate(merged)
    except ValidationError as error:
        raise _located(error, ("base",)) from None


def _located(error: ValidationError, prefix: tuple[str | int, ...]) -> ValidationError:
    return ValidationError.from_exception_data(
        "TuneSpec",
        [
            field_error((*prefix, *e["loc"]), e["type"], e["msg"], e.get("input"))
            for e in error.errors()
        ],
    )


def tune_summary(result: TuneResult) -> str:
    """The result in a few lines of plain text."""
    unit = OBJECTIVE_UNITS[result.objective_kind]
    start = "infeasible" if result.start_objective is None else f"{result.start_objective:.4g}"
    found = "none feasible" if result.objective is None else f"{result.objective:.4g} {unit}"
    beta = ", ".join(f"{b:.6g}" for b in result.controller.beta)
    lines = [
        f"worst-case {result.objective_kind}: {found} (the start: {start})",
        f"beta = [{beta}], ell = {result.controller.ell}, gamma = {result.controller.gamma:.6g}",
        f"{result.evaluations} runs, {result.generations} generations, "
        f"{result.seconds:.1f} s; stopped: {result.stopped}",
    ]
    for case in result.cases:
        plant = case.overrides["plant"]
        m = case.metrics
        settled = "never" if m.settling_time is None else f"{m.settling_time:.3f} s"
        lines.append(
            f"  M = {plant['cart_mass']:.4g}, m = {plant['pole_mass']:.4g}, "
            f"l = {plant['pole_length']:.4g}: {case.status}, settling {settled}, "
            f"peak |u| {m.peak_force:.4g} N, max |x| {m.max_cart_excursion:.3g} m"
        )
    return "\n".join(lines)
