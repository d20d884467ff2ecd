"""Facts about the Tune panel's words and what Use these gains loads."""

from __future__ import annotations

from cartpole_ftc.analysis.tune import TuneBest, TuneSpec, tune
from cartpole_ftc.jobs.info import JobProgress
from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.tune_panel import progress_line, result_line, tuned_request

RUNNING = JobProgress(done=1240, total=3000, fraction=1240 / 3000, elapsed=12.2, eta=17.3)


def test_progress_reads_runs_of_the_budget_time_so_far_and_to_go():
    assert progress_line(RUNNING) == "<small>1,240 of 3,000 runs, 12 s, about 17 s to go.</small>"
    starting = JobProgress(done=0, total=1000, fraction=0.0, elapsed=0.2, eta=None)
    assert progress_line(starting) == "<small>0 of 1,000 runs, 0 s.</small>"


def test_progress_gives_the_best_worst_case_and_gains_so_far_to_three_figures():
    best = TuneBest(
        objective=4.1234,
        objective_kind="settling_time",
        beta=[1.0812, 0.28304, 4.0666, 73.81],
        ell=1,
        gamma=1.0,
    )
    assert progress_line(RUNNING.model_copy(update={"best": best})) == (
        "<small>1,240 of 3,000 runs, 12 s, about 17 s to go; "
        "best so far 4.12 s with β = (1.08, 0.283, 4.07, 73.8).</small>"
    )
    energy = best.model_copy(update={"objective": 51234.0, "objective_kind": "control_energy"})
    assert progress_line(RUNNING.model_copy(update={"best": energy})).endswith(
        "; best so far 5.12e+04 N²·s with β = (1.08, 0.283, 4.07, 73.8).</small>"
    )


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
