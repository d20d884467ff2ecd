"""Robust gain tuning by CMA-ES: the gains β (optionally ℓ and γ) whose worst case is best.

The search minimises the worst case, over the cases of :mod:`~cartpole_ftc.analysis.robust`
(by default the 8 corners of ±20 % on M, m, l with the controller's model nominal, from
the request's initial state, under its disturbance), of an objective: the settling time by
default, ITAE or ∫u² dt on request. A candidate is *infeasible* when any case diverges,
trips the rig, never settles, holds its actuator at the limit in more than ``max_saturation``
of the control periods, or exceeds the peak-force or excursion limit — by default the rig's
(the actuator's force at its limit, the track's half-length), else 300 N and 10 m.

Infeasible candidates are ranked, not tied (:mod:`~cartpole_ftc.analysis.candidates`): after
every feasible one, by the fraction of cases that held, then by how long the failing cases
held before they diverged or broke a limit, then by how far past a limit they went. So from
gains that fail everywhere the search still has a slope to follow toward feasibility. The
answer is the best feasible candidate; when none was found, the closest one, said to be
infeasible, with how many cases it holds (``cases_held`` of ``case_count``), in words too.

It searches in log space, y = ln β (and ln γ), so that one step multiplies a gain by the same
factor whatever its size and every gain stays positive; ℓ is an integer coordinate, rounded.
It starts from the request's gains, whose cases are run first: when they fail, the tuner says
so before it searches (``start_verdict``, and the progress's ``note``: "the starting gains
diverge on 8 of 8 cases; searching for feasible gains").

A swing-up (``controller.kind`` ``swingup``) is tuned through its catch: the gains searched are
``controller.catch``'s (its api law's β, and ℓ, γ), the swing law and the catch angle stay
as given, and each case is the whole swung-up run from the request's start. Its settling
time counts from t = 0, so the settling-time objective is the swing-up time plus the
settling after the catch (and any time lost to a catch that failed); a case is infeasible
when it is never caught, loses the pole for good, trips, or saturates or breaks a limit as
any run. Before the first catch a swing-up is the swing law's alone, so a case the starting
gains never catch no gains will: the search then stops after the start and says so
(``stopped``). What was tuned, and for what, is said in words (``target``).

Why ``cma`` and not optuna: ``cma`` is the reference CMA-ES (by the method's author), a small
numpy-only package with an ask/tell interface, so a whole generation's candidates × cases go
through our :class:`~cartpole_ftc.executors.Executor` at once, with box bounds and integer
coordinates built in; its random numbers come from a generator we pass, so the same seed and
budget give the same gains even with other tunes running in the process. optuna's CMA
sampler drives one trial at a time through a study with its own storage and parallelism,
which would duplicate our executor and job store for no gain here. ``cma`` takes seconds to
import, so it is imported where a search starts, not with this module.

The budget counts runs (evaluations of one case). When the starting gains fail, their
neighbourhood is known to be the wrong place, so the first CMA-ES run looks wide: a step of
``WIDE_SIGMA`` (3 in ln gain, a factor e³ ≈ 20 a standard deviation) and twice the population.
When a CMA-ES run ends of its own accord (its fitness flat, its steps too small to matter:
``tolflatfitness``, ``tolfun``, ``tolx``, …), or while no candidate is feasible the closest has
not come closer for ``FEASIBILITY_PATIENCE`` generations, the search *restarts* in the manner
of IPOP-CMA-ES (Auger & Hansen, 2005), with twice the last run's population: from the start
again with the first run's step while no candidate holds any case, else from the best so far
with the first run's step halved at each restart, so that a rare good find is built on rather
than forgotten. (On the small bench of ``tests/core/analysis/test_tune.py``, over 12 seeds at
2,400 runs, this held 7.8 of 8 cases on average, against 6.6 restarting from the start, 5.9
always from the best, and 7.4 for a random search of log-uniform β in [0.01, 100].) The
search stops only when the next generation would exceed the budget, or once a feasible best
has not improved by 0.1 % for ``stall_generations`` generations. Runs go through the executor
in chunks of about 50 ms of one core; progress is reported after each chunk, and setting
``cancel`` stops the work within a chunk (:class:`~cartpole_ftc.executors.CancelledError`).
"""

