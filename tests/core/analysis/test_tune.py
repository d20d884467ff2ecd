"""Facts about the tuner: reproducible, robust, feasible or honest, bounded, cancellable."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from pydantic import ValidationError

from cartpole_ftc.analysis.robust import Limits, case_overrides, evaluate
from cartpole_ftc.analysis.tune import (
    SearchSpace,
    TuneBest,
    TuneSpec,
    TuneStanding,
    read_standing,
    tune,
)
from cartpole_ftc.batch import apply_overrides
from cartpole_ftc.executors import CancelledError, LocalExecutor
from cartpole_ftc.jobs.specs import job_spec
from cartpole_ftc.results import resolve, simulate
from cartpole_ftc.schema import DEFAULT_BETA, Controller
from cartpole_ftc.settings import get_settings
from tests.support.swing_ups import FIXED_TARGET_SWING, WEAK_CATCH, hanging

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
    assert result.tuned == "controller"
    assert result.target == (
        "the api law's gains (controller), for the worst settling time over all 8 cases"
    )
    assert result.objective < result.start_objective
    assert result.objective == max(c.metrics.settling_time for c in result.cases)
    for case in result.cases:
        assert case.status == "converged" and case.violation == 0
        assert case.metrics.peak_force <= 300.0
        assert case.metrics.max_cart_excursion <= 10.0
    assert result.controller.beta != list(DEFAULT_BETA)


def test_when_nothing_meets_the_limits_the_closest_gains_come_back_said_to_be_infeasible():
    result = tune(spec(budget=40, peak_force_limit=1.0, mismatch=0.0))
    assert not result.feasible
    assert result.objective is None and result.start_objective is None
    assert (result.cases_held, result.case_count, result.start_cases_held) == (0, 1, 0)
    assert all(case.violation >= 1 and case.failure == "force_limit" for case in result.cases)
    assert result.start_verdict == (
        "the starting gains exceed the force limit on 1 of 1 cases; searching for feasible gains"
    )
    assert result.verdict == (
        "no gains found hold on the one case; the closest, returned, hold on 0 of 1 cases and "
        "exceed the force limit on 1 of 1 cases"
    )
    assert "no candidate met every limit on every case: " + result.verdict in result.stopped
    # The closest of all it tried, the starting gains among them: no worse than those.
    (start,) = evaluate([({}, resolve(BASE))], "settling_time", Limits(peak_force=1.0))
    assert result.cases[0].violation <= start[4]


# A light bench at 50 Hz with a 5 N motor, adaptation off (its sign term chatters at this
# rate): the request's default gains (β4 = 97) fail on every corner of ±20 %. Runs are short.
BENCH = {
    "plant": {"cart_mass": 0.3, "pole_mass": 0.1, "pole_length": 0.2},
    "controller": {"u_max": 5.0, "gamma": 0.0},
    "initial_state": {"x": 0.0, "theta": 0.05},
    "control_period": 0.02,
    "output_period": 0.02,
    "duration": 15.0,
}
RANDOM_BETA = (1e-2, 1e2)  # a random search's box: narrower than the tuner's, and about the answer


def random_search_held(budget: int, seed: int) -> int:
    """The most corners any of budget / 8 log-uniform random β holds on BENCH."""
    request = resolve(BENCH)
    corners = case_overrides(request, 0.2)
    rng = np.random.default_rng(seed)
    low, high = np.log(RANDOM_BETA)
    most = 0
    for beta in np.exp(rng.uniform(low, high, (budget // len(corners), 4))):
        controller = {**request.controller.model_dump(), "beta": beta.tolist()}
        planned = [
            ({}, resolve(apply_overrides(request.model_dump(), {**c, "controller": controller})))
            for c in corners
        ]
        scored = evaluate(planned, "settling_time", Limits())
        most = max(most, sum(s[4] == 0 for s in scored))
    return most


def test_from_failing_gains_it_says_so_first_and_finds_gains_as_good_as_a_random_search():
    # Over seeds 0-11 at this budget the tuner held 7.8 corners on average, the random search
    # 7.4; the tuner held as many or more for 11 of the 12 seeds.
    budget = 2400
    reports = []
    result = tune(TuneSpec(base=BENCH, budget=budget, seed=0), on_progress=reports.append)
    said = (
        "the starting gains fail on 8 of 8 cases "
        "(diverge on 4, saturate up to 100 % of the time on 4)"
    )
    notes = [r.note for r in reports if r.note is not None]
    assert notes[0] == result.start_verdict == said + "; searching for feasible gains"
    assert result.start_cases_held == 0 and result.start_objective is None
    assert result.cases_held >= random_search_held(budget, seed=0)
    assert result.cases_held == sum(case.violation == 0 for case in result.cases)
    nominal = simulate({**BENCH, "controller": result.controller.model_dump()})
    assert nominal.status == "converged"
    assert nominal.metrics.peak_force <= 5.0 and nominal.metrics.max_cart_excursion <= 10.0
    assert result.feasible  # here all 8: said so as it happens, and in the answer
    assert notes[-1] == said + "; feasible gains found"
    closer = [int(n.split("hold on ")[-1][0]) for n in notes if "(the closest so far" in n]
    assert closer and closer == sorted(closer) and closer[0] > 0 and closer[-1] < 8
    assert (
        result.verdict
        == f"the gains found hold on all 8 cases, worst case {result.objective:.4g} s"
    )


def test_a_flat_fitness_restarts_the_search_until_the_budget_is_spent():
    # From the set-point every candidate is settled from t = 0: nothing tells any two apart.
    still = {**BASE, "initial_state": {"x": 0.0, "theta": 0.0}}
    result = tune(TuneSpec(base=still, budget=400, popsize=4, mismatch=0.0))
    assert result.feasible and result.objective == 0.0
    assert result.restarts >= 2
    assert result.stopped.startswith(
        f"the budget of 400 runs is spent, after restarting {result.restarts} times "
        f"({result.restarts} × CMA-ES converged (tolfun))"
    )
    assert 400 - result.evaluations < 4 * 2**result.restarts  # the next generation did not fit


def test_a_feasible_start_is_said_with_its_worst_case():
    reports = []
    result = tune(spec(budget=40, seed=5), on_progress=reports.append)
    note = next(r.note for r in reports if r.note is not None)
    assert note == result.start_verdict
    assert (
        note == f"the starting gains hold on all 8 cases, worst case {result.start_objective:.4g} s"
    )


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
    assert result.stopped.startswith("no improvement of 0.1 % in 2 generations")


def test_a_budget_below_the_start_and_one_generation_is_refused_naming_the_budget():
    with pytest.raises(ValidationError) as raised:
        tune(spec(budget=39))  # 8 cases × (1 + 4 candidates) = 40 runs at least
    assert raised.value.errors()[0]["loc"] == ("budget",)
    assert "40 runs" in raised.value.errors()[0]["msg"]


def test_the_budget_is_bounded_by_the_setting():
    with pytest.raises(ValidationError) as raised:
        TuneSpec(budget=get_settings().max_tune_runs + 1)
    assert raised.value.errors()[0]["loc"] == ("budget",)


@pytest.mark.parametrize("field", ["peak_force_limit", "excursion_limit"])
def test_a_limit_too_small_to_measure_is_refused_naming_it(field):
    # A limit of 5e-324 made the excess over it overflow and the violation NaN.
    with pytest.raises(ValidationError) as raised:
        TuneSpec(**{field: 5e-324})
    assert raised.value.errors()[0]["loc"] == (field,)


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


def test_the_default_population_is_cma_es_own_without_importing_it():
    import cma

    for tuned in ({}, {"tune_ell": True}, {"tune_ell": True, "tune_gamma": True}):
        space = SearchSpace(TuneSpec(**tuned), Controller())
        assert space.popsize == cma.CMAEvolutionStrategy(space.start, 0.5).popsize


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


def test_a_standing_is_read_back_with_its_words_and_a_bare_best_as_before():
    best = TuneBest(objective=4.0, objective_kind="settling_time", beta=[1.0] * 4, ell=1, gamma=1)
    standing = TuneStanding(note="the starting gains diverge on 8 of 8 cases", best=best)
    assert read_standing(standing.model_dump_json()) == (best, standing.note)
    assert read_standing(best.model_dump_json()) == (best, None)  # as a job stored it before
    assert read_standing(None) == (None, None)


def test_the_search_options_are_true_booleans_not_numbers():
    with pytest.raises(ValidationError) as raised:
        TuneSpec(tune_gamma=0)
    assert raised.value.errors()[0]["loc"] == ("tune_gamma",)


def test_on_a_rig_the_limits_are_the_rigs_unless_the_spec_sets_them():
    base = {"preset": "ip02", "duration": 5.0}
    result = tune(TuneSpec(base=base, budget=20, popsize=4, mismatch=0.0))
    limits = (result.peak_force_limit, result.excursion_limit, result.max_saturation)
    assert limits == (1.72 * 10.0, 0.35, 0.2)  # the motor's stall force, the track
    assert result.start_verdict.startswith("the starting gains hold on the one case")
    strict = TuneSpec(base=base, budget=20, popsize=4, mismatch=0.0, peak_force_limit=5.0)
    result = tune(strict.model_copy(update={"max_saturation": 0.05}))
    assert (result.peak_force_limit, result.max_saturation) == (5.0, 0.05)
    assert result.start_verdict == (
        "the starting gains exceed the force limit on 1 of 1 cases; searching for feasible gains"
    )


def test_gains_that_trip_the_rig_are_infeasible_and_said_to_trip():
    base = {"preset": "ip02", "duration": 5.0, "initial_state": {"x": 0.3, "theta": 0.2}}
    result = tune(TuneSpec(base=base, budget=20, popsize=4, mismatch=0.0))
    assert result.start_verdict.startswith("the starting gains trip on 1 of 1 cases")
    assert [case.failure for case in result.cases] == ["tripped"]
    assert not result.feasible


# --- a swing-up, tuned through its catch ----------------------------------------------------


def test_a_swing_up_is_tuned_through_its_catch_for_catching_and_says_so():
    base = hanging(1.0, beta=WEAK_CATCH)  # its catch loses the pole: infeasible
    result = tune(TuneSpec(base=base, budget=200, mismatch=0.0, seed=0, popsize=4))
    start = resolve(base).controller
    assert result.tuned == "controller.catch"
    assert result.target.startswith(
        "the catch controller's gains (controller.catch), for catching: the worst settling "
        "time over the one case of the swung-up run"
    )
    assert "the swing-up time plus the settling after the catch" in result.target
    assert "never caught, lost after a catch, tripped or at the actuator's limit" in result.target
    assert result.start_verdict == (
        "the starting gains lose the pole on 1 of 1 cases; searching for feasible gains"
    )
    tuned = result.controller
    assert tuned.kind == "swingup" and tuned.swing == start.swing
    assert tuned.catch.beta != WEAK_CATCH and tuned.beta == start.beta  # the catch's, alone
    assert (tuned.catch.angle, tuned.catch.hysteresis) == (
        start.catch.angle,
        start.catch.hysteresis,
    )
    assert result.feasible and result.objective == result.cases[0].metrics.settling_time
    (case,) = result.cases
    assert case.status == "converged" and case.metrics.catches >= 1
    catch = tuned.catch.model_dump(include={"beta", "ell", "gamma"})
    replayed = simulate(apply_overrides(base, {**case.overrides, "controller": {"catch": catch}}))
    assert replayed.metrics == case.metrics  # the case is the run of the gains found


def test_a_swing_up_the_swing_never_brings_to_the_catch_on_a_case_is_not_searched():
    # ±20 % on the IP02's pole: a swing aimed at a fixed energy through the nominal model
    # stalls below the catch on some corners, whatever the catch's gains.
    base = {"preset": "ip02-swing-up", "controller": {"swing": FIXED_TARGET_SWING}}
    result = tune(TuneSpec(base=base, budget=72, seed=0))
    never = sum(case.status == "never_caught" for case in result.cases)
    assert never > 0 and not result.feasible
    assert (result.evaluations, result.generations) == (8, 0)
    why = f"the swing never brings the pole within the catch angle on {never} of 8 cases"
    assert result.stopped.startswith(f"nothing searched: {why}, which no gains of the catch")
    assert why in result.start_verdict and "searching" not in result.start_verdict
    assert "are never given the pole on" in result.verdict


def test_the_ip02_swing_up_is_tuned_over_its_corners_to_gains_that_catch_and_settle():
    # The preset's catch is what this search found with a budget of 3000: from it a short
    # search keeps gains that catch and settle on every corner below the motor's stall force.
    result = tune(TuneSpec(base={"preset": "ip02-swing-up"}, budget=72, seed=0))
    assert result.feasible and result.cases_held == result.case_count == 8
    assert result.start_verdict.startswith("the starting gains hold on all 8 cases")
    assert all(case.status == "converged" and case.metrics.catches == 1 for case in result.cases)
    assert max(case.metrics.peak_force for case in result.cases) <= 17.2
    assert max(case.metrics.max_cart_excursion for case in result.cases) < 0.35
    assert result.objective <= result.start_objective < 16.0


def test_a_swing_up_caught_by_the_lqr_is_refused_naming_its_catch():
    with pytest.raises(ValidationError) as raised:
        TuneSpec(base={"preset": "ip02-swing-up-lqr"}).prepare()
    error = raised.value.errors()[0]
    assert error["loc"] == ("base", "controller", "catch", "kind")
    assert "this swing-up's catch is 'lqr'" in error["msg"]
