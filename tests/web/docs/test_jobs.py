"""The guide to jobs and analyses (web/docs/jobs.md): its blocks run as written, and say true."""

from __future__ import annotations

import csv
import io
import json
import re

import pytest

from cartpole_ftc import simulate
from cartpole_ftc.analysis.robust import case_overrides, limits_for, shortfall
from cartpole_ftc.analysis.studies import STUDIES
from cartpole_ftc.batch import apply_overrides
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.presets import HAND_TUNED_BETA, IP02_BETA, IP02_SWING_BETA, TUNED_BETA
from cartpole_ftc.results import resolve
from cartpole_ftc.settings import Settings
from cartpole_ftc.simulator import run
from tests.doc_examples import ROOT, Block, Context, Examples, json_values
from tests.support.swing_ups import FIXED_TARGET_SWING


def run_check(block: Block, ctx: Context) -> None:
    """The gain check's block, as written; the verdicts the text beside it quotes."""
    assert ctx.sh(block.text).stdout.splitlines()[0] == "linear limit: unstable, 11.87 ± 25.99j"
    default = ctx.sh("cartpole-ftc check --preset hand-tuned").stdout.splitlines()[0]
    assert default == "linear limit: stable, slowest mode −0.12 ± 1.63j (τ = 8.3 s)"
    tuned = ctx.sh("cartpole-ftc check --preset scenario-1").stdout.splitlines()[0]
    assert tuned == "linear limit: stable, slowest mode −1.08 ± 2.69j (τ = 0.92 s)"


def run_analyses(block: Block, ctx: Context) -> None:
    """The map and Monte Carlo commands: what they print and the files they write."""
    out = ctx.sh(block.text).stdout
    assert "map of 441 cells (initial_state.x × initial_state.theta, 21 a row)" in out
    assert re.search(r"success rate: [\d.]+ \(95 % Wilson interval [\d.]+–[\d.]+\)", out)
    assert len((ctx.folder / "map.csv").read_text().splitlines()) == 442
    assert json.loads((ctx.folder / "mc.json").read_text())["samples"] == 200


def run_swing_up_map(block: Block, ctx: Context) -> None:
    """The swing-up's map about hanging: its counts, the cell never caught and the trips, all
    the swing's, the same under either catch law."""
    out = ctx.sh(block.text).stdout
    assert "map of 441 cells (initial_state.theta × initial_state.theta_dot, 21 a row)" in out
    counts = dict(re.findall(r"(\w+): (\d+)", out.splitlines()[-2]))
    text = " ".join(EXAMPLES.path.read_text().split())
    assert f"Of its 441 cells {counts['converged']} converge and {counts['tripped']} trip" in text
    rows = list(csv.DictReader(io.StringIO((ctx.folder / "swing-map.csv").read_text())))
    (never,) = [row for row in rows if row["status"] == "never_caught"]
    start = [float(never["initial_state.theta"]), float(never["initial_state.theta_dot"])]
    assert start == pytest.approx([3.1416, 0.0])
    assert rows.index(never) == 220  # the middle cell
    base = resolve({"preset": "ip02-swing-up"}).model_dump()
    trips = [row for row in rows if row["status"] == "tripped"]
    for row in trips:
        start = {
            path: float(row[path]) for path in ("initial_state.theta", "initial_state.theta_dot")
        }
        outcome = run(resolve(apply_overrides(base, start)))
        assert outcome.swing[0] == 0 and outcome.stop_time < 0.85  # the swing's first push
    assert f"All {len(trips)} trips come within 0.85 s, before any catch" in text
    lqr = ctx.sh(block.text.replace("ip02-swing-up ", "ip02-swing-up-lqr ")).stdout
    assert re.search(r"tripped: (\d+)", lqr).group(1) == counts["tripped"]
    lqr_rows = list(csv.DictReader(io.StringIO((ctx.folder / "swing-map.csv").read_text())))
    assert [row["status"] for row in lqr_rows] == [row["status"] for row in rows]  # the same cells


def run_rig_montecarlo(block: Block, ctx: Context) -> None:
    """The Monte Carlo over noise realisations and starts on the IP02: some trip."""
    out = ctx.sh(block.text).stdout
    tripped = int(re.search(r"tripped: (\d+)", out).group(1))
    assert "20 runs in" in out and 0 < tripped < 20
    assert re.search(r"worst case: sample \d+, tripped, values \{'rig.sensors.seed': \d+, ", out)