from __future__ import annotations

import math
import threading
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any, Literal

import numpy as np
from pydantic import Field, StrictBool, ValidationError

import cartpole_ftc
from cartpole_ftc.analysis.candidates import Candidate, failing
from cartpole_ftc.analysis.robust import (
    CaseResult,
    Limits,
    Objective,
    case_overrides,
    evaluate,
    limits_for,
)
from cartpole_ftc.batch import Planned, apply_overrides, chunks
from cartpole_ftc.executors import Executor, LocalExecutor, Progress
from cartpole_ftc.schema import (
    Controller,
    Gains,
    InitialState,
    SimulationRequest,
    Strict,
    field_error,
)
from cartpole_ftc.settings import Settings, get_settings
from cartpole_ftc.systems.registry import SYSTEMS

MAX_TUNE_RUNS = get_settings().max_tune_runs
STALL_IMPROVEMENT = 1e-3  # relative: less than this is no progress
WIDE_SIGMA = 3.0  # ln(gain), the largest sigma0: a factor e³ ≈ 20 a standard deviation
FEASIBILITY_PATIENCE = 5  # generations without a step toward feasibility end a CMA-ES run
BETA_BOUNDS = (1e-3, 1e5)
GAMMA_BOUNDS = (1e-3, 1e3)
ELL_BOUNDS = (1, 10)
OBJECTIVE_UNITS = {"settling_time": "s", "itae": "m·s²", "control_energy": "N²·s"}


class TuneSpec(Strict):
    """What to tune, against what, and how long to search (a job of kind ``tune``)."""

    kind: Literal["tune"] = Field("tune", description="a tuning job")
    base: dict[str, Any] = Field(
        default_factory=lambda: {"preset": "scenario-1"},
        description="the base simulation request: the api controller, or a swing-up caught by "
        "it (its catch's gains are tuned); its gains are the start",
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
        0.2,
        ge=0,
        le=0.9,
        description="cases: the plant's M, m, l (the inertia wheel's J_p, I_w, m̄) at ±this "
        "fraction (corners)",
    )
    initial_states: list[InitialState] | None = Field(
        None,
        min_length=1,
        max_length=8,
        description="cases: initial states; null: the request's (the cart–pole's only: an "
        "inertia wheel's cases start from its request's)",
    )
    # The least limits are a millinewton and a tenth of a millimetre: below those the excess
    # over the limit (a ratio) could overflow and no rig measures them anyway.
    peak_force_limit: float | None = Field(
        None,
        ge=1e-3,
        le=1e6,
        description="feasible: peak |u| ≤ this, N; null: the base's rig actuator's force at "
        "its limit (a DC motor's stall force), else 300 N",
    )
    excursion_limit: float | None = Field(
        None,
        ge=1e-4,
        le=1e4,
        description="feasible: max |x| ≤ this, m; null: the base's rig track's half-length, "
        "else 10 m (the inertia wheel's max |φ̇|, rad/s; null: its rig's wheel_speed_limit, "
        "else none)",
    )
    max_saturation: float = Field(
        0.2,
        ge=0,
        le=1,
        description="feasible: the actuator at its limit (the rig's, or controller.u_max) in "
        "at most this share of the control periods, a fraction",
    )
    sigma0: float = Field(
        0.5,
        gt=0,
        le=3,
        description="initial step of CMA-ES in ln(gain), from feasible starting gains (from "
        "infeasible ones the search starts wide, at 3)",
    )
    popsize: int | None = Field(
        None,
        ge=2,
        le=64,
        description="candidates per generation (null: CMA-ES's 4 + ⌊3 ln N⌋ for N searched "
        "gains); twice this from infeasible starting gains, and doubled at each restart",
    )
    stall_generations: int = Field(
        15,
        ge=1,
        le=1000,
        description="stop after this many generations without improvement of the best "
        "feasible worst case (with none feasible yet the search restarts instead)",
    )

    def request(self) -> SimulationRequest:
        """The validated base request; errors are located under ``base``."""
        try:
            request = SimulationRequest.model_validate(self.base)
            _require_tunable(request)
        except ValidationError as error:
            raise _located(error, ("base",)) from None
        if request.system != "cartpole" and self.initial_states is not None:
            error = field_error(
                ("initial_states",),
                "cart_pole_states",
                "initial_states are the cart–pole's; an inertia wheel's cases start from its "
                "base's initial_state",
                None,
            )
            raise ValidationError.from_exception_data("TuneSpec", [error])
        return request

    def limits(self, request: SimulationRequest) -> Limits:
        """What a feasible case may not exceed: this spec's limits, the rig's where null."""
        return limits_for(request, self.peak_force_limit, self.excursion_limit, self.max_saturation)

    def prepare(self, limits: Settings | None = None) -> TuneWork:
        """Everything validated — the base, every case, the budget and its cost (the budget
        times the costliest case, at most ``max_batch_steps`` control periods) — before any run."""
        return TuneWork(self, limits or get_settings())


