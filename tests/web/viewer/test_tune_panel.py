"""Facts about the Tune panel's words and what Use these gains loads."""

from __future__ import annotations

from cartpole_ftc.analysis.tune import TuneSpec, tune
from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.tune_panel import progress_line, result_line, tuned_request


def test_progress_reads_runs_of_the_budget_time_so_far_and_to_go():
    assert progress_line(250, 1000, 5.0) == (
        "<small>250 of 1000 runs, 5 s, about 15 s to go.</small>"
    )
    assert progress_line(0, 1000, 0.2) == "<small>0 of 1000 runs, 0 s.</small>"


def test_the_result_line_gives_the_worst_case_the_start_and_the_gains():
    base = {"preset": "scenario-1", "duration": 15.0, "control_period": 0.002}
    result = tune(TuneSpec(base={**base, "initial_state": {"theta": 0.3}}, budget=40, popsize=4))
    line = result_line(result)
    assert f"**{result.objective:.2f} s**" in line
    assert f"(these settings: {result.start_objective:.2f} s)" in line
    assert f"β = ({result.controller.beta[0]:.4g}, " in line


def test_use_these_gains_keeps_everything_but_the_tuned_fields():
    request = resolve({"preset": "scenario-2", "controller": {"gamma": 3.0}})
    tuned = tuned_request(request, {"beta": [1.0, 0.3, 4.0, 70.0], "ell": 2, "gamma": 1.0})
    assert tuned.controller.beta == [1.0, 0.3, 4.0, 70.0]
    assert (tuned.controller.ell, tuned.controller.gamma) == (2, 1.0)
    assert tuned.disturbance == request.disturbance
    assert tuned.controller.theta_max == request.controller.theta_max
