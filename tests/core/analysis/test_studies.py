"""Facts about the named studies: each is a valid sweep, and what its sentence says holds."""

from __future__ import annotations

import pytest

from cartpole_ftc.analysis.decades import predicted_ratio
from cartpole_ftc.analysis.studies import STUDIES, info
from cartpole_ftc.analysis.sweep import SweepAxis, point_value
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.settings import Settings


@pytest.fixture(scope="module")
def executor():
    pool = LocalExecutor(workers=2)
    yield pool
    pool.close()


def narrowed(name: str, axis: dict, overrides: dict | None = None):
    """The study's sweep with a shorter axis (the same runs at fewer points)."""
    spec = STUDIES[name].spec(overrides)
    return spec.model_copy(update={"axis": SweepAxis.model_validate(axis), "theory": None})


def by_series(result) -> dict[str, list]:
    out: dict[str, list] = {}
    for point in result.points:
        out.setdefault(point.series, []).append(point)
    return out


@pytest.mark.parametrize("name", sorted(STUDIES))
def test_each_study_is_a_sweep_within_the_default_limits_that_reads_well(name):
    study = STUDIES[name]
    work = study.spec().prepare(Settings())
    assert work.total >= 5 and len(study.sentence) > 100
    listed = info(study)
    assert listed.spec["study"] == name and listed.shows[0] == study.shows[0]
    assert set(study.shows) <= {"decade_ratio"} | {f"metrics.{m}" for m in _metrics()}


def _metrics() -> set[str]:
    return {"settling_time", "peak_force", "chatter", "steady_rms.x", "steady_rms.theta"}


def test_the_decade_ratio_carries_its_prediction_per_ell():
    spec = STUDIES["decade-ratio"].spec()
    assert spec.theory.values == [predicted_ratio(ell) for ell in (1, 2, 3, 4, 5)]
    assert spec.theory.metric == "decade_ratio" and "0.70, 0.85, 0.94" in spec.theory.label
    shipped = STUDIES["decade-ratio"].spec({"controller.gamma": 1.0})
    assert shipped.prepare(Settings()).planned[0][1].controller.gamma == 1.0


def test_decade_ratio_pure_law_follows_homogeneity_and_the_shipped_law_grows(executor):
    """ℓ = 1 and 2: measured 0.72 and 0.87 against 0.70 and 0.85; with γ = 1 above 1."""
    axis = {"path": "controller.ell", "from": 1, "to": 2, "steps": 2}
    pure = narrowed("decade-ratio", axis, {"duration": 60.0}).prepare(Settings()).execute(executor)
    for point in pure.points:
        assert point.decade_ratio == pytest.approx(predicted_ratio(round(point.value)), abs=0.03)
    shipped = narrowed("decade-ratio", axis, {"duration": 60.0, "controller.gamma": 1.0})
    for point in shipped.prepare(Settings()).execute(executor).points:
        assert point.decade_ratio > 1  # the decades grow: the sign term's floor


def test_margin_the_tuned_gains_fall_off_a_cliff_the_hand_tuned_ones_do_not(executor):
    axis = {"path": "mismatch", "from": 0.2, "to": 0.4, "steps": 3}
    series = by_series(narrowed("margin", axis).prepare(Settings()).execute(executor))
    tuned, hand = series["tuned"], series["hand-tuned"]
    assert tuned[0].status == "converged" and tuned[0].metrics.settling_time < 4.0
    assert tuned[1].status == "diverged" and tuned[2].status == "diverged"  # ±30 %, ±40 %
    assert all(p.status == "converged" for p in hand)


def test_rejection_below_g_hat_the_error_is_the_sign_terms_floor_above_it_grows(executor):
    axis = {"path": "disturbance.amplitude", "from": 0.25, "to": 4.0, "steps": 3, "scale": "log"}
    series = by_series(narrowed("rejection", axis).prepare(Settings()).execute(executor))
    frozen, bare = series["Ĝ frozen at 1.25 N"], series["no sign term (Ĝ = 0)"]
    rms = [point_value(p, "metrics.steady_rms.x") for p in frozen]  # |d| = 0.25, 1, 4 N
    assert all(3e-6 < r < 3e-5 for r in rms[:2]) and 10 * rms[1] < rms[2]  # floor ≈ 1e-5
    bare_rms = [point_value(p, "metrics.steady_rms.x") for p in bare]
    assert bare_rms[0] < bare_rms[1] / 4 < bare_rms[2] / 16  # attenuated: grows with |d|
    assert bare_rms[1] > 5 * rms[1]  # at 1 N the sign term does most of the work
    for with_sign, without in zip(frozen[:2], bare[:2], strict=True):  # |d| below Ĝ
        assert with_sign.metrics.chatter > 1000 * without.metrics.chatter  # the cost


def test_floor_vs_ts_the_chattering_grows_with_the_control_period(executor):
    axis = {"path": "control_period", "from": 1e-4, "to": 1e-2, "steps": 3, "scale": "log"}
    points = narrowed("floor-vs-ts", axis).prepare(Settings()).execute(executor).points
    chatter = [p.metrics.chatter for p in points]
    assert chatter[0] < chatter[1] < chatter[2] and chatter[2] > 4 * chatter[1]
    floors = [p.metrics.steady_rms.theta for p in points]
    assert floors[0] < floors[1] < floors[2] / 10
    sentence = STUDIES["floor-vs-ts"].sentence
    quoted = f"{short(floors[0])} rad at 0.1 ms, {short(floors[1])} rad at 1 ms and "
    assert quoted + f"{short(floors[2])} rad at 10 ms" in sentence
    assert f"chatter {chatter[0]:.1f} N, {chatter[1]:.1f} N and {chatter[2]:.1f} N" in sentence


def test_noise_vs_resolution_the_lqr_follows_the_count_the_finite_time_law_its_limit_cycle(
    executor,
):
    axis = {"path": "rig.sensors.angle_resolution", "from": 1e-4, "to": 1e-3, "steps": 2}
    series = by_series(narrowed("noise-vs-resolution", axis).prepare(Settings()).execute(executor))
    lqr = [p.metrics.steady_rms.theta for p in series["LQR"]]
    counts = [p.value for p in series["LQR"]]
    shares = [rms / count for rms, count in zip(lqr, counts, strict=True)]
    assert shares == pytest.approx([0.36, 0.36], abs=0.01)  # ∝ the count
    sentence = STUDIES["noise-vs-resolution"].sentence
    assert f"({short(lqr[0])} rad at 0.1 mrad, {short(lqr[1])} rad at 1 mrad)" in sentence
    finite = [p.metrics.steady_rms.theta for p in series["finite time"]]
    assert finite[1] == pytest.approx(finite[0], rel=0.02) and min(finite) > 10 * max(lqr)
    assert f"limit cycle of {short(finite[0])} rad RMS whatever the count" in sentence


def short(value: float) -> str:
    """A number as the sentences write it: 3.6e-5, not 3.6e-05."""
    return f"{value:.1e}".replace("e-0", "e-")