@dataclass(frozen=True)
class TuneProgress:
    """How a search is going: runs done of the budget, time (s), the best so far, in words."""

    progress: Progress
    generation: int
    best_objective: float | None
    best_controller: dict[str, Any] | None
    note: str | None = None  # where the search stands, in words (see TuneStanding.note)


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
    tuned: Literal["controller", "controller.catch"] = Field(
        "controller", description="where these gains go: controller, or a swing-up's catch"
    )


class TuneStanding(Strict):
    """Where a running search stands: in words, and its best feasible controller so far."""

    note: str = Field(
        description="e.g. 'the starting gains diverge on 8 of 8 cases; searching for feasible "
        "gains (the closest so far hold on 5 of 8 cases)'"
    )
    best: TuneBest | None = Field(description="the best feasible controller; null: none yet")


class TuneResult(Strict):
    """The tuned controller, its worst case, and every case it was judged on."""

    controller: Controller = Field(
        description="the request's controller with the gains found (a swing-up's in its "
        "catch): the best feasible ones, or when none were found (feasible false) the closest "
        "to feasible"
    )
    tuned: Literal["controller", "controller.catch"] = Field(
        "controller",
        description="where the gains found are: controller (the api law), or controller.catch "
        "(a swing-up's catch law)",
    )
    target: str = Field(
        "",
        description="what was tuned and for what, in words, e.g. for a swing-up 'the catch "
        "controller's gains (controller.catch), for catching: …'",
    )
    objective: float | None = Field(description="worst case of the tuned gains; null: none found")
    objective_kind: Objective
    feasible: bool = Field(description="some candidate met every limit on every case")
    start_objective: float | None = Field(
        description="worst case of the request's own gains; null if they are infeasible"
    )
    cases: list[CaseResult] = Field(description="the returned controller on every case")
    cases_held: int = Field(description="how many cases the returned controller holds")
    case_count: int = Field(description="how many cases every candidate was judged on")
    peak_force_limit: float = Field(description="the peak |u| a feasible case keeps to, N")
    excursion_limit: float = Field(description="the max |x| a feasible case keeps to, m")
    max_saturation: float = Field(
        description="the share of control periods a feasible case may spend at the limit"
    )
    start_cases_held: int = Field(description="how many cases the request's own gains hold")
    start_verdict: str = Field(
        description="the request's own gains, in words, as the search said first"
    )
    verdict: str = Field(description="what the search found, in words")
    evaluations: int = Field(description="runs spent")
    generations: int
    restarts: int = Field(description="how many times CMA-ES started afresh (see stopped)")
    budget: int
    seed: int
    stopped: str = Field(description="why the search stopped, and why it restarted, in words")
    seconds: float = Field(description="wall time of the search, s")
    version: str


def read_standing(text: str | None) -> tuple[TuneBest | None, str | None]:
    """(best so far, note) of a job's stored standing; a bare best so far, as stored before
    standings had words, reads as one without a note."""
    if not text:
        return None, None
    try:
        standing = TuneStanding.model_validate_json(text)
    except ValidationError:
        return TuneBest.model_validate_json(text), None
    return standing.best, standing.note


