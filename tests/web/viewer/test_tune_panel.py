"""Facts about the Tune panel: its best-so-far and standing line, its result line, what Use
these gains loads, and that its Run, Cancel, progress bar and status line are a job control's."""

from __future__ import annotations

from cartpole_ftc.analysis.robust import Limits
from cartpole_ftc.analysis.tune import TuneBest, TuneSpec, tune
from cartpole_ftc.jobs.info import JobProgress
from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.jobcontrol import JobControl
from cartpole_ftc.viewer.tune_panel import (
    TunePanel,
    best_words,
    result_line,
    standing_words,
    tuned_request,
)

from .support import wait_until


def test_the_best_so_far_gives_the_worst_case_and_gains_to_three_figures():
    best = TuneBest(
        objective=4.1234,
        objective_kind="settling_time",
        beta=[1.0812, 0.28304, 4.0666, 73.81],
        ell=1,
        gamma=1.0,
    )
    assert best_words(best) == "Best so far 4.12 s with β = (1.08, 0.283, 4.07, 73.8)"
    energy = best.model_copy(update={"objective": 51234.0, "objective_kind": "control_energy"})
    assert best_words(energy) == "Best so far 5.12e+04 N²·s with β = (1.08, 0.283, 4.07, 73.8)"


def test_the_result_line_gives_the_worst_case_the_start_and_the_gains():
    base = {"preset": "scenario-1", "duration": 15.0, "control_period": 0.002}
    result = tune(TuneSpec(base={**base, "initial_state": {"theta": 0.3}}, budget=40, popsize=4))
    line = result_line(result)
    assert f"**{result.objective:.2f} s**" in line
    assert f"(these settings: {result.start_objective:.2f} s)" in line
    assert f"β = ({result.controller.beta[0]:.4g}, " in line


def test_the_standing_line_gives_the_best_so_far_then_what_was_said_of_the_start():
    progress = JobProgress(done=8, total=800, fraction=0.01, elapsed=0.2, eta=19.8)
    assert standing_words(progress) == ""
    said = progress.model_copy(
        update={"note": "the starting gains diverge on 8 of 8 cases; searching for feasible gains"}
    )
    assert standing_words(said) == (
        "<small>The starting gains diverge on 8 of 8 cases; searching for feasible gains.</small>"
    )
    best = TuneBest(objective=2.5, objective_kind="settling_time", beta=[1.0] * 4, ell=1, gamma=1)
    found = said.model_copy(
        update={
            "best": best,
            "note": "the starting gains diverge on 8 of 8 cases; feasible gains found",
        }
    )
    assert standing_words(found) == (
        "<small>Best so far 2.5 s with β = (1, 1, 1, 1). "
        "The starting gains diverge on 8 of 8 cases; feasible gains found.</small>"
    )


def test_the_result_line_of_a_search_that_found_nothing_feasible_says_how_close_it_came():
    base = {"preset": "scenario-1", "duration": 15.0, "control_period": 0.002}
    result = tune(TuneSpec(base=base, budget=40, popsize=4, peak_force_limit=1.0, mismatch=0.0))
    beta = ", ".join(f"{b:.4g}" for b in result.controller.beta)
    assert result_line(result) == (
        "<small>No gains found hold on the one case; the closest, returned, hold on 0 of 1 "
        f"cases and exceed the force limit on 1 of 1 cases: β = ({beta}); "
        f"{result.evaluations} runs in {result.seconds:.1f} s.</small>"
    )


def test_a_swing_ups_result_says_it_tuned_the_catch_and_its_gains_go_into_the_catch(jobs_app):
    app, _ = jobs_app
    result = tune(TuneSpec(base={"preset": "ip02-swing-up"}, budget=72))
    line = result_line(result)
    assert line.startswith(f"<small>Tuned {result.target}. Worst case over 8 cases: ")
    numbers = ", ".join(f"{b:.4g}" for b in result.controller.catch.beta)
    assert f"the catch's β = ({numbers})" in line and "REST" not in line
    used = []
    panel = TunePanel(app.state.viser.gui, app.state.background, 5, lambda: {}, used.append)
    panel.show(result.model_dump_json())
    assert not panel.use.disabled
    panel.apply()
    gains = result.controller.catch.model_dump(include={"beta", "ell", "gamma"})
    assert used == [{"catch": gains}]
    start = resolve({"preset": "ip02-swing-up"})
    tuned = tuned_request(start, used[0])
    assert (
        tuned.controller.catch.beta == result.controller.catch.beta != start.controller.catch.beta
    )
    assert tuned.controller.beta == start.controller.beta  # the balancing law's own: untouched
    assert (tuned.controller.catch.angle, tuned.controller.swing) == (
        start.controller.catch.angle,
        start.controller.swing,
    )
    best = TuneBest(
        objective=9.5, objective_kind="settling_time", beta=[1.0] * 4, ell=1, gamma=1.0,
        tuned="controller.catch",
    )  # fmt: skip
    assert best_words(best) == "Best so far 9.5 s with the catch's β = (1, 1, 1, 1)"


def test_use_these_gains_keeps_everything_but_the_tuned_fields():
    request = resolve({"preset": "scenario-2", "controller": {"gamma": 3.0}})
    tuned = tuned_request(request, {"beta": [1.0, 0.3, 4.0, 70.0], "ell": 2, "gamma": 1.0})
    assert tuned.controller.beta == [1.0, 0.3, 4.0, 70.0]
    assert (tuned.controller.ell, tuned.controller.gamma) == (2, 1.0)
    assert tuned.disturbance == request.disturbance
    assert tuned.controller.theta_max == request.controller.theta_max


def test_its_run_cancel_bar_and_status_are_a_job_control_s_and_it_keeps_its_best_line(jobs_app):
    app, _ = jobs_app
    server = app.state.viser
    used = []
    panel = TunePanel(server.gui, app.state.background, 3, lambda: {"preset": "scenario-1"}, used)
    assert isinstance(panel.job, JobControl) and panel.job.run_button.label == "Tune"
    panel.budget.value = 9_000  # 360 M control steps, within the limit
    panel.job.start()
    job = panel.job
    wait_until(lambda: not job.cancel_button.disabled)  # queued: it can be cancelled
    assert job.run_button.disabled and panel.use.disabled
    wait_until(lambda: panel.found.content.startswith("<small>Best so far "))  # by callback
    wait_until(lambda: "of 9,000 runs" in job.status.content and job.bar.value > 0)
    job.cancel()
    wait_until(lambda: job.status.content == "Search cancelled.")
    assert not job.run_button.disabled and job.cancel_button.disabled
    assert panel.found.content.startswith("<small>Best so far ")  # kept once it ends
    assert panel.use.disabled and panel.result is None
    panel.apply()
    assert used == []  # no gains to use from a cancelled search


def test_its_limits_are_the_rigs_at_zero_and_the_share_at_the_limit_is_the_users(jobs_app):
    app, _ = jobs_app
    base = {"preset": "ip02"}
    panel = TunePanel(app.state.viser.gui, app.state.background, 4, lambda: base, [].append)
    spec = panel.spec()
    assert (spec.peak_force_limit, spec.excursion_limit, spec.max_saturation) == (None, None, 0.2)
    assert spec.limits(spec.request()) == Limits(17.2, 0.35, 0.2)  # the motor's, the track's
    panel.force_limit.value, panel.excursion_limit.value = 12.0, 0.3
    panel.max_saturation.value = 0.05
    spec = panel.spec()
    assert spec.limits(spec.request()) == Limits(12.0, 0.3, 0.05)
