"""The analyses take an inertia-wheel base like any other: batch, map, Monte Carlo, tuner."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from cartpole_ftc.analysis.map import MapSpec, run_map
from cartpole_ftc.analysis.montecarlo import MonteCarloSpec, run_montecarlo
from cartpole_ftc.analysis.pinning import pin_model
from cartpole_ftc.analysis.robust import case_overrides, limits_for
from cartpole_ftc.analysis.tune import TuneSpec, tune, tune_summary
from cartpole_ftc.batch import BatchRequest, evaluate
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.results import resolve
from cartpole_ftc.settings import Settings
from cartpole_ftc.systems.inertia_wheel.presets import WHEEL_RIG

BASE = {"preset": "wheel-catch", "duration": 10.0}


@pytest.fixture(scope="module")
def executor():
    pool = LocalExecutor(workers=2)
    yield pool
    pool.close()


def test_a_batch_over_a_wheel_field_runs_each_on_the_wheel():
    batch = BatchRequest(
        base=BASE, grid={"initial_state.theta": [0.1, 0.2]}, include_trajectories=True
    )
    runs = evaluate(batch, workers=2).runs
    assert [run.status for run in runs] == ["converged", "converged"]
    assert runs[0].trajectory.phi_dot[0] == 0.0


def test_a_batch_path_is_checked_against_the_wheels_fields():
    with pytest.raises(ValidationError, match=r"did you mean plant\.wheel_inertia"):
        evaluate(BatchRequest(base=BASE, grid={"plant.wheel_inertai": [1e-5]}), workers=1)


def test_a_map_of_the_wheel_pins_the_model_to_its_nominal_plant(executor):
    spec = MapSpec.model_validate(
        {
            "base": BASE,
            "axes": [
                {"path": "initial_state.theta", "start": 0.1, "stop": 0.3, "steps": 2},
                {"path": "plant.pendulum_inertia", "start": 4e-3, "stop": 5e-3, "steps": 2},
            ],
        }
    )
    result = run_map(spec, executor, Settings())
    assert [cell.status for cell in result.cells] == ["converged"] * 4
    assert result.model_pinned and "J_p = 0.00454705 kg·m²" in result.model_note


def test_a_monte_carlo_draws_the_wheels_inertias(executor):
    spec = MonteCarloSpec.model_validate(
        {
            "base": BASE,
            "samples": 6,
            "seed": 3,
            "vary": {
                "plant.wheel_inertia": {
                    "dist": "uniform",
                    "low": -0.2,
                    "high": 0.2,
                    "relative": True,
                }
            },
        }
    )
    result = run_montecarlo(spec, executor, Settings())
    assert result.counts["converged"] == 6 and result.model_pinned
    drawn = [values["plant.wheel_inertia"] for values in result.values]
    assert len(set(drawn)) == 6 and all(2.0e-5 < value < 3.0e-5 for value in drawn)


def test_the_tuners_cases_are_the_corners_of_the_wheels_parameters_within_its_rig():
    request = resolve(BASE)
    cases = case_overrides(request, 0.2)
    assert len(cases) == 8 and {"pendulum_inertia", "mass_moment"} <= set(cases[0]["plant"])
    assert cases[0]["model"] == request.nominal.model_dump()
    limits = limits_for(request)
    assert (limits.peak_force, limits.excursion) == (
        WHEEL_RIG["torque_limit"],
        WHEEL_RIG["wheel_speed_limit"],
    )


def test_the_tuner_searches_the_wheels_gains(executor):
    spec = TuneSpec(base=BASE, popsize=4, budget=16, mismatch=0.0)
    result = tune(spec, executor)
    assert result.objective is not None and result.cases[0].status == "converged"
    assert "J_p = 0.004547" in tune_summary(result)


def test_the_tuner_refuses_cart_pole_initial_states_for_the_wheel():
    spec = TuneSpec(base=BASE, initial_states=[{"theta": 0.2}], budget=8)
    with pytest.raises(ValidationError) as error:
        spec.prepare()
    assert error.value.errors()[0]["loc"] == ("initial_states",)


def test_pinning_names_the_wheels_parameters():
    note = pin_model(resolve(BASE).model_dump(), ["plant.mass_moment"]).note
    assert "I_w = 2.495e-05 kg·m²" in note and "m̄ = 0.036168 kg·m" in note