class SearchSpace:
    """Between CMA-ES's vectors and controller fields: ln β, then ℓ, then ln γ."""

    def __init__(self, spec: TuneSpec, start: Gains) -> None:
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
        # CMA-ES's own default, 4 + ⌊3 ln N⌋, without importing cma
        self.popsize = spec.popsize or 4 + int(3 * math.log(len(self.start)))

    def options(self, rng: np.random.Generator, popsize: int) -> dict[str, Any]:
        """CMA-ES options: bounds, integer ℓ, our own random numbers, no output."""
        options: dict[str, Any] = {
            "bounds": self.bounds,
            "CMA_stds": self.scales,
            "randn": lambda *shape: rng.standard_normal(shape),
            "seed": math.nan,  # the random numbers come from rng above
            "verbose": -9,
            "verb_disp": 0,
            "verb_log": 0,
            "maxiter": math.inf,
            "popsize": popsize,
        }
        if self.tune_ell:
            options["integer_variables"] = [4]
        return options

    def strategy(
        self, rng: np.random.Generator, mean: Sequence[float], sigma: float, popsize: int
    ) -> Any:
        """A CMA-ES run from ``mean`` with step ``sigma`` (in ln gain) and ``popsize``
        candidates a generation, drawing on ``rng``."""
        import cma  # seconds to import: only where a search runs

        return cma.CMAEvolutionStrategy(list(mean), sigma, self.options(rng, popsize))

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
    """One run of the tuner: its cases, its executor, its counts, its start and best so far."""

    def __init__(
        self,
        spec: TuneSpec,
        executor: Executor,
        on_progress: ProgressCallback | None = None,
        cancel: threading.Event | None = None,
        on_runs: Callable[[int], None] | None = None,
        on_best: Callable[[TuneStanding], None] | None = None,
    ) -> None:
        self.spec = spec
        self.request = spec.request()
        self.base = self.request.model_dump(exclude={"preset"})
        states = [s.model_dump() for s in spec.initial_states] if spec.initial_states else None
        self.cases = case_overrides(self.request, spec.mismatch, states)
        self.limits = spec.limits(self.request)
        self.space = SearchSpace(spec, self.request.controller.balancing)
        self.rng = np.random.default_rng(spec.seed)  # every restart draws on it in turn
        self.executor = executor
        self.on_progress = on_progress
        self.on_runs = on_runs
        self.on_best = on_best
        self.cancel = cancel
        self.progress = Progress(total=spec.budget)
        self.lock = threading.Lock()
        self.generation = 0
        self.restarts: list[str] = []  # why each restart happened
        self.best: Candidate | None = None  # the best feasible candidate
        self.closest: Candidate | None = None  # the best of all: `best` once there is one
        self.start: Candidate | None = None
        self.standing: TuneStanding | None = None

    @property
    def unit(self) -> str:
        return OBJECTIVE_UNITS[self.spec.objective]

    def planned(self, controller: dict[str, Any]) -> Planned:
        """(case overrides, validated request) per case for a controller."""
        gains = gain_overrides(self.request, controller)
        return [(o, _validated(self.base, {**o, "controller": gains})) for o in self.cases]

    def score(self, points: Sequence[Sequence[float]]) -> list[Candidate]:
        """Every point's controller on every case, through the executor in chunks."""
        controllers = [self.space.controller(point) for point in points]
        planned = [item for c in controllers for item in self.planned(c)]
        parts = list(chunks(planned))
        work = partial(evaluate, objective=self.spec.objective, limits=self.limits)
        scored = self.executor.map(work, parts, on_done=self._chunk_done, cancel=self.cancel)
        flat = [item for part in scored for item in part]
        n = len(self.cases)
        return [
            Candidate(
                tuple(float(v) for v in point),
                controller,
                self._case_results(flat[i * n : (i + 1) * n]),
            )
            for i, (point, controller) in enumerate(zip(points, controllers, strict=True))
        ]

    def fits(self, popsize: int) -> bool:
        """Whether a generation of ``popsize`` candidates fits in what is left of the budget."""
        return self.progress.done + popsize * len(self.cases) <= self.spec.budget

    def _case_results(self, scored: list) -> list[CaseResult]:
        return [
            CaseResult(
                overrides=overrides,
                status=status,
                reason=reason,
                metrics=metrics,
                value=value,
                violation=violation,
                failure=failure,
                held_for=held_for,
            )
            for overrides, (status, reason, metrics, value, violation, failure, held_for) in zip(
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
                note=None if self.standing is None else self.standing.note,
            )
        )

    def begin(self, start: Candidate) -> None:
        """Take the start's scores: the first closest, the first best if feasible, the first
        words."""
        self.start = self.closest = start
        if start.feasible:
            self.best = start
        self._tell()

    def offer(self, candidates: list[Candidate]) -> bool:
        """Keep the best feasible candidate and the closest of all (telling ``on_best`` when
        the standing changes); True if the search made progress: the best improved by 0.1 %
        or more, the first feasible candidate came, or (none yet) the closest came closer."""
        improved = False
        for candidate in candidates:
            if candidate.feasible:
                improved = self._better(candidate) or improved
            elif self.best is None and candidate.fitness < self.closest.fitness:
                improved = improved or candidate.closer_than(self.closest)
                self.closest = candidate
        self._tell()
        return improved

    def _better(self, candidate: Candidate) -> bool:
        """Keep a feasible candidate if it is the best; True if that is progress."""
        if self.best is None:
            self.best = self.closest = candidate
            return True
        if candidate.objective >= self.best.objective:
            return False
        gain = (self.best.objective - candidate.objective) / abs(self.best.objective)
        self.best = self.closest = candidate
        return gain >= STALL_IMPROVEMENT

    def _tell(self) -> None:
        standing = TuneStanding(note=self.note(), best=self.best_so_far())
        if standing != self.standing:
            self.standing = standing
            if self.on_best is not None:
                self.on_best(standing)

    def note(self) -> str:
        """Where the search stands, in words: the start first, then how close it has come."""
        if self.start.feasible:
            return starting(self.start, self.unit)
        if self.best is not None:
            return starting(self.start, self.unit) + "; feasible gains found"
        words = start_verdict(self.start, self.unit)
        if self.closest.held > self.start.held:
            words += f" (the closest so far hold on {held_of(self.closest)})"
        return words

    def best_so_far(self) -> TuneBest | None:
        """The best feasible candidate's worst case and controller fields, or None."""
        if self.best is None:
            return None
        controller = {**self.request.controller.balancing.model_dump(), **self.best.controller}
        return TuneBest(
            objective=self.best.objective,
            objective_kind=self.spec.objective,
            beta=controller["beta"],
            ell=controller["ell"],
            gamma=controller["gamma"],
            tuned=tuned_path(self.request),
        )


