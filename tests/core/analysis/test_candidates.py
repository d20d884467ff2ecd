"""Facts about candidates: feasible ones first by their worst case, infeasible ones ranked by
how close they came (cases held, then how long they held, then how far they went), in words."""

from __future__ import annotations

import pytest

from cartpole_ftc.analysis.candidates import INFEASIBLE, Candidate, failing
from cartpole_ftc.analysis.robust import CaseResult, Shortfall
from cartpole_ftc.schema import Metrics

DURATION = 10.0  # s, of every made-up run below
METRICS = Metrics(
    settling_time=None,
    settling_tolerance=1e-3,
    peak_force=1.0,
    control_energy=1.0,
    iae_x=0.0,
    iae_theta=0.0,
    max_cart_excursion=0.1,
    final_g_hat=0.0,
    error_decades=[],
)


def held(value: float) -> CaseResult:
    """A feasible case worth ``value``."""
    return CaseResult(
        overrides={}, status="converged", reason=None, metrics=METRICS, value=value, violation=0.0
    )


def failed(failure: str, held_for: float, far: float = 0.0, saturation=0.0) -> CaseResult:
    """A case that failed as ``failure`` after ``held_for`` s, ``far`` past the limits, at the
    actuator's limit in a share ``saturation`` of the periods."""
    short = Shortfall(failure, held_for, far, DURATION)
    return CaseResult(
        overrides={},
        status=failure if failure in ("diverged", "tripped") else "completed",
        reason=None,
        metrics=METRICS.model_copy(update={"saturation": saturation}),
        value=None,
        violation=short.violation,
        failure=failure,
        held_for=held_for,
    )


def candidate(*cases: CaseResult) -> Candidate:
    return Candidate((0.0,) * 4, {"beta": [1.0] * 4}, list(cases))


def test_a_feasible_candidate_is_worth_its_worst_case_and_comes_before_any_infeasible_one():
    good, slow = candidate(held(2.0), held(3.0)), candidate(held(9.0), held(1.0))
    nearly = candidate(held(0.5), failed("unsettled", DURATION, far=1e-9))
    assert good.feasible and good.objective == good.fitness == 3.0
    assert good.fitness < slow.fitness < nearly.fitness
    assert not nearly.feasible and nearly.objective is None and nearly.held == 1


def test_a_case_more_held_outranks_any_degree_of_failing():
    one_bad = candidate(held(1.0), failed("diverged", 0.0, far=1e6))
    two_barely = candidate(failed("unsettled", DURATION), failed("unsettled", DURATION))
    assert one_bad.fitness < two_barely.fitness
    assert INFEASIBLE + 1 <= one_bad.fitness < INFEASIBLE + 2 <= two_barely.fitness


def test_with_as_many_cases_held_holding_longer_comes_first_then_going_less_far():
    early = candidate(held(1.0), failed("diverged", 2.0))
    late = candidate(held(1.0), failed("diverged", 8.0, far=50.0))
    late_near = candidate(held(1.0), failed("diverged", 8.0, far=1.0))
    assert late_near.fitness < late.fitness < early.fitness
    # An unsettled run held the whole duration: only how far it ended from settled is left.
    assert (
        failed("unsettled", DURATION, 1.0).violation < failed("unsettled", DURATION, 2.0).violation
    )


def test_every_failing_case_has_a_violation_in_one_to_two():
    worst, least = failed("force_limit", 0.0, far=1e300), failed("unsettled", DURATION, far=0.0)
    assert least.violation == 1.0 and 1.0 < worst.violation < 2.0


def test_coming_closer_takes_a_case_more_or_a_real_step():
    base = candidate(failed("diverged", 5.0), failed("diverged", 5.0))
    tiny = candidate(failed("diverged", 5.001), failed("diverged", 5.0))
    step = candidate(failed("diverged", 5.5), failed("diverged", 5.0))
    more = candidate(held(30.0), failed("diverged", 0.0))
    assert tiny.fitness < base.fitness and not tiny.closer_than(base)
    assert step.closer_than(base) and more.closer_than(step) and not step.closer_than(more)


@pytest.mark.parametrize(
    ("cases", "words"),
    [
        ([failed("diverged", 1.0)] * 8, "diverge on 8 of 8 cases"),
        ([held(1.0), failed("unsettled", DURATION)], "never settle on 1 of 2 cases"),
        (
            [failed("diverged", 1.0)] * 2 + [failed("unsettled", 9.0), held(2.0)],
            "fail on 3 of 4 cases (diverge on 2, never settle on 1)",
        ),
        (
            [failed("excursion_limit", 1.0), failed("force_limit", 0.0)],
            "fail on 2 of 2 cases (exceed the force limit on 1, exceed the excursion limit on 1)",
        ),
        ([failed("tripped", 1.0)] * 3 + [held(1.0)] * 5, "trip on 3 of 8 cases"),
        (
            [failed("saturation", DURATION, saturation=0.3412)],
            "saturate 34 % of the time on 1 of 1 cases",
        ),
        (
            [failed("saturation", DURATION, saturation=s) for s in (0.25, 0.6)]
            + [failed("tripped", 2.0, saturation=0.9), held(1.0)],
            "fail on 3 of 4 cases (trip on 1, saturate up to 60 % of the time on 2)",
        ),
    ],
)
def test_failing_says_what_the_gains_do_on_the_cases_that_fail(cases, words):
    assert failing(cases) == words