def run_job_curl(block: Block, ctx: Context) -> None:
    """POST /api/jobs answers with the job's id, its token and where to follow it."""
    (job,) = json_values(ctx.sh(block.text).stdout)
    assert job["kind"] == "montecarlo" and job["status"] in ("queued", "running")
    assert job["urls"]["self"] == f"/api/jobs/{job['id']}" and len(job["token"]) >= 32


def run_sweeps(block: Block, ctx: Context) -> None:
    """The sweep, the list of studies and the decade ratio of the law as shipped."""
    out = ctx.sh(block.text).stdout
    assert "control_period swept, 9 points" in out
    assert len((ctx.folder / "floor.csv").read_text().splitlines()) == 10
    for name in ("decade-ratio", "floor-vs-ts", "margin", "rejection", "noise-vs-resolution"):
        assert name in out
    rows = [line.split() for line in out.splitlines() if re.match(r"^[1-5]  base  ", line)]
    assert len(rows) == 5 and all(float(row[-2]) > 1 for row in rows)  # the decades grow


TUNE = "cartpole-ftc tune --preset hand-tuned --budget 3000 --seed 0 --out tuned.json"
JOB_CURL = (
    "curl -s -X POST http://127.0.0.1:8000/api/jobs -H 'Content-Type: application/json' "
    """-d '{"kind": "montecarlo","""
)
RIG_MONTECARLO = (
    "cartpole-ftc montecarlo --preset ip02 --set duration=5 "
    """--set 'rig.sensors.noise={"x": 1e-4, "theta": 1e-3}' \\"""
)
EXAMPLES = Examples(
    ROOT / "web" / "docs" / "jobs.md",
    runners={
        "cartpole-ftc check --preset paper-gains": run_check,
        "cartpole-ftc map --preset scenario-1 --set duration=20 \\": run_analyses,
        JOB_CURL: run_job_curl,
        RIG_MONTECARLO: run_rig_montecarlo,
        "cartpole-ftc map --preset ip02-swing-up \\": run_swing_up_map,
        "cartpole-ftc sweep --preset scenario-1 --set duration=20 \\": run_sweeps,
    },
    not_runnable={
        TUNE: (
            "3,000 runs, tens of seconds: python -m tests.benchmarks.tuner measures it, and "
            "tests/core/test_cli.py runs tune on a small budget"
        ),
        "dask scheduler                           # on one machine: tcp://HOST:8786": (
            "needs a Dask cluster on the network; tests/core/executors/test_dask.py starts a "
            "LocalCluster of worker processes instead"
        ),
    },
)


def test_every_block_is_run_or_listed_as_not_runnable():
    EXAMPLES.assert_claimed()


@pytest.mark.timeout(240)
def test_every_runnable_block_runs_as_written_and_its_claims_hold(docs_server, tmp_path):
    EXAMPLES.assert_run(docs_server, tmp_path)


def test_the_gains_quoted_for_the_ip02_bench_hold_on_every_corner_as_said():
    """What jobs.md says `tune --preset ip02 --budget 4000 --seed 0` found, checked on the
    corners (the search itself takes a minute: run by hand)."""
    text = (ROOT / "web" / "docs" / "jobs.md").read_text()
    quoted = "β = (1.06794, 0.198975, 4.74208, 15.5951)"
    assert quoted in text and "all 8 corners settle by 2.14 s without tripping" in text
    beta = [1.06794, 0.198975, 4.74208, 15.5951]
    preset = resolve({"preset": "ip02"})
    base = preset.model_dump(exclude={"preset"})
    limits = limits_for(preset)
    runs = []
    for case in case_overrides(preset, 0.2):
        request = resolve(apply_overrides(base, {**case, "controller": {"beta": beta}}))
        outcome = run(request)
        assert shortfall(outcome, request, limits) is None  # settles, no trip, within limits
        runs.append(outcome)
    assert round(max(r.settling_time for r in runs), 2) == 2.14  # the search: 2.128 s, unrounded
    assert round(max(r.peak_force for r in runs), 1) == 11.8 and limits.peak_force == 17.2
    assert max(r.saturation for r in runs) == 0.0  # never at the limit
    start = [run(resolve(apply_overrides(base, c))) for c in case_overrides(preset, 0.2)]
    assert sum(r.status != "converged" for r in start) == 2  # the preset's: 2 never settle