class TuneWork:
    """A validated tuning job: ``total`` is its budget of runs."""

    def __init__(self, spec: TuneSpec, limits: Settings | None = None) -> None:
        self.spec = spec
        request = spec.request()
        states = [s.model_dump() for s in spec.initial_states] if spec.initial_states else None
        self.cases = case_overrides(request, spec.mismatch, states)
        base = request.model_dump(exclude={"preset"})
        # a case the schema refuses is refused now, not mid-way
        run_steps = max(_validated(base, overrides).control_steps for overrides in self.cases)
        popsize = SearchSpace(spec, request.controller.balancing).popsize
        _check_budget(spec, (popsize + 1) * len(self.cases))
        self.steps = spec.budget * run_steps
        _check_cost(spec, self.steps, run_steps, (limits or get_settings()).max_batch_steps)

    @property
    def total(self) -> int:
        """The budget, in runs (a search that stalls ends with fewer)."""
        return self.spec.budget

    @property
    def result_samples(self) -> int:
        """Trajectory samples the result will hold: none, a search answers summaries."""
        return 0

    def execute(
        self,
        executor: Executor,
        on_runs: Callable[[int], None] | None = None,
        cancel: threading.Event | None = None,
        on_progress: ProgressCallback | None = None,
        *,
        on_best: Callable[[TuneStanding], None] | None = None,
    ) -> TuneResult:
        """Search on ``executor``; ``on_runs(n)`` as n more runs finish, ``on_best(standing)``
        each time the search's standing (its words, its best so far) changes. CancelledError
        if ``cancel`` is set."""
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
    spec, space = search.spec, search.space
    search.begin(search.score([space.start])[0])
    search.report()
    uncaught = never_caught(search.start)
    if uncaught:  # the swing decides it before any catch: no catch gains change it
        return _result(search, f"nothing searched: {uncaught}")
    first = _first_run(search)
    strategy = space.strategy(search.rng, space.start, *first)
    stall = 0
    while True:
        if not search.fits(strategy.popsize):
            stopped = f"the budget of {spec.budget} runs is spent"
            break
        ys = strategy.ask()
        candidates = search.score(ys)
        strategy.tell(ys, [c.fitness for c in candidates])
        search.generation += 1
        stall = 0 if search.offer(candidates) else stall + 1
        search.report()
        if search.best is not None and stall >= spec.stall_generations:
            stopped = f"no improvement of 0.1 % in {stall} generations"
            break
        ended = _ended(strategy, stall, search.best is None)
        if ended:
            strategy = _restart(search, ended, *first)
            stall = 0
            if strategy is None:
                stopped = f"the budget of {spec.budget} runs is spent"
                break
    return _result(search, stopped + _restarted(search.restarts))


