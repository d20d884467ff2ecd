"""A tune over REST: ``POST /api/jobs`` with kind ``tune``, its progress, its result, cancel."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from .support import make_app, strict_json
from .test_background import SMALL_MAP, owned, submit, wait_for

TUNE = {
    "kind": "tune",
    "base": {
        "preset": "hand-tuned",
        "duration": 15.0,
        "control_period": 0.002,
        "output_period": 0.02,
        "initial_state": {"x": 0.5, "theta": 0.3},
    },
    "budget": 72,
    "seed": 1,
    "popsize": 4,
}


@pytest.fixture
def api(tmp_path):
    with TestClient(make_app(data_dir=tmp_path)) as client:
        yield client


def test_a_tune_job_ends_with_the_tuned_controller_and_its_cases(api):
    job = submit(api, TUNE)
    assert job["kind"] == "tune" and job["progress"]["total"] == 72
    done = wait_for(api, job, ("done", "failed"))
    assert done["status"] == "done", done
    result = done["result"]
    assert result["feasible"] is True
    assert result["objective"] < result["start_objective"]
    assert len(result["controller"]["beta"]) == 4 and len(result["cases"]) == 8
    assert done["progress"]["done"] == result["evaluations"]


def test_the_events_and_the_status_carry_the_best_so_far_which_ends_as_the_result(api):
    job = submit(api, TUNE)
    with api.websocket_connect(f"{job['urls']['events']}?token={job['token']}") as ws:
        events = [ws.receive_json()]
        while events[-1]["status"] in ("queued", "running"):
            events.append(ws.receive_json())
    assert events[-1]["status"] == "done", events[-1]
    bests = [event["progress"]["best"] for event in events if event["progress"]["best"]]
    objectives = [best["objective"] for best in bests]
    assert objectives and objectives == sorted(objectives, reverse=True)
    done = strict_json(api.get(f"/api/jobs/{job['id']}", headers=owned(job)).text)
    result, controller = done["result"], done["result"]["controller"]
    tuned = {
        "objective": result["objective"],
        "objective_kind": "settling_time",
        "beta": controller["beta"],
        "ell": controller["ell"],
        "gamma": controller["gamma"],
        "tuned": "controller",  # the balancing law's gains, not a swing-up's catch
    }
    assert done["progress"]["best"] == bests[-1] == tuned
    assert result["objective"] < result["start_objective"]


def test_failing_starting_gains_are_said_first_and_the_answer_says_how_many_cases_hold(api):
    job = submit(api, {**TUNE, "peak_force_limit": 1.0})  # no gains can keep to 1 N
    with api.websocket_connect(f"{job['urls']['events']}?token={job['token']}") as ws:
        events = [ws.receive_json()]
        while events[-1]["status"] in ("queued", "running"):
            events.append(ws.receive_json())
    said = "the starting gains exceed the force limit on 8 of 8 cases; searching for feasible gains"
    notes = [event["progress"]["note"] for event in events if event["progress"]["note"]]
    assert notes and set(notes) == {said}  # none closer: the words stay the start's
    done = strict_json(api.get(f"/api/jobs/{job['id']}", headers=owned(job)).text)
    result = done["result"]
    assert done["progress"]["note"] == result["start_verdict"] == said
    assert done["progress"]["best"] is None and result["feasible"] is False
    assert (result["cases_held"], result["case_count"], result["start_cases_held"]) == (0, 8, 0)
    assert result["verdict"].startswith("no gains found hold on all 8 cases; the closest, ")


def test_other_kinds_have_no_best_so_far_and_the_docs_give_its_unit(api):
    done = wait_for(api, submit(api, SMALL_MAP), ("done",))
    assert done["progress"]["best"] is None and done["progress"]["note"] is None
    schemas = api.get("/openapi.json").json()["components"]["schemas"]
    assert "(s for settling time)" in schemas["JobProgress"]["properties"]["best"]["description"]
    assert "s for settling_time" in schemas["TuneBest"]["properties"]["objective"]["description"]


def test_a_bad_tune_is_422_naming_the_field_before_it_is_queued(api):
    response = api.post("/api/jobs", json={**TUNE, "budget": 10})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"][-1] == "budget"
    response = api.post("/api/jobs", json={**TUNE, "base": {"preset": "lqr-baseline"}})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"][-3:] == ["base", "controller", "kind"]


def test_a_running_tune_can_be_cancelled(api):
    job = submit(api, {**TUNE, "budget": 20000, "popsize": 16})
    wait_for(api, job, ("running",))
    assert api.delete(f"/api/jobs/{job['id']}", headers=owned(job)).status_code == 200
    assert wait_for(api, job, ("cancelled", "done", "failed"))["status"] == "cancelled"


def test_a_tune_whose_budget_times_its_runs_is_over_the_step_limit_is_refused_up_front(api):
    base = {
        "preset": "hand-tuned",
        "duration": 600.0,
        "control_period": 0.0003,
        "output_period": 0.03,
    }
    response = api.post("/api/jobs", json={**TUNE, "base": base, "budget": 100_000})
    assert response.status_code == 422
    (error,) = response.json()["detail"]
    assert error["loc"] == ["body", "tune", "budget"] and error["type"] == "too_many_steps"
    assert "100000 runs of up to 2000000 control steps" in error["msg"]
    assert "CARTPOLE_FTC_MAX_BATCH_STEPS" in error["msg"]
    assert api.get("/api/jobs").json() == []  # nothing was queued
