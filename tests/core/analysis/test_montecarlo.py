"""Facts about the robustness Monte Carlo."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from cartpole_ftc.analysis.montecarlo import MonteCarloSpec, run_montecarlo, wilson_interval
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.results import simulate
from cartpole_ftc.schema import STATUSES
from cartpole_ftc.settings import Settings

BASE = {"preset": "scenario-1", "duration": 20.0}
VARY = {
    "plant.cart_mass": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True},
    "plant.pole_length": {"dist": "normal", "std": 0.1, "relative": True},
    "initial_state.theta": {"dist": "uniform", "low": 0.9, "high": 1.45},
}


def spec(**changes) -> MonteCarloSpec:
    return MonteCarloSpec.model_validate(
        {"base": BASE, "samples": 24, "seed": 7, "vary": VARY, **changes}
    )


@pytest.fixture(scope="module")
def executor():
    pool = LocalExecutor(workers=2)
    yield pool
    pool.close()


@pytest.fixture(scope="module")
def result(executor):
    return run_montecarlo(spec(), executor, Settings())


def test_the_wilson_interval_matches_known_values():
    low, high = wilson_interval(8, 10)
    assert (round(low, 4), round(high, 4)) == (0.4902, 0.9433)
    assert wilson_interval(0, 10) == (0.0, pytest.approx(0.27753, abs=1e-5))
    assert wilson_interval(10, 10) == (pytest.approx(0.72247, abs=1e-5), 1.0)


def test_the_same_seed_gives_the_same_result_and_another_seed_other_draws(executor, result):
    again = run_montecarlo(spec(), executor, Settings())
    assert again.model_dump_json() == result.model_dump_json()
    other = spec(seed=8).draws(spec().prepare(Settings()).batch.base)
    assert other != result.values


def test_draws_follow_their_distributions(result):
    masses = [values["plant.cart_mass"] for values in result.values]
    thetas = [values["initial_state.theta"] for values in result.values]
    assert all(1.6 <= m <= 2.4 for m in masses)  # 2 kg ± 20 %
    assert all(0.9 <= t <= 1.45 for t in thetas)
    assert len(set(masses)) == len(masses)


def test_counts_rate_and_interval_agree(result):
    assert sum(result.counts.values()) == result.samples == 24
    assert result.success_rate == result.counts["converged"] / 24
    low, high = result.success_interval
    assert low <= result.success_rate <= high
    assert 0 < result.counts["converged"] < 24  # large angles make some runs fail


def test_summaries_describe_the_runs(result):
    settling = result.settling_time
    assert settling.count == result.counts["converged"] == sum(settling.counts)
    assert settling.min <= settling.quantiles["p50"] <= settling.max
    assert len(settling.edges) == len(settling.counts) + 1 == 21
    assert result.peak_force.count == 24


def test_the_worst_case_replays_as_it_ran(result):
    worst = result.worst_case
    assert worst.status == "diverged"
    assert result.statuses[worst.index] == "diverged"
    replayed = simulate(worst.request)
    assert replayed.status == worst.status
    assert replayed.metrics.peak_force == worst.metrics.peak_force
    assert worst.request["plant"]["cart_mass"] == worst.values["plant.cart_mass"]


def test_a_draw_outside_a_fields_range_is_refused_naming_the_field():
    bad = spec(vary={"plant.cart_mass": {"dist": "normal", "mean": 0, "std": 5}})
    with pytest.raises(ValidationError) as caught:
        bad.prepare(Settings())
    error = caught.value.errors()[0]
    assert error["loc"] == ("vary", "plant.cart_mass")
    assert "greater than or equal to 0.001" in error["msg"]


@pytest.mark.parametrize(
    ("vary", "loc"),
    [
        ({"plant.mass": {"dist": "uniform", "low": 0, "high": 1}}, ("vary", "plant.mass")),
        ({"plant.cart_mass": {"dist": "uniform", "low": 1}}, ("vary", "plant.cart_mass", "high")),
        (
            {"plant.cart_mass": {"dist": "uniform", "low": 1, "high": 0}},
            ("vary", "plant.cart_mass", "high"),
        ),
        ({"plant.cart_mass": {"dist": "normal"}}, ("vary", "plant.cart_mass", "std")),
        (
            {"plant.cart_mass": {"dist": "uniform", "low": -1e308, "high": 1e308}},
            ("vary", "plant.cart_mass", "high"),  # high − low overflows a draw
        ),
        ({}, ("vary",)),
    ],
)
def test_bad_distributions_are_refused_naming_the_field(vary, loc):
    with pytest.raises(ValidationError) as caught:
        spec(vary=vary).prepare(Settings())
    assert caught.value.errors()[0]["loc"] == loc


def test_samples_over_the_step_budget_are_refused_naming_samples():
    with pytest.raises(ValidationError) as caught:
        spec(samples=10_000, base={**BASE, "duration": 41.0}).prepare(Settings())
    (error,) = caught.value.errors()
    assert error["loc"] == ("samples",) and error["type"] == "too_many_steps"
    assert "410000000 control steps" in error["msg"]


def test_a_run_that_trips_counts_as_tripped_and_is_a_worst_case(executor):
    # Starts up to 0.3 m out on the IP02's ±0.35 m track: some trip at its end.
    near_the_end = {"initial_state.x": {"dist": "uniform", "low": 0.0, "high": 0.3}}
    bench = spec(base={"preset": "ip02", "duration": 5.0}, vary=near_the_end, samples=12)
    result = run_montecarlo(bench, executor, Settings())
    assert tuple(result.counts) == STATUSES
    assert result.counts["tripped"] > 0 and result.worst_case.status == "tripped"


NOISY_IP02 = {  # the IP02 with noise on its encoders: a seed draws one realisation of it
    "preset": "ip02",
    "duration": 5.0,
    "rig": {"sensors": {"noise": {"x": 1e-4, "theta": 1e-3}}},
}


def test_noise_realisations_are_drawn_as_whole_seeds_and_give_different_runs(executor):
    seeds = {"rig.sensors.seed": {"dist": "uniform", "low": 0, "high": 1e6}}
    bench = spec(base=NOISY_IP02, vary=seeds, samples=6)
    result = run_montecarlo(bench, executor, Settings())
    drawn = [values["rig.sensors.seed"] for values in result.values]
    assert all(type(seed) is int and 0 <= seed <= 1e6 for seed in drawn)
    assert len(set(drawn)) == 6
    runs = [
        simulate({**NOISY_IP02, "rig": {"sensors": {**NOISY_IP02["rig"]["sensors"], "seed": s}}})
        for s in drawn[:2]
    ]
    assert runs[0].metrics != runs[1].metrics  # another seed, another run
    again = simulate(result.worst_case.request)
    assert again.metrics == result.worst_case.metrics  # the worst case replays as it ran
    assert run_montecarlo(bench, executor, Settings()).model_dump_json() == result.model_dump_json()


def test_any_rig_field_may_be_varied_and_its_trips_are_counted(executor):
    tracks = {
        "rig.track.half_length": {"dist": "uniform", "low": 0.02, "high": 0.4},
        "rig.sensors.angle_resolution": {
            "dist": "uniform",
            "low": 0.5,
            "high": 2,
            "relative": True,
        },
    }
    base = {"preset": "ip02", "duration": 5.0}
    result = run_montecarlo(spec(base=base, vary=tracks, samples=16), executor, Settings())
    for values, status in zip(result.values, result.statuses, strict=True):
        rig = {
            "track": {"half_length": values["rig.track.half_length"]},
            "sensors": {"angle_resolution": values["rig.sensors.angle_resolution"]},
        }
        assert simulate({**base, "rig": rig}).status == status  # each sample is its run
    assert 0 < result.counts["tripped"] == result.statuses.count("tripped") < 16
    assert result.success_rate == result.counts["converged"] / 16
    assert result.worst_case.status == "tripped"


def test_a_negative_seed_drawn_is_refused_naming_its_distribution():
    seeds = {"rig.sensors.seed": {"dist": "normal", "mean": 0, "std": 10}}
    with pytest.raises(ValidationError) as caught:
        spec(base=NOISY_IP02, vary=seeds).prepare(Settings())
    assert caught.value.errors()[0]["loc"] == ("vary", "rig.sensors.seed")


def test_a_rig_field_of_a_base_without_a_rig_is_refused_naming_it():
    seeds = {"rig.sensors.seed": {"dist": "uniform", "low": 0, "high": 9}}
    with pytest.raises(ValidationError) as caught:
        spec(vary=seeds).prepare(Settings())
    error = caught.value.errors()[0]
    assert error["loc"] == ("vary", "rig.sensors.seed") and "numeric field" in error["msg"]


def test_drawing_the_plant_keeps_the_controllers_model_at_the_bases_nominal(result):
    assert result.model_pinned and "M = 2 kg, m = 1 kg, l = 0.5 m" in result.model_note
    worst = result.worst_case.request
    assert worst["model"] == {"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.5}
    assert worst["plant"]["pole_length"] != 0.5


def test_every_sample_meets_a_plant_its_controller_does_not_know():
    planned = spec().prepare(Settings()).planned
    assert all(request.nominal.pole_length == 0.5 for _, request in planned)
    assert len({request.plant.pole_length for _, request in planned}) == 24


def test_drawing_the_model_too_leaves_it_to_the_draws():
    model = {"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.5}
    both = {
        "plant.pole_length": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True},
        "model.pole_length": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True},
    }
    work = spec(base={**BASE, "model": model}, vary=both).prepare(Settings())
    assert not work.pinning.pinned
    assert len({request.nominal.pole_length for _, request in work.planned}) == 24