def _first_run(search: Search) -> tuple[float, int]:
    """(step, population) of the first CMA-ES run: the spec's from feasible starting gains;
    from infeasible ones, whose neighbourhood is known to fail, ``WIDE_SIGMA`` and twice the
    population, as far as the budget allows (it holds one generation of the spec's)."""
    popsize = search.space.popsize
    if search.start.feasible:
        return search.spec.sigma0, popsize
    left = (search.spec.budget - search.progress.done) // len(search.cases)
    return WIDE_SIGMA, max(popsize, min(2 * popsize, left))


def _ended(strategy: Any, stall: int, infeasible: bool) -> str:
    """Why this CMA-ES run is over, in words; empty while it goes on."""
    if strategy.stop():
        return "CMA-ES converged (" + ", ".join(sorted(strategy.stop())) + ")"
    if infeasible and stall >= FEASIBILITY_PATIENCE:
        return f"no step toward feasibility in {stall} generations"
    return ""


def _restart(search: Search, why: str, sigma: float, popsize: int) -> Any:
    """The k-th fresh CMA-ES run after the first (of step ``sigma`` and ``popsize``): 2^k times
    the population, trimmed to what is left of the budget (None if not even two candidates
    fit); from the best candidate so far with the step halved k times once it holds any case,
    else from the start again with the same step."""
    search.restarts.append(why)
    k = len(search.restarts)
    left = (search.spec.budget - search.progress.done) // len(search.cases)
    popsize = min(popsize * 2**k, left)
    if popsize < 2:
        return None
    if search.closest.held == 0:
        return search.space.strategy(search.rng, search.space.start, sigma, popsize)
    return search.space.strategy(search.rng, search.closest.point, sigma / 2**k, popsize)


def _restarted(reasons: list[str]) -> str:
    """The restarts, in words, to follow why the search stopped: each reason once, with how
    many times it came when more than once."""
    if not reasons:
        return ""
    times = "once" if len(reasons) == 1 else f"{len(reasons)} times"
    counts = Counter(reasons)
    each = "; ".join(why if n == 1 else f"{n} × {why}" for why, n in counts.items())
    return f", after restarting {times} ({each})"