def test_what_it_says_of_tuning_a_swing_ups_catch_holds():
    """'… never brings it within the catch angle on 3 of those 4 corners … hold every corner but
    brake past the motor's 17.2 N on 4 of them … finds β = (1.97543, 0.187511, 5.60431,
    14.0806) …: every corner caught and settled by 15.7 s inside the track, the force at most
    15.9 N' (the search itself takes 30 s: python -m tests.benchmarks.swing_up runs it)."""
    text = " ".join((ROOT / "web" / "docs" / "jobs.md").read_text().split())
    preset = resolve({"preset": "ip02-swing-up"})
    base = preset.model_dump(exclude={"preset"})
    limits = limits_for(preset)

    def corners(overrides: dict) -> list:
        request = apply_overrides(base, overrides)
        return [run(resolve(apply_overrides(request, c))) for c in case_overrides(preset, 0.2)]

    fixed = corners({"controller": {"swing": FIXED_TARGET_SWING, "catch": {"beta": IP02_BETA}}})
    masses = [c["plant"]["pole_mass"] for c in case_overrides(preset, 0.2)]
    heavy = [o.status == "never_caught" for o, m in zip(fixed, masses, strict=True) if m > 0.23]
    assert (len(heavy), sum(heavy)) == (4, 3)
    assert "never brings it within the catch angle on 3 of those 4 corners" in text
    start = corners({"controller": {"catch": {"beta": IP02_BETA}}})
    assert all(o.status == "converged" for o in start)
    braking = [shortfall(o, preset, limits) for o in start]
    assert [s.failure for s in braking if s is not None] == ["force_limit"] * 4
    assert "brake past the motor's 17.2 N on 4 of them" in text
    assert f"β = ({', '.join(f'{b:g}' for b in IP02_SWING_BETA)})" in text
    assert preset.controller.catch.beta == IP02_SWING_BETA
    tuned = corners({})
    assert all(shortfall(o, preset, limits) is None for o in tuned)  # feasible everywhere
    settled = max(o.settling_time for o in tuned)
    assert f"every corner caught and settled by {settled:.1f} s inside the track" in text
    assert f"the force at most {max(o.peak_force for o in tuned):.1f} N" in text


def test_the_decade_ratios_the_studies_table_quotes_are_the_studys():
    """'… 0.70, 0.85, 0.94 for ℓ = 1, 2, 5 (measured 0.72, 0.87, 0.91)'."""
    text = " ".join(EXAMPLES.path.read_text().split())
    executor = LocalExecutor(workers=2)
    try:
        result = STUDIES["decade-ratio"].spec().prepare(Settings()).execute(executor)
    finally:
        executor.close()
    ratios = {round(p.value): p.decade_ratio for p in result.points}
    predicted = ", ".join(f"{result.theory.values[ell - 1]:.2f}" for ell in (1, 2, 5))
    measured = ", ".join(f"{ratios[ell]:.2f}" for ell in (1, 2, 5))
    assert f"= {predicted} for ℓ = 1, 2, 5 (measured {measured})" in text


def corners(beta: list[float], mismatch: float) -> list:
    """The runs of the 8 corners of ±mismatch on M, m, l (model nominal), scenario 1's start."""
    base = resolve({"preset": "scenario-1", "controller": {"beta": beta}})
    return [
        simulate(apply_overrides(base.model_dump(), case))
        for case in case_overrides(base, mismatch)
    ]


def test_the_tuner_paragraph_tells_the_price_and_the_cliff_outside_the_box():
    """'scenario 1's (279 N and 3.7 m of rail) take 4.96 s in the worst corner of ±25 % and
    diverge in the all-+30 % corner, while the gentle hand-tuned gains still converge in
    every corner of ±40 %'."""
    text = " ".join(EXAMPLES.path.read_text().split())
    assert "⚠" not in text
    tuned = simulate({"preset": "scenario-1"}).metrics
    assert f"({tuned.peak_force:.0f} N and {tuned.max_cart_excursion:.1f} m of rail)" in text
    worst = max(run.metrics.settling_time for run in corners(TUNED_BETA, 0.25))
    assert f"take {worst:.2f} s in the worst corner of ±25 %" in text
    assert corners(TUNED_BETA, 0.3)[-1].status == "diverged"  # M, m and l all +30 %
    assert all(run.status == "converged" for run in corners(HAND_TUNED_BETA, 0.4))
