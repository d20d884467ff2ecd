"""Facts about the reference run: LQR from the same settings, and the comparison table."""

from __future__ import annotations

from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.systems import registry
from cartpole_ftc.viewer.reference import (
    comparison_table,
    describe_run,
    lqr_request,
    metric_rows,
)


def test_compare_with_lqr_changes_only_the_control_law():
    mine = resolve(
        {
            "preset": "scenario-2",
            "initial_state": {"theta": 0.5},
            "controller": {"x_ref": 0.5},
            "kicks": [{"time": 1.0, "force": 20, "duration": 0.1}],
        }
    )
    lqr = resolve(lqr_request(mine))
    assert lqr.controller.kind == "lqr"
    assert lqr.controller.q == resolve({"preset": "lqr-baseline"}).controller.q
    assert lqr.controller.x_ref == 0.5
    for part in ("plant", "model", "initial_state", "disturbance", "kicks", "duration"):
        assert getattr(lqr, part) == getattr(mine, part)
    assert describe_run(lqr) == "lqr" and describe_run(mine).startswith("api (ℓ = 1")


def test_a_swing_up_compared_with_lqr_keeps_its_swing_and_switch_and_catches_with_lqr():
    mine = resolve({"preset": "ip02-swing-up"})
    lqr = resolve(lqr_request(mine))
    baseline = resolve({"preset": "lqr-baseline"}).controller
    assert lqr.controller.kind == "swingup"
    assert (lqr.controller.catch.kind, lqr.controller.catch.q) == ("lqr", baseline.q)
    assert lqr.controller.catch.angle == mine.controller.catch.angle
    assert lqr.controller.swing == mine.controller.swing
    for part in ("plant", "rig", "initial_state", "duration"):
        assert getattr(lqr, part) == getattr(mine, part)
    assert describe_run(lqr) == "swingup, caught by lqr"
    assert describe_run(mine).startswith("swingup, caught by api (ℓ = ")
    played = run(lqr)
    assert played.status == "converged" and played.swing[2] == run(mine).swing[2]


def test_the_table_puts_this_run_beside_the_reference():
    finite = run(resolve({"preset": "scenario-1"}))
    lqr = run(resolve({"preset": "lqr-baseline"}))
    table = comparison_table(finite, lqr)
    assert "| metric | this run | reference |" in table
    assert f"| settling time | {finite.settling_time:.2f} s | {lqr.settling_time:.2f} s |" in table
    for name in ("peak \\|u\\|", "∫u² dt", "max \\|x\\|", "time per decade"):
        assert f"| {name} |" in table
    assert "this run" not in comparison_table(None, lqr)


def test_a_wheels_lqr_reference_is_its_own_baseline_and_its_table_in_its_units():
    request = resolve({"preset": "wheel-catch"})
    baseline = resolve(lqr_request(request))
    assert baseline.system == "inertia_wheel"
    assert baseline.controller == resolve({"preset": "wheel-lqr"}).controller
    rows = dict(metric_rows(registry.run(baseline)))
    assert rows["peak \\|τ\\|"] == "0.5 N·m"
    assert rows["∫τ² dt"].endswith(" (N·m)²·s")
    assert rows["max \\|φ̇\\|"] == "769 rad/s"
    assert "max \\|x\\|" not in rows
