"""Facts about when an analysis's result is stale."""

from __future__ import annotations

from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.staleness import Freshness

BASE = {"preset": "scenario-1"}


def test_no_result_is_never_stale():
    assert not Freshness().stale(resolve({"preset": "hand-tuned"}))


def test_a_result_is_fresh_for_its_settings_however_spelt_and_stale_after_a_change():
    freshness = Freshness()
    freshness.started(BASE)
    freshness.finished()
    assert not freshness.stale(BASE)
    spelt_out = resolve(BASE).model_dump(exclude={"preset"})
    assert not freshness.stale(spelt_out) and not freshness.stale(resolve(BASE))
    assert freshness.stale({**BASE, "controller": {"gamma": 2.0}})
    assert freshness.stale(None)  # invalid settings are not the map's


def test_a_run_the_panel_loaded_keeps_it_fresh_and_a_new_job_starts_afresh():
    freshness = Freshness()
    freshness.started(BASE)
    cell = {**BASE, "initial_state": {"x": 0.5}}
    freshness.started({**BASE, "duration": 20.0})  # the job under way: not shown yet
    freshness.finished()
    assert freshness.stale(BASE) and not freshness.stale({**BASE, "duration": 20.0})
    freshness.load(cell)
    assert not freshness.stale(cell)
    assert freshness.stale({**BASE, "initial_state": {"x": 0.6}})