def _result(search: Search, stopped: str) -> TuneResult:
    best, start = search.closest, search.start
    controller = with_gains(search.request.controller, best.controller)
    verdict = final_verdict(best, search.unit)
    if search.best is None:
        stopped += f"; no candidate met every limit on every case: {verdict}"
    return TuneResult(
        controller=Controller.model_validate(controller.model_dump()),
        tuned=tuned_path(search.request),
        target=target_words(search.request, search.spec, len(search.cases)),
        objective=best.objective,
        objective_kind=search.spec.objective,
        feasible=search.best is not None,
        start_objective=start.objective,
        cases=best.cases,
        cases_held=best.held,
        case_count=len(best.cases),
        peak_force_limit=search.limits.peak_force,
        excursion_limit=search.limits.excursion,
        max_saturation=search.limits.saturation,
        start_cases_held=start.held,
        start_verdict=start_verdict(start, search.unit),
        verdict=verdict,
        evaluations=search.progress.done,
        generations=search.generation,
        restarts=len(search.restarts),
        budget=search.spec.budget,
        seed=search.spec.seed,
        stopped=stopped,
        seconds=search.progress.elapsed,
        version=cartpole_ftc.__version__,
    )


def held_of(candidate: Candidate) -> str:
    """How many cases a candidate holds, e.g. '6 of 8 cases'."""
    return f"{candidate.held} of {len(candidate.cases)} cases"


def all_cases(n: int) -> str:
    """'all 8 cases', or 'the one case'."""
    return "the one case" if n == 1 else f"all {n} cases"


def starting(start: Candidate, unit: str) -> str:
    """How the request's own gains fare, in words."""
    if start.feasible:
        return f"the starting gains hold on {all_cases(len(start.cases))}, worst case " + (
            f"{start.objective:.4g} {unit}"
        )
    return f"the starting gains {failing(start.cases)}"


def start_verdict(start: Candidate, unit: str) -> str:
    """What the search says first: how the request's own gains fare, and if they fail, that
    it searches for feasible ones (or, when the swing never brings the pole to the catch on
    some case, that no gains of the catch can help)."""
    words = starting(start, unit)
    if start.feasible:
        return words
    uncaught = never_caught(start)
    return words + (f"; {uncaught}" if uncaught else "; searching for feasible gains")


def never_caught(start: Candidate) -> str:
    """Why a swing-up's catch cannot be tuned, in words, if the swing never brought the pole
    to the catch on some case of the starting gains; empty otherwise."""
    uncaught = sum(case.failure == "never_caught" for case in start.cases)
    if not uncaught:
        return ""
    return (
        f"the swing never brings the pole within the catch angle on {uncaught} of "
        f"{len(start.cases)} cases, which no gains of the catch can change (the swing law "
        "and the catch angle decide it)"
    )


def tuned_path(request: SimulationRequest) -> Literal["controller", "controller.catch"]:
    """Where the searched gains are: a swing-up's catch, else the controller itself."""
    return "controller.catch" if request.controller.kind == "swingup" else "controller"


def gain_overrides(request: SimulationRequest, fields: dict[str, Any]) -> dict[str, Any]:
    """The controller's overrides that set searched gains ``fields`` where they are."""
    return {"catch": fields} if tuned_path(request) == "controller.catch" else fields


def with_gains(controller: Controller, fields: dict[str, Any]) -> Controller:
    """``controller`` with searched gains ``fields`` set where they are."""
    if controller.kind == "swingup" and controller.catch is not None:
        return controller.model_copy(update={"catch": controller.catch.model_copy(update=fields)})
    return controller.model_copy(update=fields)


OBJECTIVE_WORDS = {
    "settling_time": "settling time",
    "itae": "ITAE",
    "control_energy": "∫u² dt",
}


def target_words(request: SimulationRequest, spec: TuneSpec, cases: int) -> str:
    """What is tuned and for what, in words."""
    worst = f"the worst {OBJECTIVE_WORDS[spec.objective]} over {all_cases(cases)}"
    if tuned_path(request) == "controller":
        return f"the api law's gains (controller), for {worst}"
    judged = (
        "the settling time from t = 0: the swing-up time plus the settling after the catch"
        if spec.objective == "settling_time"
        else f"the {OBJECTIVE_WORDS[spec.objective]} of the whole run"
    )
    return (
        f"the catch controller's gains (controller.catch), for catching: {worst} of the "
        f"swung-up run ({judged}); a case never caught, lost after a catch, tripped or at the "
        f"actuator's limit more than {spec.max_saturation * 100:g} % of the time is infeasible"
    )


