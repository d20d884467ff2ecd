"""Facts about the tuner: reproducible, robust, feasible or honest, bounded, cancellable."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import pytest
from pydantic import ValidationError

from cartpole_ftc.analysis.tune import SearchSpace, TuneSpec, tune
from cartpole_ftc.executors import CancelledError, LocalExecutor
from cartpole_ftc.jobs.specs import job_spec
from cartpole_ftc.schema import DEFAULT_BETA, Controller
from cartpole_ftc.settings import get_settings

# Short, coarse runs from a modest initial state: a search costs a second or two.
BASE = {
    "preset": "hand-tuned",
    "duration": 15.0,
    "control_period": 0.002,
    "output_period": 0.02,
    "initial_state": {"x": 0.5, "theta": 0.3},
}


def spec(**fields) -> TuneSpec:
    return TuneSpec(base=BASE, popsize=4, **fields)


def test_the_same_seed_and_budget_give_the_same_gains_even_side_by_side():
    same = spec(budget=44, seed=7, mismatch=0.0)
    with ThreadPoolExecutor(2) as pool:
        first, second = pool.map(lambda s: tune(s), [same, same])
    assert first.controller == second.controller
    assert first.objective == second.objective
    other = tune(spec(budget=44, seed=8, mismatch=0.0))
    assert other.controller.beta != first.controller.beta


def test_the_tuned_worst_case_beats_the_start_on_every_corner_within_the_limits():
    result = tune(spec(budget=72, seed=1))
    assert result.feasible
    assert len(result.cases) == 8
    assert result.objective < result.start_objective
    assert result.objective == max(c.metrics.settling_time for c in result.cases)
    for case in result.cases:
        assert case.status == "converged" and case.violation == 0
        assert case.metrics.peak_force <= 300.0
        assert case.metrics.max_cart_excursion <= 10.0
    assert result.controller.beta != list(DEFAULT_BETA)


def test_when_nothing_meets_the_limits_nothing_is_chosen():
    result = tune(spec(budget=40, peak_force_limit=1.0, mismatch=0.0))
    assert not result.feasible
    assert result.objective is None and result.start_objective is None
    assert result.controller.beta == list(DEFAULT_BETA)  # the start, unchanged
    assert "no candidate met every limit" in result.stopped
    assert all(case.violation > 0 for case in result.cases)


def test_progress_counts_runs_up_to_the_budget_and_the_best_only_improves():
    reports = []
    result = tune(spec(budget=72, seed=3), on_progress=reports.append)
    done = [r.progress.done for r in reports]
    assert done == sorted(done) and done[-1] == result.evaluations <= 72
    assert {r.progress.total for r in reports} == {72}
    best = [r.best_objective for r in reports if r.best_objective is not None]
    assert best == sorted(best, reverse=True)
    assert best[-1] == result.objective
    assert reports[-1].best_controller["beta"] == result.controller.beta


def test_the_search_stops_early_when_it_stalls():
    result = tune(spec(budget=2000, seed=2, mismatch=0.0, stall_generations=2))
    assert result.evaluations < 2000
    assert result.stopped.startswith("no improvement") or result.stopped.startswith("CMA-ES")


def test_a_budget_below_the_start_and_one_generation_is_refused_naming_the_budget():
    with pytest.raises(ValidationError) as raised:
        tune(spec(budget=39))  # 8 cases × (1 + 4 candidates) = 40 runs at least
    assert raised.value.errors()[0]["loc"] == ("budget",)
    assert "40 runs" in raised.value.errors()[0]["msg"]


def test_the_budget_is_bounded_by_the_setting():
    with pytest.raises(ValidationError) as raised:
        TuneSpec(budget=get_settings().max_tune_runs + 1)
    assert raised.value.errors()[0]["loc"] == ("budget",)


def test_a_base_request_that_is_not_the_api_law_is_refused_under_base():
    with pytest.raises(ValidationError) as raised:
        TuneSpec(base={"preset": "lqr-baseline"}).prepare()
    assert raised.value.errors()[0]["loc"] == ("base", "controller", "kind")
    with pytest.raises(ValidationError) as raised:
        TuneSpec(base={"plant": {"cart_mass": -1}}).prepare()
    assert raised.value.errors()[0]["loc"] == ("base", "plant", "cart_mass")


def test_cancel_mid_generation_stops_the_work_within_a_chunk_per_worker():
    cancel = threading.Event()
    after_cancel = []

    def progress(report):
        if cancel.is_set():
            after_cancel.append(report.progress.done)
        elif report.progress.done > 8:  # the start's 8 runs are done: a generation is under way
            cancel.set()

    # 16 candidates × 8 corners of 7,500 control periods: a generation is 4 chunks.
    executor = LocalExecutor(2)
    try:
        with pytest.raises(CancelledError):
            tune(
                TuneSpec(base=BASE, budget=5000, popsize=16),
                executor,
                on_progress=progress,
                cancel=cancel,
            )
    finally:
        executor.close()
    assert cancel.is_set()
    assert len(after_cancel) <= executor.window  # only the chunks already running finished
    assert not after_cancel or after_cancel[-1] < 8 + 16 * 8


def test_ell_and_gamma_can_be_searched_too_within_their_bounds():
    result = tune(spec(budget=40, seed=4, mismatch=0.0, tune_ell=True, tune_gamma=True))
    assert isinstance(result.controller.ell, int) and 1 <= result.controller.ell <= 10
    assert 1e-3 <= result.controller.gamma <= 1e3


def test_the_search_space_is_the_logarithm_of_the_gains():
    space = SearchSpace(spec(budget=40, tune_ell=True, tune_gamma=True), Controller(gamma=2.0))
    fields = space.controller(space.start)
    assert fields["beta"] == pytest.approx(list(DEFAULT_BETA))
    assert fields["ell"] == 1 and fields["gamma"] == pytest.approx(2.0)


def test_a_tune_is_a_job_kind_that_runs_through_an_executor():
    parsed = job_spec.validate_python({"kind": "tune", "base": BASE, "budget": 40, "popsize": 4})
    work = parsed.prepare(get_settings())
    assert work.total == 40
    runs = []
    executor = LocalExecutor(2)
    try:
        result = work.execute(executor, runs.append)
    finally:
        executor.close()
    assert sum(runs) == result.evaluations == 40
    assert result.objective_kind == "settling_time"


def test_the_search_options_are_true_booleans_not_numbers():
    with pytest.raises(ValidationError) as raised:
        TuneSpec(tune_gamma=0)
    assert raised.value.errors()[0]["loc"] == ("tune_gamma",)