def _require_tunable(request: SimulationRequest) -> None:
    """Raise ValidationError unless the request's balancing law is the chapter's: the api
    controller, or a swing-up whose catch is it."""
    ctrl = request.controller
    if ctrl.kind == "api" or (ctrl.kind == "swingup" and ctrl.balancing.kind == "api"):
        return
    where = ("controller", "catch", "kind") if ctrl.kind == "swingup" else ("controller", "kind")
    kind = ctrl.balancing.kind if ctrl.kind == "swingup" else ctrl.kind
    whose = "this swing-up's catch" if ctrl.kind == "swingup" else "this request's controller"
    error = field_error(
        where,
        "not_api",
        f"the tuner searches the api law's gains β (a swing-up's in its catch); {whose} is "
        f"{kind!r}",
        kind,
    )
    raise ValidationError.from_exception_data("SimulationRequest", [error])


def final_verdict(found: Candidate, unit: str) -> str:
    """What the search found, in words: how many cases its answer holds when not all."""
    if found.feasible:
        return f"the gains found hold on {all_cases(len(found.cases))}, worst case " + (
            f"{found.objective:.4g} {unit}"
        )
    return (
        f"no gains found hold on {all_cases(len(found.cases))}; the closest, returned, hold on "
        f"{held_of(found)} and {failing(found.cases)}"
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


def _check_cost(spec: TuneSpec, steps: int, run_steps: int, max_steps: int) -> None:
    if steps > max_steps:
        error = field_error(
            ("budget",),
            "too_many_steps",
            f"a budget of {spec.budget} runs of up to {run_steps} control steps each adds up "
            f"to {steps}; a job may have at most {max_steps} (a smaller budget, a shorter "
            "duration or a longer control_period; CARTPOLE_FTC_MAX_BATCH_STEPS)",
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
    """The result in a few lines of plain text, the start's verdict first."""
    unit = OBJECTIVE_UNITS[result.objective_kind]
    start = "infeasible" if result.start_objective is None else f"{result.start_objective:.4g}"
    found = "none feasible" if result.objective is None else f"{result.objective:.4g} {unit}"
    gains = result.controller.balancing
    beta = ", ".join(f"{b:.6g}" for b in gains.beta)
    lines = [
        result.start_verdict,
        result.verdict,
        f"worst-case {result.objective_kind}: {found} (the start: {start}); "
        f"cases held: {result.cases_held} of {result.case_count} "
        f"(the start: {result.start_cases_held})",
        f"{result.tuned}: beta = [{beta}], ell = {gains.ell}, gamma = {gains.gamma:.6g}",
        f"{result.evaluations} runs, {result.generations} generations, "
        f"{result.seconds:.1f} s; stopped: {result.stopped}",
        f"tuned: {result.target}",
        f"feasible: peak |u| ≤ {result.peak_force_limit:g} N, max |x| ≤ "
        f"{result.excursion_limit:g} m, at the actuator's limit ≤ "
        f"{result.max_saturation * 100:g} % of the time, no trip",
    ]
    for case in result.cases:
        plant = case.overrides["plant"]
        m = case.metrics
        settled = "never" if m.settling_time is None else f"{m.settling_time:.3f} s"
        lines.append(
            f"  {_corner_text(plant)}: {case.status}, settling {settled}, "
            f"peak |u| {m.peak_force:.4g} N, max |x| {m.max_cart_excursion:.3g} m, "
            f"at the limit {m.saturation * 100:.1f} %"
        )
    return "\n".join(lines)


def _corner_text(plant: dict[str, float]) -> str:
    """A case's plant as the report names it: M, m, l (J_p, I_w, m̄ for the inertia wheel)."""
    system = next(s for s in SYSTEMS.values() if set(s.UNCERTAIN) <= set(plant))
    return ", ".join(f"{system.SYMBOLS[name][0]} = {plant[name]:.4g}" for name in system.UNCERTAIN)
